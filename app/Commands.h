#pragma once

// The commands of `reloki` (docs/cli.md), each an entry point that parses
// its options, calls into the layers and prints; `arguments` starts with
// the command's name. reloki_main.cpp dispatches to them.

#include <QStringList>

namespace reloki::cli {

/// `reloki accuracy [--array rta|orthogonal] [--method paper|exact|ml|all]
/// [--noise-deg S] [--n N] [--seed N] [--json]`: the estimators' errors on
/// simulated readings beside the Cramer-Rao bound (docs/accuracy.md).
int runAccuracyCommand(const QStringList &arguments);

/// `reloki bench [--quick] [--json]`: the station's hot paths measured
/// headless, with the budgets of docs/performance.md beside the figures.
int runBenchCommand(const QStringList &arguments);

/// `reloki bridge (--port PORT... | --simulate [sim options]) --foxglove
/// [ADDR:]PORT [--duration S]`: the boards served live to Foxglove over the
/// Foxglove WebSocket protocol (docs/foxglove.md).
int runBridgeCommand(const QStringList &arguments);

/// `reloki calibrate --port PORT [--readings N] [--write [--save]] ...`:
/// per-pair bias and range-offset calibration from readings at known
/// poses (a sweep's cell markers, or a fixed pose).
int runCalibrateCommand(const QStringList &arguments);

/// `reloki config get|set|apply|diff`: read, write, apply and compare a
/// board's parameters and config files (docs/file-formats.md).
int runConfigCommand(const QStringList &arguments);

/// `reloki conform --port PORT [--duration S] [--allow-writes] [--json]`:
/// checks a board against the numbered requirements of docs/protocol.md.
int runConformCommand(const QStringList &arguments);

/// `reloki correction learn SWEEP.db --output TABLE.json [--step DEG]
/// [--min-readings N] [--force]`: the direction-dependent correction table
/// of a recorded sweep (docs/correction.md).
int runCorrectionCommand(const QStringList &arguments);

/// `reloki covmap FILE.db --csv OUT.csv [--method exact|paper|board]`: the
/// covariance map of a recorded sweep, one row per cell.
int runCovmapCommand(const QStringList &arguments);
/// `reloki covmap-compare A.db B.db --csv OUT.csv [--method ...]`: two
/// sweeps' maps compared cell by cell by the paper's rule, the counts per
/// class printed.
int runCovmapCompareCommand(const QStringList &arguments);

/// `reloki estimate`: the bearing core on CSV rows.
int runEstimateCommand(const QStringList &arguments);

/// `reloki export FILE.db --csv OUT.csv [--what estimates|measurements|sweep]`
/// or `--mcap OUT.mcap`: a recording's rows as CSV, or all of it as MCAP
/// (docs/file-formats.md).
int runExportCommand(const QStringList &arguments);

/// `reloki info FILE.db [--json]`: what a session recording holds.
int runInfoCommand(const QStringList &arguments);

/// `reloki monitor`: connect to a board as the station does, print a line
/// per second and a summary.
int runMonitorCommand(const QStringList &arguments);

/// `reloki record`: records boards on serial ports, or the in-process
/// simulated boards, to one session file until --duration or SIGINT/SIGTERM.
int runRecordCommand(const QStringList &arguments);

/// `reloki replay FILE.db [--speed X|--max] [--config FILE.json]
/// [--method exact|paper] --csv OUT.csv`: a recording run headless through
/// the live pipeline, writing the station's re-estimates.
int runReplayCommand(const QStringList &arguments);

/// `reloki sim --pty`: one simulated board behind a pseudo-terminal
/// (docs/simulator.md).
int runSimCommand(const QStringList &arguments);

/// `reloki swarm --simulate [--seed N] [--duration S] [--agents N]
/// [--reference BOARD] [--upright] [--csv OUT.csv] [--json]` or `reloki
/// swarm FILE.db [...]`: every board's pose in the frame of a reference
/// board from all boards' estimates of each other, against the simulator's
/// truth when simulated (docs/swarm.md).
int runSwarmCommand(const QStringList &arguments);

/// `reloki sweep --simulate [--array rta|orthogonal] [--readings N]
/// [--grid paper|coarse|between] [--seed N] --output FILE.db [--force]`: the
/// simulator's pan/tilt sweep run as fast as the computer allows and
/// recorded to a session file by the real pipeline and recorder.
int runSweepCommand(const QStringList &arguments);

/// `reloki track --simulate [--seed N] [--duration S] [--range-sigma M]
/// [--bearing-sigma-deg D] [--process-noise Q] [--lowpass-alpha A]
/// [--json]`: the paper scenario simulated as fast as the computer allows,
/// every RPP estimated by the station's estimator and fed to the
/// per-neighbour tracker, and the raw estimates, the filtered track and
/// the board's low-pass filter compared with the simulator's truth: RMS
/// position errors and the filtered track's lag (docs/tracking.md).
int runTrackCommand(const QStringList &arguments);

} // namespace reloki::cli
