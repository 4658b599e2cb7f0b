#pragma once

#include "Rng.h"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace reloki::sim {

/// Which faults to inject, and how often. Rates are shares in [0, 1);
/// times are simulation seconds, 0 meaning never.
struct FaultConfig {
    double garbageRate = 0.0;  ///< share of the bytes sent that are random garbage, in bursts between frames
    double bitflipRate = 0.0;  ///< probability that any one bit sent is flipped
    double dropRate = 0.0;     ///< share of frames never sent
    double hostDropRate = 0.0; ///< share of the host's frames the board never receives
    double rebootEveryS = 0.0; ///< a watchdog reset every N s
    double stallAfterS = 0.0;  ///< from then on host writes are not read...
    double stallForS = 0.0;    ///< ...for this long (0: for good)
    double unplugEveryS = 0.0; ///< the port vanishes every N s...
    double unplugForS = 0.0;   ///< ...for this long, then comes back (the board rebooted)

    bool any() const;
    /// Nullopt when consistent, else what is wrong (names the option).
    std::optional<std::string> problem() const;
};

/// What was injected so far.
struct FaultCounters {
    std::uint64_t framesIn = 0;
    std::uint64_t framesDropped = 0;
    std::uint64_t frameBytesOut = 0;
    std::uint64_t garbageBursts = 0;
    std::uint64_t garbageBytes = 0;
    std::uint64_t bitsFlipped = 0;
    std::uint64_t bytesOut = 0; ///< frames and garbage, after drops
    std::uint64_t hostFramesIn = 0;
    std::uint64_t hostFramesDropped = 0;
};

/// Faults on the board's byte stream (garbage, bit flips, dropped frames)
/// and the schedule of the others (reboots, stalls, unplugs). Qt-free and
/// seeded: the same config, seed and input give the same output.
class FaultInjector {
public:
    FaultInjector(const FaultConfig &config, std::uint64_t seed);

    /// Appends `frames` (whole frames, as SimulatedBoard emits them) to
    /// `out` with the byte faults applied.
    void process(std::span<const std::uint8_t> frames, std::vector<std::uint8_t> &out);

    /// Appends the host's `bytes` (any chunking) to `out` for the board,
    /// with whole frames dropped at the host drop rate. A frame cut by the
    /// chunking waits here for its rest; bytes outside frames pass as they
    /// are, for the board's decoder to resynchronise on.
    void processHost(std::span<const std::uint8_t> bytes, std::vector<std::uint8_t> &out);

    /// Watchdog resets due in (last call, simTimeUs].
    int rebootsDue(std::uint64_t simTimeUs);
    /// The board is not reading host writes at this time.
    bool stalled(std::uint64_t simTimeUs) const;
    /// The port is gone at this time.
    bool unplugged(std::uint64_t simTimeUs) const;
    /// When the unplug in progress at `simTimeUs` ends.
    std::uint64_t replugAtUs(std::uint64_t simTimeUs) const;

    const FaultConfig &config() const { return m_config; }
    const FaultCounters &counters() const { return m_counters; }

    /// Mean garbage burst, bytes (bursts are 1 .. 2 * mean - 1 long).
    static constexpr int kMeanBurstBytes = 24;

private:
    void appendGarbageBurst(std::vector<std::uint8_t> &out, std::size_t length);
    void flipBits(std::vector<std::uint8_t> &out, std::size_t from);
    std::uint64_t drawFlipGap();

    FaultConfig m_config;
    Rng m_rng;
    Rng m_hostRng; ///< its own stream, so host drops leave the board's faults as they were
    std::vector<std::uint8_t> m_hostPending;
    FaultCounters m_counters;
    std::uint64_t m_rebootCheckedUs = 0;
    std::uint64_t m_bitsUntilFlip = 0;
    double m_garbageCredit = 0.0;
    std::size_t m_nextBurstBytes = 1;
};

} // namespace reloki::sim
