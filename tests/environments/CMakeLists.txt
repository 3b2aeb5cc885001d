# Tests of the environments module: the World JSON contract and collision checking.
add_executable(test_environments
  test_World.cpp
  test_CollisionChecker.cpp
  test_WorldFamilies.cpp
  test_BlockQueries.cpp)
target_link_libraries(test_environments PRIVATE btit_environments GTest::gtest_main)
target_compile_definitions(test_environments PRIVATE ${BTIT_TEST_DEFINITIONS})
# The prefix lets `ctest -R environments` select this module.
gtest_discover_tests(test_environments TEST_PREFIX "environments.")
