# End-to-end tests: the real `reloki` binary (RELOKI_CLI) run as a user runs
# it, one executable per command or fault. `timeout` is each test case's,
# in seconds; the rest are what the test links beside Qt Core and the tests'
# main (tests/support). The timeout is also the case's COST: a fresh clone's
# CTest has no timings yet, and runs the tests allowed longest first, so that
# none of them starts last and leaves the other slot idle.
function(reloki_cli_test name timeout)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} Qt6::Core reloki::test_main)
  target_compile_definitions(${name} PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
  reloki_qt_defaults(${name})
  add_dependencies(${name} reloki)
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS unit TIMEOUT ${timeout} COST ${timeout})
endfunction()

# Through a pseudo-terminal: `reloki sim --pty` serves a simulated board,
# the real SerialLink and BoardSession talk to it.
reloki_cli_test(test_pty_e2e 120 reloki::device Qt6::Test)

# `reloki config get|set|apply|diff` as a user runs them, against the sim.
reloki_cli_test(test_config_cli 120 reloki::model)

# `reloki conform` against the sim: the clean board passes every numbered
# requirement of docs/protocol.md (read-only and with writes, its
# parameters kept); each `--misbehave` fails its requirement alone.
reloki_cli_test(test_conform_cli 180 reloki::model)

# `reloki config apply` over a link losing 10 % of the frames both ways:
# every parameter verified or reported failed, none silently wrong.
reloki_cli_test(test_config_under_loss 300 reloki::model)

# `reloki record` through the real binary: duration, SIGTERM, kill -9, a
# file size limit as a full disk, folders it cannot write to.
reloki_cli_test(test_record_cli 180 reloki::device Qt6::Sql)

# `reloki calibrate` against the sim's sweep, checked against its truth.
reloki_cli_test(test_calibrate_cli 300 reloki::sim reloki::model)

# `reloki info|export|replay` on recordings, as a user runs them.
reloki_cli_test(test_session_cli 300 reloki::device reloki::sim Qt6::Sql)

# `reloki export --what swarm`: recorded swarm poses, and none in older files;
# a live run's recording (LiveSwarm.h) replayed by `reloki swarm FILE.db`.
reloki_cli_test(test_export_swarm_cli 180 reloki::device reloki::sim reloki::fake_link Qt6::Sql)

# Outputs never destroy data: an input as the output (by name, hard link,
# symlink), device nodes, folders, a tmpfs filled during the last write.
reloki_cli_test(test_outputs_cli 600 reloki::device reloki::sim Qt6::Sql)

# `reloki export --mcap` read back by the reference MCAP reader (@mcap/core
# under Node.js, installed into tests/mcap by scripts/bootstrap).
reloki_cli_test(test_export_mcap 300 reloki::device)
target_compile_definitions(test_export_mcap PRIVATE RELOKI_MCAP_DIR="${CMAKE_SOURCE_DIR}/tests/mcap")

# `reloki sweep|covmap|covmap-compare` through the real binary: coarse
# sweeps of both arrays, the maps, the comparison, the map recomputed from
# the export, bad files, and the paper's findings on the paper's grid. The
# paper-grid case sweeps 2 x 2,275 cells with 4 readings each: minutes on a
# loaded machine, hence the long timeout.
reloki_cli_test(test_covmap_cli 1800 reloki::sim reloki::device Qt6::Sql)

# kill -9 of `reloki record` and `reloki config get` at random moments:
# nothing committed is lost, no config file is left truncated.
reloki_cli_test(test_no_data_lost 300 reloki::device reloki::model Qt6::Sql)

# `reloki track --simulate`: the tracker against the simulator's truth.
reloki_cli_test(test_track_cli 200 reloki::model)

# `reloki swarm`: the simulated swarm against the truth, a recording, bad input.
reloki_cli_test(test_swarm_cli 300 reloki::model)

# `reloki bench --quick`: every path measured, the JSON keys, bad options.
reloki_cli_test(test_bench_cli 1300 reloki::device reloki::model)

# `reloki correction learn` and `--correction` on covmap, replay, estimate
# and track through the real binary: two coarse sweeps of one board, the
# table of one applied to the other, the paper scenario's receiver swept on
# the rig and tracked with its table, tables for another array, bad options.
reloki_cli_test(test_correction_cli 900 reloki::sim reloki::device reloki::model Qt6::Sql)

# SIGINT and SIGTERM to every long-running command (record, replay, sim,
# monitor, sweep, track): each ends within 2 s, its files closed cleanly;
# a replay whose file fails as it starts ends with its error.
reloki_cli_test(test_stop_signals 300 reloki::device Qt6::Sql)

# `reloki bridge --simulate` served to the reference Foxglove WebSocket
# client (tests/mcap/foxglove_live.mjs): every channel, every well-known
# message validated, a client leaving mid-stream.
reloki_cli_test(test_bridge_cli 300 reloki::model Qt6::Network)
target_compile_definitions(test_bridge_cli PRIVATE RELOKI_MCAP_DIR="${CMAKE_SOURCE_DIR}/tests/mcap")
