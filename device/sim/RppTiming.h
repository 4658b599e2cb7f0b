#pragma once

#include <array>
#include <cstdint>

namespace reloki::sim {

/// The radio and protocol settings a simulated swarm shares (the served
/// board's parameters: a swarm is configured together, or its boards do
/// not hear each other at all).
struct SwarmSettings {
    int channel = 5;
    int prfMhz = 64;
    int dataRateKbps = 6800;
    int preambleSymbols = 128;
    int packetSizeBytes = 120;
    int backoffMinMs = 2;
    int backoffMaxMs = 12;
    bool operator==(const SwarmSettings &) const = default;
};

enum class RppPhase : std::uint8_t { Init = 0, Data = 1, Ranging = 2, Bearing = 3 };
inline constexpr std::size_t kRppPhaseCount = 4;

/// How long each phase of one RPP takes, in microseconds.
struct RppDurations {
    std::array<std::uint32_t, kRppPhaseCount> phaseUs{};
    /// The longest single wait a receiver has between two frames (one data
    /// packet, or a whole other phase), compared with rpp.timeout_ms.
    std::array<std::uint32_t, kRppPhaseCount> longestWaitUs{};
    std::uint32_t totalUs() const { return phaseUs[0] + phaseUs[1] + phaseUs[2] + phaseUs[3]; }
};

/// Air time of one 802.15.4a frame with `payloadBytes` (PHY payload, CRC
/// included) under `settings`: preamble, SFD, PHR and Reed-Solomon coded
/// data (DW1000 user manual, frame timing).
double frameAirtimeUs(const SwarmSettings &settings, int payloadBytes);

/// The phases of an RPP carrying `dataPackets` data packets: processing
/// time fixed so that the paper's minimal RPP (one 120-byte packet,
/// 6.8 Mbit/s, 64 MHz PRF, 128-symbol preamble) takes exactly 46 ms, plus
/// the air time the settings add or save.
RppDurations rppDurations(const SwarmSettings &settings, int dataPackets);

/// Link margin in dB the settings gain over the paper's (longer
/// preambles and lower data rates reach further and measure phase with
/// less noise).
double linkGainDb(const SwarmSettings &settings);

} // namespace reloki::sim
