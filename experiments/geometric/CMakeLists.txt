# Geometric benchmarks beside OMPL's planners (README "btit in your own OMPL program").
add_executable(btit_geometric_bench geometric_bench.cpp)
target_link_libraries(btit_geometric_bench PRIVATE btit_planners btit_ompl)
set_target_properties(btit_geometric_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
