# Google Benchmark suite: the cost of the hot paths, for profiling. Figures
# and budgets are kept in docs/performance.md.
find_package(benchmark REQUIRED)

add_executable(bench_estimator bench_estimator.cpp)
target_link_libraries(bench_estimator PRIVATE reloki::model benchmark::benchmark)
reloki_target_defaults(bench_estimator)

if(RELOKI_BUILD_TESTS)
  # A short run proves the suite builds and runs; figures come from full runs.
  add_test(NAME bench_estimator_smoke COMMAND bench_estimator --benchmark_min_time=0.01)
  set_tests_properties(bench_estimator_smoke PROPERTIES LABELS bench TIMEOUT 120)
endif()
