// The simulated board's misbehaviours (`reloki sim --pty --misbehave`):
// each breaks its one rule of docs/protocol.md and leaves the rest alone.
#include "SimTestSupport.h"

#include "ByteIo.h"
#include "Crc32.h"
#include "Frame.h"

#include <gtest/gtest.h>

using namespace reloki;
using namespace reloki::sim;
using namespace reloki::sim::testing;

namespace {

constexpr std::uint64_t kSecond = 1'000'000;

SimulatedBoard misbehaving(Misbehaviour misbehaviour)
{
    SimulatedBoard board(ScenarioConfig{}, 3);
    board.misbehave(misbehaviour);
    return board;
}

std::vector<std::uint8_t> runBytes(SimulatedBoard &board, std::uint64_t untilUs)
{
    std::vector<std::uint8_t> bytes;
    for (std::uint64_t t = board.simTimeUs() + 10'000; t <= untilUs; t += 10'000)
        board.advanceTo(t, bytes);
    return bytes;
}

/// The acks and parameter values answering one host request, in the
/// order the board sent them.
std::vector<proto::DecodedFrame> answersTo(SimulatedBoard &board, const proto::Message &message)
{
    runBoard(board, board.simTimeUs() + kSecond);
    request(board, message, 77);
    std::vector<proto::DecodedFrame> answers = runBoard(board, board.simTimeUs() + 1000);
    std::erase_if(answers, [](const proto::DecodedFrame &f) {
        return !std::holds_alternative<proto::Ack>(f.message) && !std::holds_alternative<proto::ParamValue>(f.message);
    });
    return answers;
}

} // namespace

TEST(Misbehaviours, EveryNameRoundTripsAndUnknownNamesAreRefused)
{
    EXPECT_EQ(allMisbehaviours().size(), 10u);
    for (const Misbehaviour m : allMisbehaviours())
        EXPECT_EQ(misbehaviourFromName(misbehaviourName(m)), m) << misbehaviourName(m);
    EXPECT_FALSE(misbehaviourFromName("sloppy"));
}

TEST(Misbehaviours, WrongCrcInitFramesCheckOnlyWithInitialValueZero)
{
    SimulatedBoard board = misbehaving(Misbehaviour::WrongCrcInit);
    const std::vector<std::uint8_t> bytes = runBytes(board, 2 * kSecond);
    proto::FrameDecoder decoder;
    EXPECT_TRUE(decodeAll(bytes, &decoder).empty());
    EXPECT_GT(decoder.counters().crcErrors, 10u);
    // The first frame (board_info) checks with the seed that makes the initial value 0.
    const std::size_t length = bytes[2] | bytes[3] << 8;
    const std::size_t end = proto::kHeaderBytes + length;
    const std::uint32_t sent =
        bytes[end] | bytes[end + 1] << 8 | bytes[end + 2] << 16 | static_cast<std::uint32_t>(bytes[end + 3]) << 24;
    EXPECT_EQ(proto::crc32(std::span(bytes).subspan(2, end - 2), 0xFFFFFFFFu), sent);
}

TEST(Misbehaviours, SeqNotResetContinuesAcrossAReboot)
{
    SimulatedBoard board = misbehaving(Misbehaviour::SeqNotReset);
    const auto before = runBoard(board, 2 * kSecond);
    board.reboot(2 * kSecond, ResetCause::HostRequest);
    const auto after = runBoard(board, 3 * kSecond);
    ASSERT_FALSE(after.empty());
    EXPECT_TRUE(std::holds_alternative<proto::BoardInfo>(after.front().message));
    EXPECT_EQ(after.front().seq, static_cast<std::uint16_t>(before.back().seq + 1));
    EXPECT_LT(after.front().deviceTimeUs, before.back().deviceTimeUs);
}

TEST(Misbehaviours, TimeBackStepsBackOnceASecondAfterTheFirstRequest)
{
    SimulatedBoard board = misbehaving(Misbehaviour::TimeBack);
    std::vector<std::uint8_t> bytes = runBytes(board, kSecond);
    request(board, proto::BoardInfoRequest{});
    const std::vector<std::uint8_t> later = runBytes(board, 5 * kSecond);
    bytes.insert(bytes.end(), later.begin(), later.end());
    proto::FrameDecoder decoder;
    const auto frames = decodeAll(bytes, &decoder);
    int stepsBack = 0;
    for (std::size_t i = 1; i < frames.size(); ++i) {
        EXPECT_EQ(frames[i].seq, static_cast<std::uint16_t>(frames[i - 1].seq + 1));
        stepsBack += frames[i].deviceTimeUs < frames[i - 1].deviceTimeUs;
    }
    EXPECT_EQ(stepsBack, 1);
}

TEST(Misbehaviours, OversizeFrameComesWithEveryHealthAndCostsNoOtherFrame)
{
    SimulatedBoard board = misbehaving(Misbehaviour::OversizeFrame);
    proto::FrameDecoder decoder;
    const auto frames = decodeAll(runBytes(board, 3 * kSecond), &decoder);
    EXPECT_EQ(decoder.counters().oversizeFrames, 2u); // health at 1.25 s and 2.25 s
    EXPECT_EQ(decoder.counters().seqGaps, 0u);
    EXPECT_EQ(decoder.counters().crcErrors, 0u);
    EXPECT_EQ(messagesOf<proto::Health>(frames).size(), 2u);
}

TEST(Misbehaviours, ParamSetAnswersBreakTheirOrderEchoOrRange)
{
    const proto::ParamSet inRange{"twr.range_offset_m", 0.25};
    {
        SimulatedBoard board = misbehaving(Misbehaviour::EchoBeforeAck);
        const auto answers = answersTo(board, inRange);
        ASSERT_EQ(answers.size(), 2u);
        EXPECT_TRUE(std::holds_alternative<proto::ParamValue>(answers[0].message));
        EXPECT_TRUE(std::holds_alternative<proto::Ack>(answers[1].message));
    }
    {
        SimulatedBoard board = misbehaving(Misbehaviour::NoEcho);
        const auto answers = answersTo(board, inRange);
        EXPECT_EQ(messagesOf<proto::Ack>(answers).size(), 1u);
        EXPECT_TRUE(messagesOf<proto::ParamValue>(answers).empty());
    }
    {
        SimulatedBoard board = misbehaving(Misbehaviour::AcceptOutOfRange);
        const auto answers = answersTo(board, proto::ParamSet{"twr.range_offset_m", 3.0});
        ASSERT_EQ(messagesOf<proto::Ack>(answers).size(), 1u);
        EXPECT_EQ(messagesOf<proto::Ack>(answers)[0].code, proto::AckCode::Ok);
        EXPECT_EQ(board.parameters().live("twr.range_offset_m"), ParameterValue{3.0});
        // The other refusals stay.
        const auto wrongType = answersTo(board, proto::ParamSet{"twr.range_offset_m", std::int32_t{1}});
        EXPECT_EQ(messagesOf<proto::Ack>(wrongType)[0].code, proto::AckCode::WrongType);
    }
}

TEST(Misbehaviours, SilentOnMalformedAnswersNothingItCannotRead)
{
    SimulatedBoard board = misbehaving(Misbehaviour::SilentOnMalformed);
    runBoard(board, kSecond);
    std::vector<std::uint8_t> bytes;
    proto::encodeRawFrame(0x7E, {}, 1, 0, bytes);
    const std::uint8_t truncated[] = {40, 'p'};
    proto::encodeRawFrame(static_cast<std::uint8_t>(proto::MessageType::ParamGet), truncated, 2, 0, bytes);
    board.receiveHostBytes(bytes);
    request(board, proto::Health{}, 3);
    EXPECT_TRUE(messagesOf<proto::Ack>(runBoard(board, kSecond + 1000)).empty());
    // What it can read is still answered.
    request(board, proto::ParamGet{"no.such"}, 4);
    EXPECT_EQ(messagesOf<proto::Ack>(runBoard(board, kSecond + 2000)).size(), 1u);
}

TEST(Misbehaviours, InvalidUtf8LogLinesCarryBytesThatAreNotUtf8)
{
    SimulatedBoard board = misbehaving(Misbehaviour::InvalidUtf8);
    int invalid = 0;
    for (const proto::LogLine &line : messagesOf<proto::LogLine>(runBoard(board, 3 * kSecond)))
        invalid += proto::wireUtf8(line.text) != line.text;
    EXPECT_EQ(invalid, 2); // with the health reports at 1.25 s and 2.25 s
}

TEST(Misbehaviours, HealthIntervalDoublesTheConfiguredInterval)
{
    SimulatedBoard board = misbehaving(Misbehaviour::HealthInterval);
    const auto frames = runBoard(board, 5 * kSecond);
    std::vector<std::uint64_t> times;
    for (const proto::DecodedFrame &f : frames) {
        if (std::holds_alternative<proto::Health>(f.message))
            times.push_back(f.deviceTimeUs);
    }
    ASSERT_EQ(times.size(), 2u);
    EXPECT_EQ(times[1] - times[0], 2 * kSecond);
}
