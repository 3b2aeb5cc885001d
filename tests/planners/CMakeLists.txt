# btit's OMPL planners on the kinodynamic adapter: oracles, budgets, parameters; and the nested
# edge checks they share.
add_executable(test_planners
  BTITstarTest.cpp
  BTITstarBatchOracleTest.cpp
  EITstarTest.cpp
  GeometricTest.cpp
  MotionChecksTest.cpp
  RandomGeometricGraphTest.cpp
  SortedArcsTest.cpp
  VertexMapTest.cpp
  PlannerTestSupport.cpp
  ${PROJECT_SOURCE_DIR}/tests/algorithms/TestSupport.cpp)
target_link_libraries(test_planners PRIVATE btit_planners btit_algorithms GTest::gtest_main)
target_include_directories(test_planners PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_planners PRIVATE ${BTIT_TEST_DEFINITIONS})
gtest_discover_tests(test_planners TEST_PREFIX "planners." DISCOVERY_TIMEOUT 60)
