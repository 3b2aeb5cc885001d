add_library(btit_common INTERFACE)
target_include_directories(btit_common INTERFACE ${PROJECT_SOURCE_DIR})
