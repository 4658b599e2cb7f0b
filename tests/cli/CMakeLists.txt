# End-to-end tests of the `reloki` command line: the real binary, run as a
# user runs it, checked against the independent reference in tests/support.
add_executable(test_estimate_cli test_estimate_cli.cpp)
target_link_libraries(test_estimate_cli PRIVATE Eigen3::Eigen Qt6::Core reloki::test_support GTest::gtest_main)
target_compile_definitions(test_estimate_cli PRIVATE
  RELOKI_CLI="$<TARGET_FILE:reloki>"
  RELOKI_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
reloki_qt_defaults(test_estimate_cli)
add_dependencies(test_estimate_cli reloki)
gtest_discover_tests(test_estimate_cli
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 180)

# The option table every command declares its options in (app/CommandOptions.h).
add_executable(test_command_options test_command_options.cpp)
target_link_libraries(test_command_options PRIVATE reloki::cli_support reloki::test_main)
reloki_qt_defaults(test_command_options)
gtest_discover_tests(test_command_options
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 60)
