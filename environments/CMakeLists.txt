# Worlds, their JSON format and collision checking of a sphere robot. No OMPL, no dynamics.
add_library(btit_environments
  World.cpp
  CollisionChecker.cpp
  SyntheticWorlds.cpp
  WorldFamilies.cpp)
target_link_libraries(btit_environments
  PUBLIC btit_common Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE fcl)
install(TARGETS btit_environments EXPORT btitTargets)
btit_install_headers()
