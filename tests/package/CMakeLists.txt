# The installed package end to end: install into a temporary prefix, run the installed btit on
# an installed descriptor and summarize.py on its results, check find_package's version
# handling, configure and build examples/ompl_program against the prefix, run it, and read its
# benchmark log with ompl_benchmark_statistics into a SQLite database.
find_program(BTIT_OMPL_BENCHMARK_STATISTICS ompl_benchmark_statistics)
add_test(NAME package.install_example_benchmark
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DVERSION=${PROJECT_VERSION}
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -DSTATISTICS=${BTIT_OMPL_BENCHMARK_STATISTICS}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/PackageTest.cmake)
set_tests_properties(package.install_example_benchmark PROPERTIES TIMEOUT 600 LABELS package)

# examples/custom_policy end to end: a termination policy of one's own, built against the
# installed package, checked against Dijkstra, and run from its experiment descriptor.
add_test(NAME package.custom_policy
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/custom_policy
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -DBTIT=$<TARGET_FILE:btit>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/CustomPolicyTest.cmake)
set_tests_properties(package.custom_policy PROPERTIES TIMEOUT 900 LABELS package)
