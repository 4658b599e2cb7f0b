# bench/measure: the measurements the programs run, `reloki bench`'s hot
# paths and the statistics, clocks and printing both benchmarks share.
# Always built (the CLI links it); the Google Benchmark suites beside it
# are optional (RELOKI_BUILD_BENCH).
add_library(reloki_measure STATIC
  BenchFigures.h BenchFigures.cpp
  HotPathBench.h HotPathBench.cpp
)
add_library(reloki::measure ALIAS reloki_measure)
target_include_directories(reloki_measure PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_measure PUBLIC reloki::model reloki::device reloki::sim reloki::chart_data Qt6::Core)
reloki_qt_defaults(reloki_measure)
