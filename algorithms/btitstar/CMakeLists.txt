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

