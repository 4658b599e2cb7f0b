# Unit tests of the headless core (GoogleTest), one executable per unit.
function(reloki_model_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE reloki::model GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  reloki_target_defaults(${name})
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS unit TIMEOUT 120)
endfunction()

reloki_model_test(test_carrier_geometry)
reloki_model_test(test_bearing_estimator)
reloki_model_test(test_bias_calibration)
reloki_model_test(test_bias_calibration_collector)
reloki_model_test(test_estimate_csv)
reloki_model_test(test_array_file)
reloki_model_test(test_estimator_allocations)
reloki_model_test(test_estimation_settings)
reloki_model_test(test_config_file)
reloki_model_test(test_config_checks)
reloki_model_test(test_covariance_map)
reloki_model_test(test_correction_table)
