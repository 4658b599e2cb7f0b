# Tests of the simulated board (device/sim) and the parameter schema.
function(reloki_sim_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE reloki::sim reloki::test_main ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  reloki_qt_defaults(${name})
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS unit TIMEOUT 180)
endfunction()

reloki_sim_test(test_parameter_schema)
reloki_sim_test(test_sim_physics)
reloki_sim_test(test_sim_poses)
reloki_sim_test(test_simulated_board)
reloki_sim_test(test_misbehaviours)
reloki_sim_test(test_board_wire)
reloki_sim_test(test_bench_load)
reloki_sim_test(test_simulated_session)
reloki_sim_test(test_fault_injector)
reloki_sim_test(test_sim_link Qt6::Test)
reloki_sim_test(test_simulated_sweep_recording Qt6::Test)
# `reloki track`'s evaluation: the receiver's tracks against the truth.
reloki_sim_test(test_tracking_evaluation)

# End to end: the real `reloki sim --pty` binary read through a pty.
reloki_sim_test(test_sim_pty)
target_compile_definitions(test_sim_pty PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
add_dependencies(test_sim_pty reloki)
