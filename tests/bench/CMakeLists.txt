# Every benchmark runs once, for about a millisecond, so that none of them rots: bench_search
# per family (Scaling only at 100 and 300 samples: one batch of 10^4 quadrotor samples takes
# about 30 s; RunBatches only at 300: a run to 10^4 quadrotor samples takes about a minute;
# InSitu only on the DI lab: the quadrotor's searches take about a second each),
# bench_steering and bench_collision whole. The numbers are not checked here;
# analysis/bench_report.py reports them (experiments/bench/README.md).
set(BTIT_BENCH_QUICK --benchmark_min_time=0.001)
foreach(family Termination TerminationLq Expansion Neighbours)
  add_test(NAME bench.search.${family}
           COMMAND bench_search ${BTIT_BENCH_QUICK} --benchmark_filter=^${family}/)
endforeach()
add_test(NAME bench.search.InSitu
         COMMAND bench_search ${BTIT_BENCH_QUICK} "--benchmark_filter=^InSitu/di/")
add_test(NAME bench.search.Scaling
         COMMAND bench_search ${BTIT_BENCH_QUICK} "--benchmark_filter=^Scaling/.*/(100|300)/")
add_test(NAME bench.search.RunBatches
         COMMAND bench_search ${BTIT_BENCH_QUICK} "--benchmark_filter=^RunBatches/.*/300/")
add_test(NAME bench.steering COMMAND bench_steering ${BTIT_BENCH_QUICK})
add_test(NAME bench.collision COMMAND bench_collision ${BTIT_BENCH_QUICK})
# A filter that matches nothing makes Google Benchmark exit 0 with no output: fail on that.
set_tests_properties(bench.search.Termination bench.search.TerminationLq bench.search.Expansion
                     bench.search.Neighbours bench.search.Scaling bench.search.InSitu
                     bench.search.RunBatches
                     PROPERTIES FAIL_REGULAR_EXPRESSION "Failed to match any benchmarks")
# The recorder on a small batch graph (its output format is what bench_search loads).
add_test(NAME bench.record
         COMMAND bench_record --problem environments/worlds/lab_dir.problem.json --samples 600
                 --seed 1 --out ${CMAKE_CURRENT_BINARY_DIR}/lab_dir_small.open.json
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
