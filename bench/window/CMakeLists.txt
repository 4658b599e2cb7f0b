# bench/window: the benches `reloki-station --bench` runs on the real
# window, through the BenchWindow interface MainWindow implements; timing
# the window's refreshes and repaints, and its memory over a replay.
# Qt Widgets, never app/ or VTK: tests drive them on a window of their own.
add_library(reloki_window_bench STATIC
  BenchWindow.h
  StationBenchLoad.h
  StationBench.h StationBench.cpp
  ReplayMemoryBench.h ReplayMemoryBench.cpp
)
add_library(reloki::window_bench ALIAS reloki_window_bench)
target_include_directories(reloki_window_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_window_bench PUBLIC
  reloki::measure reloki::model reloki::device reloki::sim reloki::services reloki::widgets Qt6::Widgets)
reloki_qt_defaults(reloki_window_bench)
