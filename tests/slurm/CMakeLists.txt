# The cluster path against a real Slurm: a single-node cluster started by the test itself
# (slurm_test.sh; Debian's slurm-wlm and munge, as root). Each run has its own scratch
# directory, munge socket and TCP ports, so two runs at once (two build trees) do not meet.
# Not in the sanitizer build: what it adds over the suites there is the scheduler and the
# scripts, which instrumentation does not change, while the C++ it runs (status, merge, the
# machine record, the runner's signals) is tested under the sanitizers by tests/runner.
if(NOT BTIT_SANITIZE)
  add_test(NAME slurm.array_cancel_resume
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(slurm.array_cancel_resume PROPERTIES LABELS slurm TIMEOUT 600)
endif()
