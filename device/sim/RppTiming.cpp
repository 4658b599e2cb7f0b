#include "RppTiming.h"

#include <algorithm>
#include <cmath>

namespace reloki::sim {

namespace {

// Frames of one RPP (payload bytes, MAC header and CRC included): message
// init, the data packets (7 bytes of header and CRC each), DS-TWR poll,
// response and final, and the bearing frame received on all four modules.
constexpr int kInitBytes = 12;
constexpr int kPacketOverheadBytes = 7;
constexpr int kPollBytes = 12;
constexpr int kResponseBytes = 16;
constexpr int kFinalBytes = 24;
constexpr int kBearingBytes = 12;

// The paper measured up to 46 ms for the minimal RPP; split over the
// phases roughly as its timing diagram shows.
constexpr double kPaperInitUs = 8000.0;
constexpr double kPaperDataPerPacketUs = 6000.0;
constexpr double kPaperRangingUs = 20000.0;
constexpr double kPaperBearingUs = 12000.0;

double symbolUs(const SwarmSettings &s) { return s.prfMhz == 16 ? 0.99359 : 1.01763; }

struct PhaseAirtime {
    double init, dataPerPacket, ranging, bearing;
};

PhaseAirtime airtimes(const SwarmSettings &s)
{
    return {frameAirtimeUs(s, kInitBytes), frameAirtimeUs(s, s.packetSizeBytes + kPacketOverheadBytes),
            frameAirtimeUs(s, kPollBytes) + frameAirtimeUs(s, kResponseBytes) + frameAirtimeUs(s, kFinalBytes),
            frameAirtimeUs(s, kBearingBytes)};
}

} // namespace

double frameAirtimeUs(const SwarmSettings &s, int payloadBytes)
{
    const bool slow = s.dataRateKbps <= 110;
    const double sfdSymbols = slow ? 64.0 : 8.0;
    // The PHR goes at 850 kbit/s except in 110 kbit/s mode; 21 bits with SECDED.
    const double phrUs = 21.0 * 1000.0 / (slow ? 110.0 : 850.0);
    // Reed-Solomon adds 48 parity bits per 330 data bits.
    const double dataUs = payloadBytes * 8.0 * (1.0 + 48.0 / 330.0) * 1000.0 / s.dataRateKbps;
    return (s.preambleSymbols + sfdSymbols) * symbolUs(s) + phrUs + dataUs;
}

RppDurations rppDurations(const SwarmSettings &settings, int dataPackets)
{
    SwarmSettings paper;
    paper.packetSizeBytes = 120;
    const PhaseAirtime ref = airtimes(paper);
    const PhaseAirtime now = airtimes(settings);
    const int packets = std::max(1, dataPackets);

    auto us = [](double v) { return static_cast<std::uint32_t>(std::lround(std::max(v, 0.0))); };
    RppDurations d;
    d.phaseUs[0] = us(kPaperInitUs - ref.init + now.init);
    const double perPacket = kPaperDataPerPacketUs - ref.dataPerPacket + now.dataPerPacket;
    d.phaseUs[1] = us(perPacket * packets);
    d.phaseUs[2] = us(kPaperRangingUs - ref.ranging + now.ranging);
    d.phaseUs[3] = us(kPaperBearingUs - ref.bearing + now.bearing);
    d.longestWaitUs = d.phaseUs;
    d.longestWaitUs[1] = us(perPacket);
    return d;
}

double linkGainDb(const SwarmSettings &s)
{
    double gain = 10.0 * std::log10(s.preambleSymbols / 128.0);
    if (s.prfMhz == 16)
        gain -= 2.0; // fewer pulses per symbol
    if (s.dataRateKbps <= 110)
        gain += 6.0;
    else if (s.dataRateKbps <= 850)
        gain += 3.0;
    return gain;
}

} // namespace reloki::sim
