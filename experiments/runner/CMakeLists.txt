# The trial runner: experiment descriptors, worker processes, results directories, exports.

# defaults.json is compiled into the binary so that a result never depends on which copy of the
# file a run happened to find; editing it re-runs the configure step.
set(BTIT_DEFAULTS_JSON ${PROJECT_SOURCE_DIR}/experiments/defaults.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BTIT_DEFAULTS_JSON})
file(READ ${BTIT_DEFAULTS_JSON} BTIT_DEFAULTS_TEXT)
configure_file(DefaultsText.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/DefaultsText.cpp @ONLY)

# The build's git description, for version.json (the runtime one is read again when possible).
find_package(Git QUIET)
set(BTIT_GIT_DESCRIBE "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE BTIT_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE BTIT_GIT_RESULT)
  if(NOT BTIT_GIT_RESULT EQUAL 0)
    set(BTIT_GIT_DESCRIBE "unknown")
  endif()
endif()

add_library(btit_runner
  ${CMAKE_CURRENT_BINARY_DIR}/DefaultsText.cpp
  Descriptor.cpp
  Seeds.cpp
  Shard.cpp
  Version.cpp
  ResultsDirectory.cpp
  Trial.cpp
  Runner.cpp
  Progress.cpp
  Merge.cpp
  OmplExport.cpp)
target_link_libraries(btit_runner PUBLIC btit_algorithms btit_common nlohmann_json::nlohmann_json)
target_compile_definitions(btit_runner PRIVATE
  BTIT_VERSION="${PROJECT_VERSION}"
  BTIT_GIT_DESCRIBE="${BTIT_GIT_DESCRIBE}"
  BTIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
