# EIT* search core (no OMPL): the reverse and forward searches over an abstract EffortGraph,
# their queues and edge records, provable against Dijkstra on explicit graphs (tests/support).
add_library(btit_eit Queues.cpp EffortSearch.cpp)
target_link_libraries(btit_eit PUBLIC btit_common)
install(TARGETS btit_eit EXPORT btitTargets)
btit_install_headers()
