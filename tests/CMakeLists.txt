include(GoogleTest)
# Shared paths for tests: the repository root (worlds, reference files under ../shared).
set(BTIT_TEST_DEFINITIONS
    BTIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BTIT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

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

# The Python analysis tools (render.py, worldcheck.py) with Debian's interpreter and packages.
add_test(NAME analysis.python
         COMMAND /usr/bin/python3 -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/analysis
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
