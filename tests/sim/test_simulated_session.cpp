// simulateSession: a scenario's boards as the station's ports would read
// them, the input `reloki bench` measures the station's paths on.
#include "FrameDecoder.h"
#include "SimulatedSession.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <span>

using namespace reloki;
using namespace reloki::sim;

namespace {

constexpr qint64 kStartUs = 1'750'000'000'000'000;

struct Decoded {
    std::uint64_t frames = 0;
    std::uint64_t rppReports = 0;
    std::uint64_t badFrames = 0;
    std::map<int, std::vector<proto::MessageType>> typesBySlot;
};

Decoded decode(const SimulatedSession &session)
{
    Decoded decoded;
    std::map<int, proto::FrameDecoder> decoders;
    for (const SimulatedRead &read : session.reads) {
        const auto bytes = std::span(reinterpret_cast<const std::uint8_t *>(read.bytes.constData()),
                                     static_cast<std::size_t>(read.bytes.size()));
        decoders[read.slot].feed(bytes, [&](proto::DecodedFrame &&frame) {
            ++decoded.frames;
            decoded.rppReports += std::holds_alternative<proto::RppReport>(frame.message);
            decoded.typesBySlot[read.slot].push_back(static_cast<proto::MessageType>(frame.type));
        });
    }
    for (const auto &[slot, decoder] : decoders)
        decoded.badFrames += decoder.counters().crcErrors + decoder.counters().resyncs;
    return decoded;
}

} // namespace

TEST(SimulatedSession, EveryBoardOfThePaperScenarioInHostTimeOrder)
{
    const SimulatedSession session = simulateSession(ScenarioConfig{}, 20.0, kStartUs);
    ASSERT_EQ(session.boardNames.size(), 3u);
    EXPECT_EQ(session.boardNames[2].toStdString(), "simulated board 3");
    EXPECT_EQ(session.durationUs, 20'000'000);
    ASSERT_FALSE(session.reads.empty());
    EXPECT_TRUE(std::is_sorted(session.reads.begin(), session.reads.end(),
                               [](const SimulatedRead &a, const SimulatedRead &b) { return a.hostUs < b.hostUs; }));
    EXPECT_GE(session.reads.front().hostUs, kStartUs);
    EXPECT_LE(session.reads.back().hostUs, kStartUs + 20'000'000 + 5000);
    std::uint64_t bytes = 0;
    for (const SimulatedRead &read : session.reads) {
        EXPECT_FALSE(read.bytes.isEmpty());
        EXPECT_GE(read.slot, 0);
        EXPECT_LT(read.slot, 3);
        bytes += static_cast<std::uint64_t>(read.bytes.size());
    }
    EXPECT_EQ(bytes, session.bytes);
}

TEST(SimulatedSession, TheFramesCountedAreTheFramesThatDecode)
{
    const SimulatedSession session = simulateSession(ScenarioConfig{}, 20.0, kStartUs);
    const Decoded decoded = decode(session);
    EXPECT_EQ(decoded.badFrames, 0u);
    EXPECT_EQ(decoded.frames, session.frames);
    EXPECT_EQ(decoded.rppReports, session.rppReports);
    EXPECT_GT(session.rppReports, 100u);
    // Each board introduces itself first and answers the station's
    // parameter list request, as a recording station sees it.
    ASSERT_EQ(decoded.typesBySlot.size(), 3u);
    for (const auto &[slot, types] : decoded.typesBySlot) {
        ASSERT_FALSE(types.empty());
        EXPECT_EQ(types.front(), proto::MessageType::BoardInfo) << "slot " << slot;
        EXPECT_NE(std::find(types.begin(), types.end(), proto::MessageType::ParamValue), types.end())
            << "slot " << slot;
    }
}

TEST(SimulatedSession, NothingForNoTimeAndTheSameSessionForTheSameSeed)
{
    const SimulatedSession empty = simulateSession(ScenarioConfig{}, 0.0, kStartUs);
    EXPECT_TRUE(empty.reads.empty());
    EXPECT_EQ(empty.frames, 0u);
    const SimulatedSession first = simulateSession(ScenarioConfig{}, 5.0, kStartUs);
    const SimulatedSession second = simulateSession(ScenarioConfig{}, 5.0, kStartUs);
    ASSERT_EQ(first.reads.size(), second.reads.size());
    for (std::size_t i = 0; i < first.reads.size(); ++i) {
        EXPECT_EQ(first.reads[i].hostUs, second.reads[i].hostUs);
        EXPECT_EQ(first.reads[i].bytes, second.reads[i].bytes);
    }
}

TEST(SimulatedSession, BenchLoadRunsItsListenersAloneEachHearingEveryAgent)
{
    ScenarioConfig scenario;
    scenario.kind = ScenarioKind::BenchLoad;
    scenario.bench.agents = 4;
    scenario.bench.rateHz = 50.0;
    const SimulatedSession session = simulateSession(scenario, 2.0, kStartUs);
    ASSERT_EQ(session.boardNames.size(), 1u);
    EXPECT_EQ(session.boardNames[0].toStdString(), "simulated board 5");
    const Decoded decoded = decode(session);
    EXPECT_EQ(decoded.badFrames, 0u);
    // Four agents at 50 RPP/s each over two seconds, give or take the jitter.
    EXPECT_GT(session.rppReports, 300u);
    EXPECT_LT(session.rppReports, 450u);
}
