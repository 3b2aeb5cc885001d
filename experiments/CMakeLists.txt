add_subdirectory(runner)

# The command-line parsers of btit and of the measurement programs (experiments/cli/Parse.h).
add_library(btit_cli_parse STATIC cli/Parse.cpp)
target_link_libraries(btit_cli_parse PUBLIC btit_common Eigen3::Eigen)

# The subcommands and their parsers (experiments/cli/Options.h) as a library: the btit
# executable is main.cpp over it (btit::cli::main, CommandLine.h), the cli fuzz target calls the
# parsers directly, and a program that registers its own components links it to be btit with
# them (examples/custom_policy, through the installed btit::btit_cli).
#
# The page of `btit view` (view/page.*), compiled into the tool (view/embed.cmake).
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/ViewerAssets.cpp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/view
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/ViewerAssets.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/view/embed.cmake
  DEPENDS view/page.html view/page.js view/page.css view/embed.cmake
  COMMENT "Embedding the btit view page")
find_package(ZLIB REQUIRED)
add_library(btit_cli
  cli/CommandLine.cpp
  cli/ListCommand.cpp
  cli/Options.cpp
  cli/SteerCommand.cpp
  cli/PlanCommand.cpp
  cli/SolutionWriter.cpp
  cli/RunCommand.cpp
  cli/ResultsCommands.cpp
  cli/RecordingFile.cpp
  cli/ViewCommand.cpp
  cli/WorldCommand.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/ViewerAssets.cpp)
target_link_libraries(btit_cli PUBLIC btit_runner btit_cli_parse btit_algorithms btit_dynamics
  btit_recording btit_common PRIVATE ZLIB::ZLIB)
install(TARGETS btit_cli_parse btit_cli EXPORT btitTargets)
btit_install_headers(cli)

add_executable(btit cli/main.cpp)
target_link_libraries(btit PRIVATE btit_cli)
set_target_properties(btit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_subdirectory(bench)

add_subdirectory(geometric)

add_subdirectory(theorem1)
