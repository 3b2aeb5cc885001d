# OMPL planners written in btit: BTIT* (on the search core in algorithms/btitstar);
# MotionChecks, the shared nested edge checks.
add_library(btit_planners BTITstar.cpp MotionChecks.cpp)
target_link_libraries(btit_planners PUBLIC btit_search btit_kinodynamic btit_ompl btit_common)
