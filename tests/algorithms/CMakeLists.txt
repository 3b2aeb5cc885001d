# Tests of the algorithms module: problem loading, the kinodynamic OMPL adapter, the planner
# registry, and the OMPL planners solving small problems.
add_executable(test_algorithms
  TestSupport.cpp
  ProblemTest.cpp
  AdapterTest.cpp
  PlannerTest.cpp
  ParameterCheckTest.cpp
  SteeringModelTest.cpp
  BlockEdgeCheckTest.cpp
  ExampleSystemsTest.cpp)
target_link_libraries(test_algorithms PRIVATE btit_algorithms btit_benchedges btit_steering_verifier GTest::gtest_main)
target_compile_definitions(test_algorithms PRIVATE ${BTIT_TEST_DEFINITIONS})
gtest_discover_tests(test_algorithms)
