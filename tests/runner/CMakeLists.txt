# Tests of the trial runner: descriptors, seeds, shards, results directories (in process), and
# `btit run/validate/merge/export-ompl` end to end through the real binary (tiny experiments).
add_executable(test_runner
  RunnerTestSupport.cpp
  DefaultsAgreementTest.cpp
  DescriptorTest.cpp
  DeterminismTest.cpp
  FamilySweepTest.cpp
  FaultInjectionTest.cpp
  PartsTest.cpp
  RecordConformanceTest.cpp
  ResultsDirectoryTest.cpp
  RunCommandTest.cpp
  ShardMergeExportTest.cpp
  MachineStatusTest.cpp)
target_link_libraries(test_runner PRIVATE btit_runner GTest::gtest_main)
target_compile_definitions(test_runner PRIVATE ${BTIT_TEST_DEFINITIONS} BTIT_BINARY="$<TARGET_FILE:btit>")
add_dependencies(test_runner btit)
gtest_discover_tests(test_runner TEST_PREFIX "runner." DISCOVERY_TIMEOUT 30)
