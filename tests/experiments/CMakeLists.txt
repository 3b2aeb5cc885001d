# Command-line tests: run the real `btit` binary and check its output and exit status.
add_executable(test_cli SteerCommandTest.cpp BadInputTest.cpp PlanCommandTest.cpp PinnedPlanTest.cpp
  RecordCommandTest.cpp WorldCommandTest.cpp SystemsCommandTest.cpp
  ${PROJECT_SOURCE_DIR}/tests/runner/RunnerTestSupport.cpp
  ${PROJECT_SOURCE_DIR}/tests/dynamics/SteeringTestUtil.cpp)
target_link_libraries(test_cli PRIVATE btit_cli btit_problem btit_dynamics nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_cli PRIVATE ${BTIT_TEST_DEFINITIONS} BTIT_BINARY="$<TARGET_FILE:btit>")
add_dependencies(test_cli btit)
gtest_discover_tests(test_cli TEST_PREFIX "cli.")
