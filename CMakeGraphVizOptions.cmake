# What `cmake --graphviz` draws (scripts/module-map.sh, docs/modules.dot): btit's own libraries
# and programs and their links, without third-party libraries or test binaries.
set(GRAPHVIZ_GRAPH_NAME "btit")
set(GRAPHVIZ_EXTERNAL_LIBS FALSE)
set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)
set(GRAPHVIZ_GENERATE_DEPENDERS FALSE)
set(GRAPHVIZ_IGNORE_TARGETS "^test_" "^btit::" "^btit_btit$" "^btit_ompl$")
