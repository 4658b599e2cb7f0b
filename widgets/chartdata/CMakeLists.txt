# widgets/chartdata: what the charts draw, computed without a widget (Qt Core
# only): the min/max decimation of a trace. The CLI's bench links it alone.
add_library(reloki_chart_data STATIC
  MinMaxDecimator.h MinMaxDecimator.cpp
)
add_library(reloki::chart_data ALIAS reloki_chart_data)
target_include_directories(reloki_chart_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_chart_data PUBLIC Qt6::Core)
reloki_qt_defaults(reloki_chart_data)
