# BTIT* search core (no OMPL): the bidirectional search, its graph interface and its
# termination policies, provable against an oracle on explicit graphs (tests/support).
add_library(btit_search
  SearchModes.cpp
  SearchState.cpp
  TerminationPolicy.cpp
  MeetSafeTermination.cpp
  MeetTermination.cpp
  FirstIntersectionThenMeetTermination.cpp
  MmTermination.cpp
  BidirectionalSearch.cpp)
target_link_libraries(btit_search PUBLIC btit_common)
install(TARGETS btit_search EXPORT btitTargets)
btit_install_headers()

# Theorem 1 of the paper, measured on random kinodynamic RGGs.
add_executable(btit_theorem1 tools/theorem1.cpp)
target_link_libraries(btit_theorem1 PRIVATE btit_search btit_dynamics btit_environments
                                            nlohmann_json::nlohmann_json)
set_target_properties(btit_theorem1 PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_definitions(btit_theorem1 PRIVATE BTIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
