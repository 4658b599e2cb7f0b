// Fault injection on the board's byte stream and the fault schedule.
#include "SimTestSupport.h"

#include "FaultInjector.h"

#include <gtest/gtest.h>

using namespace reloki;
using namespace reloki::sim;
using namespace reloki::sim::testing;

namespace {

constexpr std::uint64_t kSecond = 1'000'000;

/// Two minutes of the paper scenario's receiver, as whole frames.
const std::vector<std::uint8_t> &cleanStream()
{
    static const std::vector<std::uint8_t> bytes = [] {
        SimulatedBoard board(ScenarioConfig{}, 3);
        std::vector<std::uint8_t> out;
        for (std::uint64_t t = 0; t <= 120 * kSecond; t += 50'000)
            board.advanceTo(t, out);
        return out;
    }();
    return bytes;
}

struct Injected {
    std::vector<std::uint8_t> bytes;
    FaultCounters counters;
};

/// Feeds the clean stream through an injector in tick-sized chunks.
Injected inject(const FaultConfig &config, std::uint64_t seed = 1)
{
    FaultInjector injector(config, seed);
    const std::vector<std::uint8_t> &clean = cleanStream();
    Injected result;
    // Whole frames per call, as a link hands them over each tick.
    std::size_t pos = 0;
    while (pos < clean.size()) {
        std::size_t end = pos;
        for (int frames = 0; frames < 7 && end < clean.size(); ++frames) {
            const std::size_t length = clean[end + 2] | static_cast<std::size_t>(clean[end + 3]) << 8;
            end += proto::kHeaderBytes + length + proto::kCrcBytes;
        }
        injector.process(std::span(clean).subspan(pos, end - pos), result.bytes);
        pos = end;
    }
    result.counters = injector.counters();
    return result;
}

std::size_t frameCount(const std::vector<std::uint8_t> &bytes) { return decodeAll(bytes).size(); }

} // namespace

TEST(FaultInjector, NoFaultsPassesTheStreamUnchanged)
{
    const Injected out = inject(FaultConfig{});
    EXPECT_EQ(out.bytes, cleanStream());
    EXPECT_EQ(out.counters.framesIn, frameCount(cleanStream()));
}

TEST(FaultInjector, GarbageMakesTheRequestedShareOfTheBytesAndEveryFrameSurvives)
{
    for (const double rate : {0.01, 0.05, 0.3}) {
        FaultConfig config;
        config.garbageRate = rate;
        const Injected out = inject(config);
        const double share = static_cast<double>(out.counters.garbageBytes) / static_cast<double>(out.bytes.size());
        EXPECT_NEAR(share, rate, rate * 0.05) << "rate " << rate;
        EXPECT_GT(out.counters.garbageBursts, 10u);
        EXPECT_EQ(out.counters.frameBytesOut, cleanStream().size());

        proto::FrameDecoder decoder;
        const auto frames = decodeAll(out.bytes, &decoder);
        // A torn fake header can swallow the frame after it only if its CRC
        // matched by chance; nothing is lost in practice.
        EXPECT_EQ(frames.size(), frameCount(cleanStream())) << "rate " << rate;
        EXPECT_GT(decoder.counters().resyncs, 0u);
        EXPECT_EQ(decoder.counters().seqGaps, 0u);
    }
}

TEST(FaultInjector, BitFlipsHappenAtTheRequestedRatePerBit)
{
    for (const double rate : {1e-5, 1e-4, 1e-3}) {
        FaultConfig config;
        config.bitflipRate = rate;
        const Injected out = inject(config, 3);
        const double bits = static_cast<double>(out.bytes.size()) * 8.0;
        const double expected = rate * bits;
        EXPECT_NEAR(static_cast<double>(out.counters.bitsFlipped), expected, 4.0 * std::sqrt(expected) + 2.0)
            << "rate " << rate;
        // Count the flipped bits directly against the clean stream.
        std::uint64_t differing = 0;
        for (std::size_t i = 0; i < out.bytes.size(); ++i)
            differing +=
                static_cast<std::uint64_t>(std::popcount(static_cast<unsigned>(out.bytes[i] ^ cleanStream()[i])));
        EXPECT_EQ(differing, out.counters.bitsFlipped);

        proto::FrameDecoder decoder;
        decodeAll(out.bytes, &decoder);
        EXPECT_GT(decoder.counters().crcErrors, 0u);
        EXPECT_LE(decoder.counters().crcErrors, out.counters.bitsFlipped);
    }
}

TEST(FaultInjector, DroppedFramesAreTheRequestedShareAndShowAsSequenceGaps)
{
    FaultConfig config;
    config.dropRate = 0.1;
    const Injected out = inject(config, 4);
    const double share = static_cast<double>(out.counters.framesDropped) / static_cast<double>(out.counters.framesIn);
    EXPECT_NEAR(share, 0.1, 0.015);
    proto::FrameDecoder decoder;
    const auto frames = decodeAll(out.bytes, &decoder);
    EXPECT_EQ(frames.size() + out.counters.framesDropped, out.counters.framesIn);
    // The first frame may be the dropped one; every other drop is a gap.
    EXPECT_NEAR(static_cast<double>(decoder.counters().seqGaps), static_cast<double>(out.counters.framesDropped), 1.0);
    EXPECT_EQ(decoder.counters().crcErrors, 0u);
}

TEST(FaultInjector, HostFramesAreDroppedWholeAtTheRequestedShareInAnyChunking)
{
    // The host's requests, cut into chunks of 1..40 bytes as reads deliver
    // them, with a little noise between frames the board must skip.
    std::vector<std::uint8_t> host;
    constexpr int kRequests = 4000;
    for (int i = 0; i < kRequests; ++i) {
        const std::vector<std::uint8_t> frame =
            proto::encodeFrame(proto::ParamGet{"pdoa.threshold_deg"}, static_cast<std::uint16_t>(i), 0);
        host.insert(host.end(), frame.begin(), frame.end());
        if (i % 100 == 0)
            host.push_back(0x00);
    }
    FaultConfig config;
    config.hostDropRate = 0.1;
    FaultInjector injector(config, 5);
    Rng chunks(3);
    std::vector<std::uint8_t> delivered;
    for (std::size_t pos = 0; pos < host.size();) {
        const std::size_t n = std::min(host.size() - pos, static_cast<std::size_t>(chunks.integer(1, 40)));
        injector.processHost(std::span(host).subspan(pos, n), delivered);
        pos += n;
    }
    const FaultCounters &counters = injector.counters();
    EXPECT_EQ(counters.hostFramesIn, static_cast<std::uint64_t>(kRequests));
    EXPECT_NEAR(static_cast<double>(counters.hostFramesDropped) / kRequests, 0.1, 0.015);
    proto::FrameDecoder decoder;
    const auto frames = decodeAll(delivered, &decoder);
    // Every frame that went through went whole: no CRC errors, and the
    // drops are exactly the sequence gaps.
    EXPECT_EQ(frames.size() + counters.hostFramesDropped, static_cast<std::uint64_t>(kRequests));
    EXPECT_EQ(decoder.counters().crcErrors, 0u);
    // Drops at the very start or end of the stream are not gaps.
    EXPECT_NEAR(static_cast<double>(decoder.counters().seqGaps), static_cast<double>(counters.hostFramesDropped), 2.0);
    // The board-side faults draw from their own stream: host drops leave them as they were.
    FaultConfig boardSide;
    boardSide.dropRate = 0.05;
    FaultConfig bothSides = boardSide;
    bothSides.hostDropRate = 0.3;
    EXPECT_EQ(inject(boardSide, 2).bytes, inject(bothSides, 2).bytes);
    // Without host drops, host bytes pass at once, partial frames included.
    FaultInjector none(FaultConfig{}, 5);
    std::vector<std::uint8_t> passed;
    none.processHost(std::span(host).first(7), passed);
    EXPECT_EQ(passed, std::vector<std::uint8_t>(host.begin(), host.begin() + 7));
}

TEST(FaultInjector, TheSameSeedInjectsTheSameFaults)
{
    FaultConfig config;
    config.garbageRate = 0.05;
    config.bitflipRate = 1e-4;
    config.dropRate = 0.05;
    EXPECT_EQ(inject(config, 9).bytes, inject(config, 9).bytes);
    EXPECT_NE(inject(config, 9).bytes, inject(config, 10).bytes);
}

TEST(FaultInjector, RebootsComeEveryNSeconds)
{
    FaultConfig config;
    config.rebootEveryS = 5.0;
    FaultInjector injector(config, 1);
    int total = 0;
    for (std::uint64_t t = 0; t <= 23 * kSecond; t += 300'000)
        total += injector.rebootsDue(t);
    EXPECT_EQ(total, 4); // at 5, 10, 15 and 20 s
    EXPECT_EQ(injector.rebootsDue(23 * kSecond), 0);
    EXPECT_EQ(injector.rebootsDue(31 * kSecond), 2);

    // Through a board: the decoder sees each one as a reboot.
    SimulatedBoard board(ScenarioConfig{}, 3);
    FaultInjector faults(config, 1);
    std::vector<std::uint8_t> bytes;
    for (std::uint64_t t = 0; t <= 21 * kSecond; t += 10'000) {
        for (int i = faults.rebootsDue(t); i > 0; --i)
            board.reboot(t);
        board.advanceTo(t, bytes);
    }
    proto::FrameDecoder decoder;
    const auto frames = decodeAll(bytes, &decoder);
    EXPECT_EQ(decoder.counters().reboots, 4u);
    EXPECT_EQ(messagesOf<proto::BoardInfo>(frames).size(), 5u);
    EXPECT_EQ(board.bootCount(), 5u);
}

TEST(FaultInjector, UnplugAndStallWindows)
{
    FaultConfig config;
    config.unplugEveryS = 10.0;
    config.unplugForS = 2.0;
    config.stallAfterS = 4.0;
    config.stallForS = 3.0;
    const FaultInjector injector(config, 1);
    EXPECT_FALSE(injector.unplugged(9'999'999));
    EXPECT_TRUE(injector.unplugged(10 * kSecond));
    EXPECT_TRUE(injector.unplugged(11'999'999));
    EXPECT_FALSE(injector.unplugged(12 * kSecond));
    EXPECT_TRUE(injector.unplugged(21 * kSecond));
    EXPECT_EQ(injector.replugAtUs(21 * kSecond), 22 * kSecond);
    EXPECT_FALSE(injector.stalled(3'999'999));
    EXPECT_TRUE(injector.stalled(4 * kSecond));
    EXPECT_TRUE(injector.stalled(6'999'999));
    EXPECT_FALSE(injector.stalled(7 * kSecond));

    FaultConfig forever;
    forever.stallAfterS = 1.0;
    EXPECT_TRUE(FaultInjector(forever, 1).stalled(1000 * kSecond));
}

TEST(FaultInjector, InconsistentOptionsAreNamed)
{
    FaultConfig c;
    c.garbageRate = 1.0;
    EXPECT_EQ(c.problem().value_or(""), "--garbage-rate must be a share in [0, 1), got 1.000000");
    c = FaultConfig{};
    c.hostDropRate = -0.1;
    EXPECT_EQ(c.problem().value_or(""), "--host-drop-rate must be a share in [0, 1), got -0.100000");
    c = FaultConfig{};
    c.unplugEveryS = 5.0;
    EXPECT_EQ(c.problem().value_or(""), "--unplug-every and --unplug-for go together");
    c.unplugForS = 5.0;
    EXPECT_EQ(c.problem().value_or(""), "--unplug-for must be shorter than --unplug-every");
    c = FaultConfig{};
    c.stallForS = 2.0;
    EXPECT_EQ(c.problem().value_or(""), "--stall-for needs --stall-after");
    c = FaultConfig{};
    c.bitflipRate = -0.1;
    EXPECT_NE(c.problem().value_or("").find("--bitflip-rate"), std::string::npos);
    EXPECT_FALSE(FaultConfig{}.problem());
}
