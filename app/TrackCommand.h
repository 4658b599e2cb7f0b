#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki track --simulate [--seed N] [--duration S] [--range-sigma M]
/// [--bearing-sigma-deg D] [--process-noise Q] [--lowpass-alpha A]
/// [--json]`: the paper scenario simulated as fast as the computer allows,
/// every RPP estimated by the station's estimator and fed to the
/// per-neighbour tracker, and the raw estimates, the filtered track and
/// the board's low-pass filter compared with the simulator's truth: RMS
/// position errors and the filtered track's lag (docs/tracking.md).
/// `arguments` starts with the command name.
int runTrackCommand(const QStringList &arguments);

} // namespace reloki::cli
