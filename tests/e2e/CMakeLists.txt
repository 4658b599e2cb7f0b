# End to end through a pseudo-terminal: `reloki sim --pty` serves a
# simulated board, the real SerialLink and BoardSession talk to it.
add_executable(test_pty_e2e test_pty_e2e.cpp)
target_link_libraries(test_pty_e2e PRIVATE reloki::device Qt6::Core Qt6::Test GTest::gtest_main)
target_include_directories(test_pty_e2e PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_pty_e2e PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
reloki_qt_defaults(test_pty_e2e)
add_dependencies(test_pty_e2e reloki)
gtest_discover_tests(test_pty_e2e
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 120)

# `reloki config get|set|apply|diff` as a user runs them, against the sim.
add_executable(test_config_cli test_config_cli.cpp)
target_link_libraries(test_config_cli PRIVATE reloki::model Qt6::Core GTest::gtest_main)
target_include_directories(test_config_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_config_cli PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
reloki_qt_defaults(test_config_cli)
add_dependencies(test_config_cli reloki)
gtest_discover_tests(test_config_cli
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 120)

# `reloki config apply` over a link losing 10 % of the frames both ways:
# every parameter verified or reported failed, none silently wrong.
add_executable(test_config_under_loss test_config_under_loss.cpp)
target_link_libraries(test_config_under_loss PRIVATE reloki::model Qt6::Core GTest::gtest_main)
target_include_directories(test_config_under_loss PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_config_under_loss PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
reloki_qt_defaults(test_config_under_loss)
add_dependencies(test_config_under_loss reloki)
gtest_discover_tests(test_config_under_loss
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 300)

# `reloki record` through the real binary: duration, SIGTERM, kill -9, a
# file size limit as a full disk, folders it cannot write to.
add_executable(test_record_cli test_record_cli.cpp)
target_link_libraries(test_record_cli PRIVATE reloki::device Qt6::Core Qt6::Sql GTest::gtest_main)
target_include_directories(test_record_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_record_cli PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
reloki_qt_defaults(test_record_cli)
add_dependencies(test_record_cli reloki)
gtest_discover_tests(test_record_cli
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 180)

# `reloki calibrate` against the sim's sweep, checked against its truth.
add_executable(test_calibrate_cli test_calibrate_cli.cpp)
target_link_libraries(test_calibrate_cli PRIVATE reloki::sim reloki::model Qt6::Core GTest::gtest_main)
target_include_directories(test_calibrate_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_calibrate_cli PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
reloki_qt_defaults(test_calibrate_cli)
add_dependencies(test_calibrate_cli reloki)
gtest_discover_tests(test_calibrate_cli
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 300)

# `reloki info|export|replay` on recordings, as a user runs them.
add_executable(test_session_cli test_session_cli.cpp)
target_link_libraries(test_session_cli PRIVATE reloki::device reloki::sim Qt6::Core Qt6::Sql GTest::gtest_main)
target_include_directories(test_session_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_session_cli PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
reloki_qt_defaults(test_session_cli)
add_dependencies(test_session_cli reloki)
gtest_discover_tests(test_session_cli
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 300)

# `reloki export --mcap` read back by the reference MCAP reader (@mcap/core
# under Node.js, installed into tests/mcap by scripts/bootstrap).
add_executable(test_export_mcap test_export_mcap.cpp)
target_link_libraries(test_export_mcap PRIVATE reloki::device Qt6::Core GTest::gtest_main)
target_include_directories(test_export_mcap PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_export_mcap PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>"
  RELOKI_MCAP_DIR="${CMAKE_SOURCE_DIR}/tests/mcap")
reloki_qt_defaults(test_export_mcap)
add_dependencies(test_export_mcap reloki)
gtest_discover_tests(test_export_mcap
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 300)

# `reloki sweep|covmap|covmap-compare` through the real binary: coarse
# sweeps of both arrays, the maps, the comparison, the map recomputed from
# the export, bad files, and the paper's findings on the paper's grid.
add_executable(test_covmap_cli test_covmap_cli.cpp)
target_link_libraries(test_covmap_cli PRIVATE reloki::sim reloki::device Qt6::Core Qt6::Sql GTest::gtest_main)
target_include_directories(test_covmap_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_covmap_cli PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
reloki_qt_defaults(test_covmap_cli)
add_dependencies(test_covmap_cli reloki)
# The paper-grid case sweeps 2 x 2,275 cells with 4 readings each: minutes
# on a loaded machine, hence the long timeout.
gtest_discover_tests(test_covmap_cli
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 1800)

# kill -9 of `reloki record` and `reloki config get` at random moments:
# nothing committed is lost, no config file is left truncated.
add_executable(test_no_data_lost test_no_data_lost.cpp)
target_link_libraries(test_no_data_lost PRIVATE reloki::device reloki::model Qt6::Core Qt6::Sql GTest::gtest_main)
target_include_directories(test_no_data_lost PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_no_data_lost PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
reloki_qt_defaults(test_no_data_lost)
add_dependencies(test_no_data_lost reloki)
gtest_discover_tests(test_no_data_lost
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 300)

# `reloki track --simulate`: the tracker against the simulator's truth.
add_executable(test_track_cli test_track_cli.cpp)
target_link_libraries(test_track_cli PRIVATE reloki::model Qt6::Core GTest::gtest_main)
target_include_directories(test_track_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_track_cli PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
reloki_qt_defaults(test_track_cli)
add_dependencies(test_track_cli reloki)
gtest_discover_tests(test_track_cli
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 200)
# `reloki bench --quick`: every path measured, the JSON keys, bad options.
add_executable(test_bench_cli test_bench_cli.cpp)
target_link_libraries(test_bench_cli PRIVATE reloki::model Qt6::Core GTest::gtest_main)
target_include_directories(test_bench_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_bench_cli PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
reloki_qt_defaults(test_bench_cli)
add_dependencies(test_bench_cli reloki)
gtest_discover_tests(test_bench_cli
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 1300)
# `reloki correction learn` and `--correction` on covmap, replay and
# estimate through the real binary: two coarse sweeps of one board, the
# table of one applied to the other, tables for another array, bad options.
add_executable(test_correction_cli test_correction_cli.cpp)
target_link_libraries(test_correction_cli PRIVATE reloki::sim reloki::device reloki::model Qt6::Core Qt6::Sql GTest::gtest_main)
target_include_directories(test_correction_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_correction_cli PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
reloki_qt_defaults(test_correction_cli)
add_dependencies(test_correction_cli reloki)
gtest_discover_tests(test_correction_cli
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 900)
