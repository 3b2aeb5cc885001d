# Planning problems (algorithms/Problem.h): system, world, start and goal read from a problem
# file. No OMPL: the runner, the tools and the adapter all read problems through it.
add_library(btit_problem Problem.cpp SystemJson.cpp)
target_link_libraries(btit_problem
  PUBLIC btit_common btit_dynamics btit_environments Eigen3::Eigen nlohmann_json::nlohmann_json)
install(TARGETS btit_problem EXPORT btitTargets)

# The kinodynamic OMPL adapter (problem descriptors, steering, validity, motion validation,
# informed sampling): what btit's own planners and OMPL's see.
add_library(btit_kinodynamic
  kinodynamic/SteeringModel.cpp
  kinodynamic/KinodynamicStateSpace.cpp
  kinodynamic/PositionLowerBound.cpp
  kinodynamic/KinodynamicObjective.cpp
  kinodynamic/InformedSteeringSampler.cpp
  kinodynamic/StateValidity.cpp
  kinodynamic/TrajectoryMotionValidator.cpp
  kinodynamic/KinodynamicSetup.cpp)
target_link_libraries(btit_kinodynamic
  PUBLIC btit_problem btit_common btit_dynamics btit_environments btit_ompl Eigen3::Eigen
         nlohmann_json::nlohmann_json)
install(TARGETS btit_kinodynamic EXPORT btitTargets)
btit_install_headers(kinodynamic)

# algorithms library: the planner registry and planner runs (and, through its links, the
# adapter and btit's planners).
add_library(btit_algorithms
  ParameterCheck.cpp
  PlannerRegistry.cpp
  PlanningRun.cpp)
target_link_libraries(btit_algorithms PUBLIC btit_kinodynamic btit_planners)
install(TARGETS btit_algorithms EXPORT btitTargets)
