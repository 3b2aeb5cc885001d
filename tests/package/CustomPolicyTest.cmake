# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DGENERATOR=... [-DLAUNCHER=ccache]
#       -DBTIT=build/bin/btit -P CustomPolicyTest.cmake
# examples/custom_policy end to end (docs/EXTENDING.md): install btit into a temporary prefix,
# configure and build the example against the prefix alone, run its own tests (the policy against
# Dijkstra, listed, a value of BTIT*'s termination), then run its experiment descriptor with the
# example's program and check that every configuration, the new policy's included, ran and
# solved, that the analysis reads the results, and that the plain btit refuses the descriptor.
# Fails (FATAL_ERROR) at the first step that does not do what EXTENDING.md promises.
cmake_minimum_required(VERSION 3.22)  # quoted arguments are strings (CMP0054)

include(${CMAKE_CURRENT_LIST_DIR}/PackageSupport.cmake)
set(example ${WORK_DIR}/example)
set(results ${WORK_DIR}/results)
set(descriptor ${SOURCE_DIR}/examples/custom_policy/custom_policy_dir.json)

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
run("configure the example" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/custom_policy -B ${example}
    ${configure_args})
run("build the example" ${CMAKE_COMMAND} --build ${example})
run("the example's tests" ${CMAKE_CTEST_COMMAND} --test-dir ${example} --output-on-failure)
message(STATUS "${output}")
run("the example's oracle" ${example}/policy_oracle)
message(STATUS "${output}")

# The experiment, run by the program that registered the policy (2 short trials each).
run("custom_btit validate" ${example}/custom_btit validate ${descriptor})
run("custom_btit run" ${example}/custom_btit run ${descriptor} --out ${results} --trials 2
    --time 0.5 --jobs 1 --progress lines)
file(STRINGS ${results}/trials.jsonl records)
list(LENGTH records count)
if(NOT count EQUAL 6)
  message(FATAL_ERROR "expected 6 trial records (3 configurations x 2 trials), got ${count}")
endif()
foreach(policy meet meet-safe meet-safe-within-5pct)
  set(solved 0)
  foreach(record IN LISTS records)
    string(JSON label GET "${record}" label)
    string(JSON status GET "${record}" status)
    string(JSON termination GET "${record}" parameters termination)
    if(label STREQUAL "BTIT* termination=${policy}")
      if(NOT termination STREQUAL policy)
        message(FATAL_ERROR "${label} ran with termination=${termination}")
      endif()
      if(status STREQUAL "solved")
        math(EXPR solved "${solved} + 1")
      endif()
    endif()
  endforeach()
  if(NOT solved EQUAL 2)
    message(FATAL_ERROR "BTIT* termination=${policy}: ${solved} of 2 trials solved:\n${records}")
  endif()
endforeach()
run("summarize.py" /usr/bin/python3 ${SOURCE_DIR}/analysis/summarize.py ${results})
if(NOT output MATCHES "meet-safe-within-5pct")
  message(FATAL_ERROR "the summary does not show the new policy:\n${output}")
endif()
message(STATUS "${output}")

# The plain btit does not know the policy and says so (exit status 2, naming it).
execute_process(COMMAND ${BTIT} validate ${descriptor} RESULT_VARIABLE status
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 2 OR NOT err MATCHES "meet-safe-within-5pct")
  message(FATAL_ERROR "btit validate did not refuse the unknown policy (${status}):\n${out}\n${err}")
endif()
message(STATUS "btit without the policy: ${err}")
