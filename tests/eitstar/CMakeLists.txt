# Tests of the EIT* search core on explicit graphs: Dijkstra oracles on random directed graphs
# and the properties of EIT_SPEC Sec. 6.
add_executable(test_eitstar EffortSearchTest.cpp)
target_link_libraries(test_eitstar PRIVATE btit_eit btit_test_fixtures GTest::gtest_main)
target_compile_definitions(test_eitstar PRIVATE ${BTIT_TEST_DEFINITIONS})
gtest_discover_tests(test_eitstar TEST_PREFIX "eitstar." DISCOVERY_TIMEOUT 60)
