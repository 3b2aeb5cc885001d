add_library(btit_dynamics
  LtiSystem.cpp
  Models.cpp
  PolynomialRoots.cpp
  Steering.cpp
  GeneralSteering.cpp
  CheckedSteering.cpp)
target_link_libraries(btit_dynamics PUBLIC btit_common Eigen3::Eigen)

# The Ceres verifier of steering optima is a separate library: only tests and tools link Ceres.
add_library(btit_steering_verifier CeresVerifier.cpp)
target_link_libraries(btit_steering_verifier PUBLIC btit_dynamics PRIVATE Ceres::ceres)
install(TARGETS btit_dynamics btit_steering_verifier EXPORT btitTargets)
btit_install_headers()
