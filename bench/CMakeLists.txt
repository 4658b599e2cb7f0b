# Google Benchmark suite: the cost of the hot paths, for profiling. Figures
# and budgets are kept in docs/performance.md.
find_package(benchmark REQUIRED)

add_executable(bench_estimator bench_estimator.cpp)
target_link_libraries(bench_estimator PRIVATE reloki::model benchmark::benchmark)
reloki_target_defaults(bench_estimator)

add_executable(bench_decoder bench_decoder.cpp)
target_link_libraries(bench_decoder PRIVATE reloki::device benchmark::benchmark)
reloki_qt_defaults(bench_decoder)

add_executable(bench_recorder bench_recorder.cpp)
target_link_libraries(bench_recorder PRIVATE reloki::device benchmark::benchmark)
reloki_qt_defaults(bench_recorder)

add_executable(bench_covmap bench_covmap.cpp)
target_link_libraries(bench_covmap PRIVATE reloki::model benchmark::benchmark)
target_compile_definitions(bench_covmap PRIVATE RELOKI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
reloki_target_defaults(bench_covmap)

# The swarm estimator with 16 boards at 20 RPP/s each (docs/swarm.md).
add_executable(bench_swarm bench_swarm.cpp)
target_link_libraries(bench_swarm PRIVATE reloki::model benchmark::benchmark)
reloki_target_defaults(bench_swarm)

# A recorded session for the replay comes from the tests' session writer;
# the pipeline alone runs on the simulator's session in memory.
add_executable(bench_replay bench_replay.cpp)
target_link_libraries(bench_replay PRIVATE reloki::device reloki::sim Qt6::Sql benchmark::benchmark)
target_include_directories(bench_replay PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
reloki_qt_defaults(bench_replay)

if(RELOKI_BUILD_TESTS)
  # A short run proves the suite builds and runs; figures come from full runs.
  add_test(NAME bench_estimator_smoke COMMAND bench_estimator --benchmark_min_time=0.01)
  add_test(NAME bench_decoder_smoke COMMAND bench_decoder --benchmark_min_time=0.01)
  add_test(NAME bench_recorder_smoke COMMAND bench_recorder --benchmark_min_time=0.01 --benchmark_filter=/2000/)
  set_tests_properties(bench_recorder_smoke PROPERTIES LABELS bench TIMEOUT 120)
  add_test(NAME bench_replay_smoke COMMAND bench_replay --benchmark_min_time=0.01 --session-minutes=0.5)
  set_tests_properties(bench_replay_smoke PROPERTIES LABELS bench TIMEOUT 300)
  set_tests_properties(bench_estimator_smoke bench_decoder_smoke PROPERTIES LABELS bench TIMEOUT 120)
  add_test(NAME bench_covmap_smoke COMMAND bench_covmap --benchmark_min_time=0.01)
  set_tests_properties(bench_covmap_smoke PROPERTIES LABELS bench TIMEOUT 120)
  add_test(NAME bench_swarm_smoke COMMAND bench_swarm --benchmark_min_time=0.01)
  set_tests_properties(bench_swarm_smoke PROPERTIES LABELS bench TIMEOUT 120)
endif()
