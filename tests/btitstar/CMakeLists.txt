# Tests of the BTIT* search core: every policy against a Dijkstra oracle on random explicit
# graphs, MEET_SPEC's hand-checked graphs, and the search's contracts.
add_executable(test_btitstar
  DijkstraOracle.cpp
  RandomInstances.cpp
  OracleTest.cpp
  SpecGraphsTest.cpp
  SearchContractTest.cpp
  BatchesTest.cpp
  RecordingTest.cpp)
target_link_libraries(test_btitstar PRIVATE btit_search btit_test_fixtures GTest::gtest_main)
target_compile_definitions(test_btitstar PRIVATE ${BTIT_TEST_DEFINITIONS})
gtest_discover_tests(test_btitstar TEST_PREFIX "btitstar." DISCOVERY_TIMEOUT 60)
