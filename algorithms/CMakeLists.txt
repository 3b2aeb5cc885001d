# algorithms library: the kinodynamic OMPL adapter, the planner registry and planner runs.
add_library(btit_algorithms
  Problem.cpp
  PlannerRegistry.cpp
  PlanningRun.cpp
  kinodynamic/SteeringModel.cpp
  kinodynamic/KinodynamicStateSpace.cpp
  kinodynamic/PositionLowerBound.cpp
  kinodynamic/KinodynamicObjective.cpp
  kinodynamic/InformedSteeringSampler.cpp
  kinodynamic/StateValidity.cpp
  kinodynamic/TrajectoryMotionValidator.cpp
  kinodynamic/KinodynamicSetup.cpp)
target_link_libraries(btit_algorithms
  PUBLIC btit_common btit_dynamics btit_environments btit_ompl btit_planners Eigen3::Eigen
         nlohmann_json::nlohmann_json)
