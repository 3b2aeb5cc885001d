add_executable(test_dynamics
  SteeringReferenceTest.cpp
  SteeringPropertiesTest.cpp
  SystemValidationTest.cpp
  CeresVerifierTest.cpp
  GeneralSteeringTest.cpp
  SteeringFuzzRegressionTest.cpp
  TrajectoryBlockTest.cpp
  SteeringTestUtil.cpp)
target_link_libraries(test_dynamics PRIVATE btit_steering_verifier btit_dynamics nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_dynamics PRIVATE ${BTIT_TEST_DEFINITIONS})
gtest_discover_tests(test_dynamics TEST_PREFIX "dynamics." DISCOVERY_TIMEOUT 60)
