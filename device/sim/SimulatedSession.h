#pragma once

#include "ScenarioConfig.h"

#include <QByteArray>
#include <QString>

#include <cstdint>
#include <vector>

namespace reloki::sim {

/// What one read of one board's port returned.
struct SimulatedRead {
    int slot = 0;
    qint64 hostUs = 0;
    QByteArray bytes;
};

/// Every board of a scenario run for a while, as the station's ports would
/// have read them: the input of the station's paths measured without
/// waiting for real time (`reloki bench`).
struct SimulatedSession {
    std::vector<QString> boardNames; ///< per slot, "simulated board N"
    std::vector<SimulatedRead> reads; ///< in host time order
    std::uint64_t frames = 0;
    std::uint64_t rppReports = 0;
    std::uint64_t bytes = 0;
    qint64 durationUs = 0;
};

/// Runs every board of `scenario` for `durationS` seconds of its own clock,
/// reading each port every `readIntervalUs` (each port at its own moment,
/// so host times interleave), from `startHostUs`. The station asks every
/// board for its parameter list half a second in, as a recording station
/// does. Reads that returned nothing are left out.
SimulatedSession simulateSession(const ScenarioConfig &scenario, double durationS, qint64 startHostUs,
                                 std::uint64_t readIntervalUs = 5000);

} // namespace reloki::sim
