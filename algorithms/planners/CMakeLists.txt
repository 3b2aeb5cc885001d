# OMPL planners written in btit: BTIT* (on the search core in algorithms/btitstar) and EIT*
# (on the core in algorithms/eitstar); RandomGeometricGraph, the graph both search, and
# MotionChecks, the shared nested edge checks.
add_library(btit_planners BTITstar.cpp EITstar.cpp GraphStrategies.cpp MotionChecks.cpp PlannerCommon.cpp
  RandomGeometricGraph.cpp)
target_link_libraries(btit_planners PUBLIC btit_search btit_eit btit_kinodynamic btit_ompl btit_common)
install(TARGETS btit_planners EXPORT btitTargets)
btit_install_headers()
