# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DVERSION=0.3.0 -DGENERATOR=...
#       [-DLAUNCHER=ccache] -DSTATISTICS=/usr/bin/ompl_benchmark_statistics -P PackageTest.cmake
# Fails (FATAL_ERROR) at the first step that does not do what the package promises.

include(${CMAKE_CURRENT_LIST_DIR}/PackageSupport.cmake)

# 1. Install.
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file include/btit/btit.h include/btit/algorithms/planners/BTITstar.h
             include/btit/algorithms/kinodynamic/KinodynamicSetup.h include/btit/common/Error.h
             lib/cmake/btit/btitConfig.cmake lib/cmake/btit/btitConfigVersion.cmake
             lib/cmake/btit/btitTargets.cmake)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${prefix}/${file}")
  endif()
endforeach()
file(READ ${prefix}/lib/cmake/btit/btitTargets.cmake targets)
foreach(leak ${SOURCE_DIR} ${BUILD_DIR} ompl-1.5)
  string(FIND "${targets}" "${leak}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "btitTargets.cmake names ${leak}: the export is not relocatable")
  endif()
endforeach()

# The programs, run from the prefix alone: an installed descriptor (its problem and world found
# beside it under share/btit/), its trials recorded, and an installed analysis script reading them.
foreach(file bin/btit bin/btit_theorem1 share/btit/experiments/paper/dir.json
             share/btit/environments/worlds/lab_dir.problem.json share/btit/analysis/summarize.py)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${prefix}/${file}")
  endif()
endforeach()
set(results ${WORK_DIR}/results)
run("the installed btit" ${prefix}/bin/btit run ${prefix}/share/btit/experiments/paper/dir.json
    --out ${results} --trials 1 --time 0.05 --jobs 2 --progress lines)
file(STRINGS ${results}/trials.jsonl records)
list(LENGTH records count)
if(NOT count EQUAL 5)
  message(FATAL_ERROR "the installed btit recorded ${count} trials of paper/dir.json, not 5")
endif()
run("the installed summarize.py" /usr/bin/python3 ${prefix}/share/btit/analysis/summarize.py
    ${results})
if(NOT output MATCHES "BTIT\\*")
  message(FATAL_ERROR "summarize.py from the prefix did not list BTIT*:\n${output}")
endif()

# 2. Versions: the installed one is found, a newer minor version is refused with CMake's message.
set(probe ${WORK_DIR}/version)
file(WRITE ${probe}/CMakeLists.txt
     "cmake_minimum_required(VERSION 3.22)\nproject(probe LANGUAGES CXX)\n"
     "find_package(btit \${REQUESTED} CONFIG REQUIRED)\n"
     "if(NOT TARGET btit::btit)\n  message(FATAL_ERROR \"no btit::btit\")\nendif()\n"
     "message(STATUS \"found btit \${btit_VERSION}\")\n")
# The installed major.minor is found; the next minor version is refused (0.x: a minor version may
# change the interface).
string(REGEX MATCH "^([0-9]+)\\.([0-9]+)" _ "${VERSION}")
set(same "${CMAKE_MATCH_1}.${CMAKE_MATCH_2}")
math(EXPR next_minor "${CMAKE_MATCH_2} + 1")
set(newer "${CMAKE_MATCH_1}.${next_minor}")
run("find_package(btit ${same})" ${CMAKE_COMMAND} -S ${probe} -B ${probe}/ok ${configure_args}
    -DREQUESTED=${same})
if(NOT output MATCHES "found btit ${VERSION}")
  message(FATAL_ERROR "find_package(btit ${same}) did not report ${VERSION}:\n${output}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${probe} -B ${probe}/newer ${configure_args}
                -DREQUESTED=${newer}
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(status EQUAL 0 OR NOT err MATCHES "compatible[ \t\r\n]+with requested version \"${newer}\"")
  message(FATAL_ERROR "find_package(btit ${newer}) was not refused cleanly (${status}):\n${out}\n${err}")
endif()

# 3. The example, against the prefix only.
set(example ${WORK_DIR}/example)
run("configure the example" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/ompl_program -B ${example}
    ${configure_args})
run("build the example" ${CMAKE_COMMAND} --build ${example})
set(log ${WORK_DIR}/benchmark.log)
set(problem ${SOURCE_DIR}/environments/worlds/wall_gap_di.problem.json)
run("run the example" ${example}/ompl_program ${log} --time 0.2 --runs 2 --problem ${problem})
message(STATUS "${output}")
if(NOT output MATCHES "BTIT\\*: Exact solution, cost [0-9.]+, [0-9]+ states, path valid")
  message(FATAL_ERROR "the example's BTIT* path is not reported valid:\n${output}")
endif()
if(NOT output MATCHES "wall_gap_di.problem.json: Exact solution, cost [0-9.]+, path valid")
  message(FATAL_ERROR "the example's kinodynamic BTIT* path is not reported valid:\n${output}")
endif()

# 4. The log, read by OMPL's own tool into a database with the five planners and their runs.
if(NOT STATISTICS)
  message(FATAL_ERROR "ompl_benchmark_statistics not found")
endif()
set(db ${WORK_DIR}/benchmark.db)
run("ompl_benchmark_statistics" ${STATISTICS} ${log} -d ${db})
run("read the database" /usr/bin/python3 -c
    "import sqlite3, sys\n\
db = sqlite3.connect(sys.argv[1])\n\
rows = db.execute('SELECT plannerConfigs.name, COUNT(*), SUM(runs.solved) FROM runs JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id GROUP BY plannerConfigs.name').fetchall()\n\
print(rows)\n\
names = sorted(name.split('_', 1)[-1] for name, _, _ in rows)\n\
assert names == sorted(['BTITstar', 'EITstar', 'BITstar', 'ABITstar', 'AITstar']), names\n\
assert all(count == 2 for _, count, _ in rows), rows\n\
assert all(solved == 2 for name, _, solved in rows if name.endswith(('BTITstar', 'EITstar'))), rows\n" ${db})
message(STATUS "database: ${output}")
