add_subdirectory(runner)

add_executable(btit
  cli/main.cpp
  cli/Parse.cpp
  cli/SteerCommand.cpp
  cli/PlanCommand.cpp
  cli/SolutionWriter.cpp
  cli/RunCommand.cpp
  cli/ResultsCommands.cpp)
target_link_libraries(btit PRIVATE btit_runner btit_algorithms btit_dynamics btit_common)
set_target_properties(btit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_subdirectory(bench)

add_subdirectory(geometric)
