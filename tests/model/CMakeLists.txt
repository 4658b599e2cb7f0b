# Unit tests of the headless core (GoogleTest), one executable per unit; no
# Qt, so GoogleTest's own main.
function(reloki_model_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE reloki::model reloki::test_support GTest::gtest_main)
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
reloki_model_test(test_foxglove_client_message)
reloki_model_test(test_array_file)
# Outputs that never destroy data: inputs, devices, FIFOs, a full disk.
reloki_model_test(test_output_file)
reloki_model_test(test_estimator_allocations)
reloki_model_test(test_estimation_settings)
reloki_model_test(test_config_file)
reloki_model_test(test_sweep_grid)
# The round numbers of scales: chart ticks, the 3D view's enlargement.
reloki_model_test(test_nice_numbers)
# Tracks against the truth: RMS and the lag search (reloki track).
reloki_model_test(test_track_comparison)
reloki_model_test(test_config_checks)
# Typed and computed values checked before a board is written.
reloki_model_test(test_parameter_writes)
reloki_model_test(test_covariance_map)
reloki_model_test(test_neighbour_tracker)
reloki_model_test(test_ml_bearing_estimator)
reloki_model_test(test_bearing_bound)
reloki_model_test(test_accuracy_report)
target_link_libraries(test_accuracy_report PRIVATE nlohmann_json::nlohmann_json)
reloki_model_test(test_correction_table)
# Foxglove's well-known messages: field names, the uncertainty ellipsoid, the schemas advertised.
reloki_model_test(test_foxglove_schemas)
target_link_libraries(test_foxglove_schemas PRIVATE nlohmann_json::nlohmann_json)
# Swarm poses: the yaw-pitch-roll convention and the status names.
reloki_model_test(test_swarm_pose)
# Relative poses of a swarm: exact recovery, observability, outliers, joining and leaving.
reloki_model_test(test_swarm_estimator)
