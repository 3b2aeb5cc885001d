add_executable(bench_steering bench_steering.cpp)
target_link_libraries(bench_steering PRIVATE btit_dynamics benchmark::benchmark)
set_target_properties(bench_steering PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Edges recorded from real runs (experiments/bench/data/*.edges.json): their file format.
add_library(btit_benchedges STATIC EdgeRecords.cpp)
target_link_libraries(btit_benchedges PUBLIC btit_common nlohmann_json::nlohmann_json)
target_include_directories(btit_benchedges PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(bench_collision bench_collision.cpp)
target_link_libraries(bench_collision PRIVATE btit_environments btit_kinodynamic btit_benchedges
                      benchmark::benchmark)
target_compile_definitions(bench_collision PRIVATE BTIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_collision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The batch graph of BTIT* on a real lab, shared by the search benchmarks and the recorder.
add_library(btit_benchgraph STATIC LabGraph.cpp)
target_link_libraries(btit_benchgraph PUBLIC btit_planners btit_algorithms btit_search)
target_include_directories(btit_benchgraph PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(btit_benchgraph PRIVATE BTIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Records open lists and successor keys of real BTIT* searches (experiments/bench/data/).
add_executable(bench_record bench_record.cpp)
target_link_libraries(bench_record PRIVATE btit_benchgraph nlohmann_json::nlohmann_json)
set_target_properties(bench_record PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Records the edges a real planning run checks (experiments/bench/data/*.edges.json).
add_executable(bench_record_edges bench_record_edges.cpp)
target_link_libraries(bench_record_edges PRIVATE btit_benchgraph btit_benchedges)
set_target_properties(bench_record_edges PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      ${PROJECT_BINARY_DIR}/bin)

# Termination checks, expansions, neighbour queries and BTIT*'s time per batch.
add_executable(bench_search bench_search.cpp TerminationBench.cpp)
target_link_libraries(bench_search PRIVATE btit_benchgraph nlohmann_json::nlohmann_json
                      benchmark::benchmark)
target_compile_definitions(bench_search PRIVATE BTIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_search PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Systems from problem files: inline copies of the built-in models against the models, and the
# general method on systems that are not graded.
add_executable(bench_systems bench_systems.cpp)
target_link_libraries(bench_systems PRIVATE btit_problem benchmark::benchmark)
target_compile_definitions(bench_systems PRIVATE BTIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_systems PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
