# btit_theorem1: Theorem 1 of the paper measured on random kinodynamic RGGs, every termination
# policy against Dijkstra (README.md here). Its --json output feeds paper/README.md.
add_executable(btit_theorem1 theorem1.cpp)
target_link_libraries(btit_theorem1 PRIVATE btit_search btit_dynamics btit_environments
                                            btit_cli_parse nlohmann_json::nlohmann_json)
set_target_properties(btit_theorem1 PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_definitions(btit_theorem1 PRIVATE BTIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
