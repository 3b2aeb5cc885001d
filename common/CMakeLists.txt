add_library(btit_common INTERFACE)
target_include_directories(btit_common INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${BTIT_INSTALL_INCLUDEDIR}>)
# btit's headers are C++20: a project that links btit compiles with it too.
target_compile_features(btit_common INTERFACE cxx_std_20)
install(TARGETS btit_common EXPORT btitTargets)
btit_install_headers()
