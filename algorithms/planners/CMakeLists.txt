# OMPL planners written in btit: BTIT* (on the search core in algorithms/btitstar).
add_library(btit_planners BTITstar.cpp)
target_link_libraries(btit_planners PUBLIC btit_search btit_ompl btit_common)
