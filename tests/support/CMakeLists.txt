# Test fixtures, no part of the installed libraries: explicit in-memory graphs on which the two
# search cores are proven against Dijkstra (tests/btitstar, tests/eitstar).
add_library(btit_test_fixtures STATIC ExplicitGraph.cpp ExplicitEffortGraph.cpp)
target_link_libraries(btit_test_fixtures PUBLIC btit_search btit_eit btit_common)
