# The parameter table's generator: model/'s schema printed as C data.
add_library(reloki_param_table_source STATIC ParamTableSource.h ParamTableSource.cpp)
add_library(reloki::param_table_source ALIAS reloki_param_table_source)
target_include_directories(reloki_param_table_source PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_param_table_source PUBLIC reloki::model)
reloki_target_defaults(reloki_param_table_source)

add_executable(reloki-param-table param_table_main.cpp)
target_link_libraries(reloki-param-table PRIVATE reloki::param_table_source)
reloki_target_defaults(reloki-param-table)
