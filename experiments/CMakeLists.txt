add_subdirectory(runner)

# The command-line parsers of btit and of the measurement programs (experiments/cli/Parse.h).
add_library(btit_cli_parse STATIC cli/Parse.cpp)
target_link_libraries(btit_cli_parse PUBLIC btit_common Eigen3::Eigen)

add_executable(btit
  cli/main.cpp
  cli/SteerCommand.cpp
  cli/PlanCommand.cpp
  cli/SolutionWriter.cpp
  cli/RunCommand.cpp
  cli/ResultsCommands.cpp)
target_link_libraries(btit PRIVATE btit_runner btit_cli_parse btit_algorithms btit_dynamics btit_common)
set_target_properties(btit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_subdirectory(bench)

add_subdirectory(geometric)

add_subdirectory(theorem1)
