# The trial runner: experiment descriptors, worker processes, results directories, exports.

# defaults.json is compiled into the binary so that a result never depends on which copy of the
# file a run happened to find; editing it re-runs the configure step.
set(BTIT_DEFAULTS_JSON ${PROJECT_SOURCE_DIR}/experiments/defaults.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BTIT_DEFAULTS_JSON})
file(READ ${BTIT_DEFAULTS_JSON} BTIT_DEFAULTS_TEXT)
configure_file(DefaultsText.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/DefaultsText.cpp @ONLY)
# The trial record schema likewise: btit checks records with the schema it was built with, and
# analysis/trial_records.py reads the same file from the source tree.
set(BTIT_TRIAL_RECORD_SCHEMA ${PROJECT_SOURCE_DIR}/experiments/trial_record.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BTIT_TRIAL_RECORD_SCHEMA})
file(READ ${BTIT_TRIAL_RECORD_SCHEMA} BTIT_TRIAL_RECORD_SCHEMA_TEXT)
configure_file(TrialRecordSchemaText.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/TrialRecordSchemaText.cpp
               @ONLY)

# The build's git description, for version.json (the runtime one is read again when possible):
# read at every build, not at configure time, so that it names the commit the binary is built
# from; the header is rewritten only when the description changes.
set(BTIT_GIT_DESCRIBE_HEADER ${CMAKE_CURRENT_BINARY_DIR}/GitDescribe.h)
add_custom_target(btit_git_describe
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${BTIT_GIT_DESCRIBE_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitDescribe.cmake
  BYPRODUCTS ${BTIT_GIT_DESCRIBE_HEADER}
  COMMENT "Reading git describe"
  VERBATIM)

add_library(btit_runner
  ${CMAKE_CURRENT_BINARY_DIR}/DefaultsText.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/TrialRecordSchemaText.cpp
  Descriptor.cpp
  Families.cpp
  Seeds.cpp
  Shard.cpp
  Version.cpp
  ResultsDirectory.cpp
  TrialRecord.cpp
  Trial.cpp
  Runner.cpp
  Progress.cpp
  Machine.cpp
  Merge.cpp
  Status.cpp
  OmplExport.cpp)
target_link_libraries(btit_runner PUBLIC btit_algorithms btit_common nlohmann_json::nlohmann_json)
target_compile_definitions(btit_runner PRIVATE
  BTIT_VERSION="${PROJECT_VERSION}"
  BTIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(btit_runner PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(btit_runner btit_git_describe)
install(TARGETS btit_runner EXPORT btitTargets)
btit_install_headers()
