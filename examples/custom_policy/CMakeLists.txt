# A termination policy of one's own, in a project of its own against the installed btit
# (docs/EXTENDING.md):
#   cmake -S examples/custom_policy -B build-policy -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-policy && (cd build-policy && ctest)
cmake_minimum_required(VERSION 3.22)
project(btit_custom_policy LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(btit 0.3 CONFIG REQUIRED)

# btit's command line with the policy registered: btit::btit_cli holds every subcommand.
add_executable(custom_btit main.cpp)
target_link_libraries(custom_btit PRIVATE btit::btit btit::btit_cli)

# The policy against Dijkstra on random explicit graphs.
add_executable(policy_oracle policy_oracle.cpp)
target_link_libraries(policy_oracle PRIVATE btit::btit)

enable_testing()
add_test(NAME policy_oracle COMMAND policy_oracle)
# The policy is registered: listed, and a value BTIT*'s termination parameter accepts.
add_test(NAME listed COMMAND custom_btit list termination)
set_tests_properties(listed PROPERTIES PASS_REGULAR_EXPRESSION "meet-safe-within-5pct ")
add_test(NAME parameter COMMAND custom_btit plan --planner btitstar --list-params)
set_tests_properties(parameter PROPERTIES PASS_REGULAR_EXPRESSION
                     "termination = first-intersection-then-meet .*meet-safe-within-5pct")
