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
