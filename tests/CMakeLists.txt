include(GoogleTest)
# Under the sanitizers the test lists are read when CTest runs, not after each link: a build
# then never runs an instrumented binary, and CTest's environment (scripts/test.sh --sanitize
# sets the sanitizer options) applies to the listing too.
if(BTIT_SANITIZE)
  set(CMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_MODE PRE_TEST)
endif()
# Paths for tests: the repository root (worlds, problems, test data).
set(BTIT_TEST_DEFINITIONS BTIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(support)
add_subdirectory(dynamics)
add_subdirectory(environments)
add_subdirectory(algorithms)
add_subdirectory(btitstar)
add_subdirectory(eitstar)
add_subdirectory(planners)
add_subdirectory(experiments)
add_subdirectory(runner)
add_subdirectory(bench)
add_subdirectory(package)
add_subdirectory(slurm)
add_subdirectory(fuzz)

# The Python analysis tools (render.py, worldcheck.py) with Debian's interpreter and packages.
add_test(NAME analysis.python
         COMMAND /usr/bin/python3 -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/analysis
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Every committed result is what its committed descriptor describes, or paper/results/
# conformance.json says how it differs (the report marks it "not as described"): the test fails
# when an experiment listed there conforms or an unlisted one does not (analysis/conformance.py).
add_test(NAME paper.conformance
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/analysis/conformance.py paper/results
                 --check --btit $<TARGET_FILE:btit>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# scripts/reproduce.sh --quick in a clean export makes a new study and writes nothing tracked.
add_test(NAME repository.reproduce
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/repository/check_reproduce.py
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(repository.reproduce PROPERTIES TIMEOUT 900)

# The page of `btit view` in headless Chromium (docs/RECORDING.md): two recorded plans, the
# page from file://, the first meeting's step and cost, both tree colours in the canvas, no
# console error; screenshots into the build tree.
add_test(NAME view.browser
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/view/test_view_browser.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(view.browser PROPERTIES LABELS browser TIMEOUT 600
  ENVIRONMENT "BTIT_BINARY=$<TARGET_FILE:btit>;BTIT_SOURCE_DIR=${PROJECT_SOURCE_DIR};BTIT_TEST_OUT=${PROJECT_BINARY_DIR}/tests/view")

# The repository stands alone: no file reads, links or cites a path outside it.
add_test(NAME repository.standalone
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/repository/check_standalone.py
                 ${PROJECT_SOURCE_DIR})

# What derives from the component registries (the docs' generated tables, the ablation
# descriptors' configurations) is what this build's `btit list` says (scripts/sync-components.py).
add_test(NAME repository.components
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/sync-components.py --check
                 --btit $<TARGET_FILE:btit>)

# The standalone check's rules themselves (cited documents), on small trees.
add_test(NAME repository.standalone_rules
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/repository/test_check_standalone.py)

# Every source file of a module (a folder with CMakeLists.txt and README.md) is listed in its
# README, and docs/modules.dot is the module map CMake draws now (scripts/module-map.sh).
add_test(NAME repository.module_readmes
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/repository/check_module_readmes.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME repository.module_map
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/module-map.sh --check)
set_tests_properties(repository.module_map PROPERTIES TIMEOUT 300)

# Every C++ file (but those still listed as pending in the script) follows .clang-format.
add_test(NAME repository.format
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/repository/check_format.py
                 ${PROJECT_SOURCE_DIR})
