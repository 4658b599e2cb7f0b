// The simulated board as a protocol endpoint: what it sends, how it answers
// host requests, and how its parameters change its behaviour.
#include "SimTestSupport.h"

#include "Angles.h"
#include "ByteIo.h"
#include "Carrier.h"
#include "Direction.h"
#include "Frame.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>

using namespace reloki;
using namespace reloki::sim;
using namespace reloki::sim::testing;

namespace {

constexpr std::uint64_t kSecond = 1'000'000;

/// A board of the paper scenario with its output decoded by one decoder,
/// so that sequence gaps and reboots are counted across calls.
class Bench {
public:
    explicit Bench(const ScenarioConfig &config = {}, std::uint16_t board = 3) : m_board(config, board) {}

    std::vector<proto::DecodedFrame> runFor(std::uint64_t us)
    {
        std::vector<std::uint8_t> bytes;
        const std::uint64_t end = m_board.simTimeUs() + us;
        for (std::uint64_t t = m_board.simTimeUs() + 10'000; t < end; t += 10'000)
            m_board.advanceTo(t, bytes);
        m_board.advanceTo(end, bytes);
        std::vector<proto::DecodedFrame> frames = decodeAll(bytes, &m_decoder);
        m_history.insert(m_history.end(), frames.begin(), frames.end());
        return frames;
    }
    /// Sends a request and returns the board's answer (sent at once).
    std::vector<proto::DecodedFrame> ask(const proto::Message &message)
    {
        request(m_board, message, ++m_hostSeq);
        return runFor(0);
    }
    /// Everything the board sent so far.
    const std::vector<proto::DecodedFrame> &history() const { return m_history; }
    std::uint16_t lastSeq() const { return m_hostSeq; }
    SimulatedBoard &board() { return m_board; }
    const proto::LinkCounters &counters() const { return m_decoder.counters(); }

private:
    SimulatedBoard m_board;
    proto::FrameDecoder m_decoder;
    std::vector<proto::DecodedFrame> m_history;
    std::uint16_t m_hostSeq = 100;
};

std::optional<proto::Ack> ackOf(const std::vector<proto::DecodedFrame> &frames)
{
    const auto acks = messagesOf<proto::Ack>(frames);
    if (acks.empty())
        return std::nullopt;
    return acks.front();
}

double meanUsedRows(const std::vector<proto::RppReport> &reports)
{
    double sum = 0.0;
    for (const proto::RppReport &r : reports)
        sum += std::popcount(r.boardMask);
    return reports.empty() ? 0.0 : sum / static_cast<double>(reports.size());
}

ScenarioConfig cleanSweep(std::uint64_t seed = 4)
{
    ScenarioConfig config;
    config.kind = ScenarioKind::Sweep;
    config.seed = seed;
    config.sweep.tiltMinDeg = 0.0;
    config.sweep.tiltMaxDeg = 30.0;
    config.sweep.panStepDeg = 30.0;
    config.sweep.rangeMinM = 2.5;
    config.sweep.rangeMaxM = 2.5;
    config.sweep.readingsPerCell = 5;
    config.sweep.settleS = 0.0;
    return config;
}

/// Mean error (deg) of the board's own bearing over sweep readings.
double boardBearingError(const std::vector<proto::DecodedFrame> &frames)
{
    double sum = 0.0;
    int count = 0;
    for (const SweepReading &r : sweepReadings(frames)) {
        if (r.report.boardStatus != proto::BoardBearingStatus::Ok)
            continue;
        const Eigen::Vector3d board = directionFromAzEl(r.report.boardAzimuthRad, r.report.boardElevationRad);
        sum += radToDeg(greatCircleAngle(board, directionFromAzEl(r.cell.panRad, r.cell.tiltRad)));
        ++count;
    }
    return count ? sum / count : 180.0;
}

void setParam(Bench &bench, const std::string &name, const ParameterValue &value)
{
    const auto frames = bench.ask(proto::ParamSet{name, value});
    const auto ack = ackOf(frames);
    ASSERT_TRUE(ack) << name;
    ASSERT_EQ(ack->code, proto::AckCode::Ok) << name << ": " << ack->detail;
}

} // namespace

TEST(SimulatedBoard, BootsWithBoardInfoThenReportsHealthAndLogs)
{
    Bench bench;
    const auto frames = bench.runFor(3 * kSecond);
    ASSERT_FALSE(frames.empty());
    const auto *info = std::get_if<proto::BoardInfo>(&frames.front().message);
    ASSERT_NE(info, nullptr);
    EXPECT_EQ(frames.front().seq, 0);
    EXPECT_EQ(frames.front().deviceTimeUs, SimulatedBoard::kBootUs);
    EXPECT_EQ(info->boardId, 3);
    EXPECT_EQ(info->protocolVersion, proto::kProtocolVersion);
    EXPECT_EQ(info->arrayKind, proto::ArrayKindCode::Rta);
    EXPECT_EQ(info->channel, 5);
    EXPECT_NEAR(info->antennaPositionsMm[3][2], 3.0 / 4.0 * 0.95 * 46.196 / 2.0 * std::sqrt(2.0 / 3.0), 0.01);
    EXPECT_FALSE(info->usbSerial.empty());

    const auto logs = messagesOf<proto::LogLine>(frames);
    ASSERT_FALSE(logs.empty());
    EXPECT_NE(logs.front().text.find("booted (reset cause: power-on)"), std::string::npos) << logs.front().text;
    EXPECT_EQ(messagesOf<proto::Health>(frames).size(), 2u); // at 1.25 s and 2.25 s

    const auto reports = messagesOf<proto::RppReport>(frames);
    EXPECT_GT(reports.size(), 40u);
    int withBearing = 0;
    for (const proto::RppReport &r : reports) {
        EXPECT_TRUE(r.sourceId == 1 || r.sourceId == 2);
        EXPECT_LT(r.antennas[0].rxPowerDbm, -70.0f);
        EXPECT_GT(r.antennas[0].rxPowerDbm, -105.0f);
        if (r.boardStatus == proto::BoardBearingStatus::Ok)
            ++withBearing;
    }
    EXPECT_GT(withBearing, static_cast<int>(reports.size()) * 9 / 10);
    EXPECT_EQ(bench.counters().seqGaps, 0u);
    EXPECT_EQ(bench.counters().reboots, 0u);
    EXPECT_EQ(bench.counters().crcErrors, 0u);
}

TEST(SimulatedBoard, HealthCountsTheRppsSinceBoot)
{
    Bench bench;
    const auto health = messagesOf<proto::Health>(bench.runFor(10 * kSecond + 300'000));
    ASSERT_EQ(health.size(), 10u);
    EXPECT_EQ(health.back().uptimeS, 10u);
    EXPECT_GT(health.back().rppAttempts, 180u);
    EXPECT_LT(health.back().failuresInit + health.back().failuresData, 10u);
    EXPECT_GE(health.back().rppAttempts, health[5].rppAttempts);
}

TEST(SimulatedBoard, AgentsRelayApplicationMessagesInPackets)
{
    Bench bench;
    const auto apps = messagesOf<proto::AppMessage>(bench.runFor(12 * kSecond));
    ASSERT_GE(apps.size(), 8u);
    bool sawMultiPacket = false;
    for (const proto::AppMessage &m : apps) {
        EXPECT_EQ(m.packetCount, (m.data.size() + 119) / 120);
        sawMultiPacket |= m.packetCount > 1;
    }
    EXPECT_TRUE(sawMultiPacket);
}

TEST(SimulatedBoard, ALowerThresholdMasksMoreRows)
{
    Bench bench;
    bench.runFor(kSecond);
    const double before = meanUsedRows(messagesOf<proto::RppReport>(bench.runFor(10 * kSecond)));
    const auto answer = bench.ask(proto::ParamSet{"pdoa.threshold_deg", 90.0});
    const auto ack = ackOf(answer);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->code, proto::AckCode::Ok);
    EXPECT_EQ(ack->requestSeq, bench.lastSeq());
    EXPECT_EQ(ack->requestType, static_cast<std::uint8_t>(proto::MessageType::ParamSet));
    const auto echo = messagesOf<proto::ParamValue>(answer);
    ASSERT_EQ(echo.size(), 1u);
    EXPECT_EQ(echo.front().name, "pdoa.threshold_deg");
    EXPECT_EQ(echo.front().value, ParameterValue{90.0});
    const double after = meanUsedRows(messagesOf<proto::RppReport>(bench.runFor(10 * kSecond)));
    EXPECT_GT(before, 5.0);
    EXPECT_LT(after, before - 1.0);
}

TEST(SimulatedBoard, CalibratedBiasesImproveTheBoardsOwnBearing)
{
    Bench uncalibrated(cleanSweep(), 1);
    const double before = boardBearingError(uncalibrated.runFor(40 * kSecond));

    Bench calibrated(cleanSweep(), 1);
    calibrated.runFor(SimulatedBoard::kBootUs + 1000);
    const std::array<double, kPairCount> offsets = calibrated.board().physics().pairOffsetsRad(*Carrier::forChannel(5));
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        setParam(calibrated, biasParameterName(pair), radToDeg(-offsets[pair]));
    const double after = boardBearingError(calibrated.runFor(40 * kSecond));
    EXPECT_LT(after, 5.0);
    EXPECT_LT(after, before - 3.0);
}

TEST(SimulatedBoard, TheArrayGeometryParametersShapeTheBearing)
{
    Bench bench(cleanSweep(), 1);
    bench.runFor(SimulatedBoard::kBootUs + 1000);
    // A custom array with A1 and A2 swapped: the board computes with the
    // wrong geometry and its bearing goes wrong.
    const ParameterSchema &schema = ParameterSchema::board();
    for (std::size_t axis = 0; axis < 3; ++axis) {
        const std::string a1 = antennaPositionParameterName(0, axis);
        const std::string a2 = antennaPositionParameterName(1, axis);
        const double v1 = std::get<double>(schema.find(a1)->defaultValue);
        const double v2 = std::get<double>(schema.find(a2)->defaultValue);
        setParam(bench, a1, v2);
        setParam(bench, a2, v1);
    }
    const double asRta = boardBearingError(bench.runFor(10 * kSecond));
    setParam(bench, "array.kind", std::int32_t{2}); // custom
    const auto frames = bench.runFor(10 * kSecond);
    EXPECT_GT(boardBearingError(frames), asRta + 20.0);

    // Coplanar positions: no bearing at all, and the board says why.
    for (std::size_t n = 0; n < kAntennaCount; ++n)
        setParam(bench, antennaPositionParameterName(n, 2), 0.0);
    const auto flat = bench.runFor(5 * kSecond);
    bool warned = false;
    for (const proto::LogLine &line : messagesOf<proto::LogLine>(bench.history()))
        warned |=
            line.severity == proto::Severity::Warning && line.text.find("array geometry invalid") != std::string::npos;
    EXPECT_TRUE(warned);
    for (const proto::RppReport &r : messagesOf<proto::RppReport>(flat)) {
        if (r.twrOk) {
            EXPECT_EQ(r.boardStatus, proto::BoardBearingStatus::RankDeficient);
        }
    }
    const auto info = messagesOf<proto::BoardInfo>(bench.ask(proto::BoardInfoRequest{}));
    ASSERT_EQ(info.size(), 1u);
    EXPECT_EQ(info.front().arrayKind, proto::ArrayKindCode::Custom);
    EXPECT_EQ(info.front().antennaPositionsMm[3][2], 0.0f);
}

TEST(SimulatedBoard, ARebootRestartsTheSequenceAndTheDeviceTime)
{
    Bench bench;
    bench.runFor(5 * kSecond);
    const auto answer = bench.ask(proto::Reboot{});
    const auto ack = ackOf(answer);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->code, proto::AckCode::Ok);
    EXPECT_EQ(bench.counters().reboots, 0u);

    const auto after = bench.runFor(kSecond);
    ASSERT_FALSE(after.empty());
    EXPECT_TRUE(std::holds_alternative<proto::BoardInfo>(after.front().message));
    EXPECT_EQ(after.front().seq, 0);
    EXPECT_EQ(after.front().deviceTimeUs, SimulatedBoard::kBootUs);
    EXPECT_TRUE(after.front().newSegment);
    EXPECT_EQ(bench.counters().reboots, 1u);
    EXPECT_EQ(bench.board().bootCount(), 2u);
    const auto logs = messagesOf<proto::LogLine>(after);
    ASSERT_FALSE(logs.empty());
    EXPECT_NE(logs.front().text.find("host request"), std::string::npos);
    // Requests sent while it boots are lost, as on the board.
    Bench booting;
    booting.runFor(kSecond);
    booting.ask(proto::Reboot{});
    EXPECT_TRUE(ackOf(booting.ask(proto::ParamGet{"pdoa.threshold_deg"})) == std::nullopt);
}

TEST(SimulatedBoard, ParameterListGetAndErrors)
{
    Bench bench;
    bench.runFor(kSecond);
    const ParameterSchema &schema = ParameterSchema::board();

    const auto list = messagesOf<proto::ParamValue>(bench.ask(proto::ParamListRequest{}));
    ASSERT_EQ(list.size(), schema.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
        EXPECT_EQ(list[i].index, i);
        EXPECT_EQ(list[i].count, schema.size());
        EXPECT_EQ(list[i].name, schema.at(i).name);
    }
    EXPECT_EQ(list[*schema.indexOf("board.node_id")].value, ParameterValue{std::int32_t{3}});

    const auto get = bench.ask(proto::ParamGet{"pdoa.threshold_deg"});
    ASSERT_EQ(messagesOf<proto::ParamValue>(get).size(), 1u);
    EXPECT_EQ(messagesOf<proto::ParamValue>(get).front().value, ParameterValue{165.0});

    struct Case {
        proto::Message request;
        proto::AckCode code;
        std::string detail;
    };
    for (const Case &c :
         {Case{proto::ParamGet{"nope"}, proto::AckCode::UnknownParameter, "unknown parameter 'nope'"},
          Case{proto::ParamSet{"nope", 1.0}, proto::AckCode::UnknownParameter, "unknown parameter 'nope'"},
          Case{proto::ParamSet{"pdoa.threshold_deg", 181.0}, proto::AckCode::OutOfRange,
               "pdoa.threshold_deg must be within 90..180 deg, got 181 deg"},
          Case{proto::ParamSet{"pdoa.threshold_deg", true}, proto::AckCode::WrongType,
               "pdoa.threshold_deg takes a real number, got bool true"},
          Case{proto::ParamSet{"board.schema_version", std::int32_t{2}}, proto::AckCode::ReadOnly,
               "board.schema_version is read-only"},
          Case{proto::RppReport{}, proto::AckCode::BadRequest, "the board does not accept rpp_report from the host"}}) {
        const auto answer = bench.ask(c.request);
        const auto ack = ackOf(answer);
        ASSERT_TRUE(ack);
        EXPECT_EQ(ack->code, c.code);
        EXPECT_EQ(ack->detail, c.detail);
        EXPECT_EQ(ack->requestSeq, bench.lastSeq());
        EXPECT_TRUE(messagesOf<proto::ParamValue>(answer).empty()); // nothing changed, nothing echoed
    }
    // The refused set left the value alone.
    EXPECT_EQ(messagesOf<proto::ParamValue>(bench.ask(proto::ParamGet{"pdoa.threshold_deg"})).front().value,
              ParameterValue{165.0});
}

TEST(SimulatedBoard, UnsavedChangesAreLostOnRebootAndSavedOnesKept)
{
    Bench bench;
    bench.runFor(kSecond);
    setParam(bench, "pdoa.threshold_deg", 120.0);
    setParam(bench, "rpp.timeout_ms", std::int32_t{80});
    EXPECT_EQ(ackOf(bench.ask(proto::ParamSave{}))->code, proto::AckCode::Ok);
    setParam(bench, "pdoa.threshold_deg", 150.0);
    bench.ask(proto::Reboot{});
    bench.runFor(kSecond);
    auto value = [&](const char *name) {
        return messagesOf<proto::ParamValue>(bench.ask(proto::ParamGet{name})).front().value;
    };
    EXPECT_EQ(value("pdoa.threshold_deg"), ParameterValue{120.0});
    EXPECT_EQ(value("rpp.timeout_ms"), ParameterValue{std::int32_t{80}});

    // Reset restores the defaults in RAM; a reboot without saving brings
    // the saved values back.
    const auto reset = ackOf(bench.ask(proto::ParamReset{}));
    ASSERT_TRUE(reset);
    EXPECT_EQ(reset->code, proto::AckCode::Ok);
    EXPECT_EQ(value("pdoa.threshold_deg"), ParameterValue{165.0});
    bench.ask(proto::Reboot{});
    bench.runFor(kSecond);
    EXPECT_EQ(value("pdoa.threshold_deg"), ParameterValue{120.0});
}

TEST(SimulatedBoard, ChannelNineTakesEffectAfterSaveAndRebootAndChangesTheWavelength)
{
    Bench bench;
    bench.runFor(kSecond);
    const auto answer = bench.ask(proto::ParamSet{"radio.channel", std::int32_t{1}});
    ASSERT_EQ(ackOf(answer)->code, proto::AckCode::Ok);
    EXPECT_EQ(ackOf(answer)->detail, "takes effect after save and reboot");
    EXPECT_EQ(messagesOf<proto::BoardInfo>(bench.ask(proto::BoardInfoRequest{})).front().channel, 5);

    bench.ask(proto::ParamSave{});
    bench.ask(proto::Reboot{});
    const auto after = bench.runFor(3 * kSecond);
    const auto infos = messagesOf<proto::BoardInfo>(after);
    ASSERT_EQ(infos.size(), 1u);
    EXPECT_EQ(infos.front().channel, 9);
    // The rta positions follow the spacing factor on the new wavelength.
    const double ratio = Carrier::forChannel(9)->wavelength() / Carrier::forChannel(5)->wavelength();
    EXPECT_NEAR(infos.front().antennaPositionsMm[3][2], 3.0 / 4.0 * 0.95 * 46.196 / 2.0 * std::sqrt(2.0 / 3.0) * ratio,
                0.01);
    // The swarm moved with it: the neighbours are still heard.
    EXPECT_GT(messagesOf<proto::RppReport>(after).size(), 30u);
    EXPECT_EQ(bench.board().config().receiver.carrier.channel, 9);
}

TEST(SimulatedBoard, ATimeoutShorterThanAPhaseEndsEveryTransactionThere)
{
    Bench bench;
    bench.runFor(kSecond);
    setParam(bench, "rpp.timeout_ms", std::int32_t{15}); // the ranging phase takes 20 ms
    const auto frames = bench.runFor(3 * kSecond);
    const auto reports = messagesOf<proto::RppReport>(frames);
    ASSERT_GT(reports.size(), 30u);
    for (const proto::RppReport &r : reports) {
        EXPECT_FALSE(r.twrOk);
        EXPECT_EQ(r.boardStatus, proto::BoardBearingStatus::NoMeasurement);
    }
    int warnings = 0;
    for (const proto::LogLine &line : messagesOf<proto::LogLine>(frames))
        warnings += line.text.find("rpp.timeout_ms") != std::string::npos;
    EXPECT_EQ(warnings, 1);
    const auto health = messagesOf<proto::Health>(frames);
    ASSERT_FALSE(health.empty());
    EXPECT_GT(health.back().failuresRanging, 30u);
}

TEST(SimulatedBoard, SlowerRadioSettingsLengthenTheRpps)
{
    Bench bench;
    bench.runFor(kSecond);
    setParam(bench, "radio.data_rate", std::int32_t{0});       // 110 kbit/s
    setParam(bench, "radio.preamble_length", std::int32_t{4}); // 1024 symbols
    setParam(bench, "rpp.timeout_ms", std::int32_t{200});
    bench.ask(proto::ParamSave{});
    bench.ask(proto::Reboot{});
    bench.runFor(kSecond);
    const auto reports = messagesOf<proto::RppReport>(bench.runFor(10 * kSecond));
    EXPECT_LT(reports.size() / 10.0, 15.0);
    EXPECT_GT(reports.size() / 10.0, 5.0);
}

TEST(SimulatedBoard, RawIqOffSendsZerosButKeepsTheBoardsBearing)
{
    Bench bench;
    bench.runFor(kSecond);
    setParam(bench, "report.raw_iq", false);
    const auto reports = messagesOf<proto::RppReport>(bench.runFor(2 * kSecond));
    ASSERT_FALSE(reports.empty());
    int withBearing = 0;
    for (const proto::RppReport &r : reports) {
        for (const proto::AntennaSample &a : r.antennas) {
            EXPECT_EQ(a.i, 0);
            EXPECT_EQ(a.q, 0);
        }
        withBearing += r.boardStatus == proto::BoardBearingStatus::Ok;
    }
    EXPECT_GT(withBearing, 0);
}

TEST(SimulatedBoard, ACirRequestIsAnsweredWithTheNextRpp)
{
    Bench bench;
    bench.runFor(kSecond);
    const auto answer = bench.ask(proto::CirRequest{8, 8});
    ASSERT_EQ(ackOf(answer)->code, proto::AckCode::Ok);
    const auto frames = bench.runFor(kSecond);
    const auto replies = messagesOf<proto::CirReply>(frames);
    ASSERT_EQ(replies.size(), 1u);
    const proto::CirReply &cir = replies.front();
    // It follows the report of the same RPP.
    std::optional<proto::RppReport> report;
    for (const proto::DecodedFrame &f : frames) {
        if (const auto *r = std::get_if<proto::RppReport>(&f.message))
            report = *r;
        if (std::holds_alternative<proto::CirReply>(f.message))
            break;
    }
    ASSERT_TRUE(report);
    EXPECT_EQ(cir.sourceId, report->sourceId);
    EXPECT_EQ(cir.rppSeq, report->rppSeq);
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        ASSERT_EQ(cir.taps[n].size(), 17u);
        // The strongest tap is at the first path, near the reported index.
        std::size_t peak = 0;
        double best = 0.0;
        for (std::size_t t = 0; t < cir.taps[n].size(); ++t) {
            const double magnitude = std::hypot(cir.taps[n][t].i, cir.taps[n][t].q);
            if (magnitude > best) {
                best = magnitude;
                peak = t;
            }
        }
        const double firstPath = report->antennas[n].firstPathIndex / 64.0;
        EXPECT_NEAR(cir.firstTapIndex + static_cast<double>(peak), firstPath, 1.5);
        EXPECT_GT(best, 0.5 * std::hypot(report->antennas[n].i, report->antennas[n].q));
    }
    EXPECT_TRUE(messagesOf<proto::CirReply>(bench.runFor(kSecond)).empty()); // one request, one reply

    EXPECT_EQ(ackOf(bench.ask(proto::CirRequest{40, 40}))->code, proto::AckCode::BadRequest);
    setParam(bench, "report.cir_snapshots", false);
    EXPECT_EQ(ackOf(bench.ask(proto::CirRequest{8, 8}))->code, proto::AckCode::BadRequest);
    setParam(bench, "report.cir_snapshots", true);
    EXPECT_EQ(ackOf(bench.ask(proto::CirRequest{8, 8}))->code, proto::AckCode::Ok);
    bench.runFor(kSecond);
    setParam(bench, "report.cir_snapshots", false);
    const auto refused = ackOf(bench.ask(proto::CirRequest{8, 8}));
    EXPECT_EQ(refused->code, proto::AckCode::BadRequest);
    EXPECT_EQ(refused->detail, "CIR snapshots are off (report.cir_snapshots)");
}

// 64 taps (31 before the first path, 32 after) would make a payload of
// 1,031 bytes, past the frame's 1,024: refused, while the 63 that fit come
// whole in a frame every receiver takes.
TEST(SimulatedBoard, ACirRequestBeyondWhatAFrameHoldsIsRefusedAndTheLargestFits)
{
    Bench bench;
    bench.runFor(kSecond);
    const auto tooMany = ackOf(bench.ask(proto::CirRequest{31, 32}));
    ASSERT_TRUE(tooMany);
    EXPECT_EQ(tooMany->code, proto::AckCode::BadRequest);
    EXPECT_NE(tooMany->detail.find("at most 63 taps"), std::string::npos) << tooMany->detail;

    ASSERT_EQ(ackOf(bench.ask(proto::CirRequest{31, 31}))->code, proto::AckCode::Ok);
    const auto replies = messagesOf<proto::CirReply>(bench.runFor(kSecond));
    ASSERT_EQ(replies.size(), 1u);
    for (const auto &antenna : replies.front().taps)
        EXPECT_EQ(antenna.size(), proto::kMaxCirTaps);
    const std::vector<std::uint8_t> frame = proto::encodeFrame(replies.front(), 1, 0);
    EXPECT_LE(frame.size(), proto::kMaxFrameBytes);
}

// A name of 85 euro signs is 255 bytes; the ack that quotes it must cut it
// on a character boundary, and a name with bytes that are not UTF-8 comes
// back valid, never as the host's bytes.
TEST(SimulatedBoard, AnAcksDetailIsValidUtf8CutOnACharacterBoundary)
{
    Bench bench;
    bench.runFor(kSecond);
    std::string euros;
    for (int i = 0; i < 85; ++i)
        euros += "\xE2\x82\xAC";
    for (const std::string &name : {euros, std::string("pdoa.\xFF\xC0threshold")}) {
        const auto answer = ackOf(bench.ask(proto::ParamSet{name, 150.0}));
        ASSERT_TRUE(answer);
        EXPECT_EQ(answer->code, proto::AckCode::UnknownParameter);
        EXPECT_LE(answer->detail.size(), 255u);
        EXPECT_EQ(proto::wireUtf8(answer->detail, 1000), answer->detail) << "valid UTF-8 throughout";
    }
}

// One answer to every request the board cannot act on: a type it does not
// know, a payload that does not decode, a board-to-host type.
TEST(SimulatedBoard, EveryRequestItCannotReadIsAnsweredBadRequest)
{
    Bench bench;
    bench.runFor(kSecond);
    struct Case {
        std::uint8_t type;
        std::vector<std::uint8_t> payload;
        std::string detail;
    };
    const std::vector<Case> cases{
        {0x7e, {}, "unknown message type 0x7e"},
        {static_cast<std::uint8_t>(proto::MessageType::ParamGet), {5, 'a', 'b'}, "malformed param_get payload (0x11)"},
        {static_cast<std::uint8_t>(proto::MessageType::ParamSet), {1, 'x', 9}, "malformed param_set payload (0x12)"},
        {static_cast<std::uint8_t>(proto::MessageType::CirRequest), {2}, "malformed cir_request payload (0x20)"},
    };
    std::uint16_t seq = 500;
    for (const Case &c : cases) {
        std::vector<std::uint8_t> bytes;
        proto::encodeRawFrame(c.type, c.payload, ++seq, 0, bytes);
        bench.board().receiveHostBytes(bytes);
        const auto answer = ackOf(bench.runFor(0));
        ASSERT_TRUE(answer) << c.detail;
        EXPECT_EQ(answer->code, proto::AckCode::BadRequest) << c.detail;
        EXPECT_EQ(answer->requestType, c.type);
        EXPECT_EQ(answer->requestSeq, seq);
        EXPECT_EQ(answer->detail, c.detail);
    }
    const auto wrongWay = ackOf(bench.ask(proto::Health{}));
    ASSERT_TRUE(wrongWay);
    EXPECT_EQ(wrongWay->code, proto::AckCode::BadRequest);
}

TEST(SimulatedBoard, HostBytesInAnyChunkingGetTheSameAnswers)
{
    std::vector<std::uint8_t> requests;
    proto::encodeFrame(proto::ParamGet{"pdoa.threshold_deg"}, 1, 0, requests);
    proto::encodeFrame(proto::ParamSet{"pdoa.threshold_deg", 150.0}, 2, 0, requests);
    proto::encodeFrame(proto::BoardInfoRequest{}, 3, 0, requests);

    SimulatedBoard whole(ScenarioConfig{}, 3);
    SimulatedBoard bytewise(ScenarioConfig{}, 3);
    std::vector<std::uint8_t> a;
    std::vector<std::uint8_t> b;
    whole.advanceTo(kSecond, a);
    bytewise.advanceTo(kSecond, b);
    whole.receiveHostBytes(requests);
    for (std::uint8_t byte : requests)
        bytewise.receiveHostBytes(std::span(&byte, 1));
    whole.advanceTo(2 * kSecond, a);
    bytewise.advanceTo(2 * kSecond, b);
    EXPECT_EQ(a, b);
    EXPECT_EQ(messagesOf<proto::BoardInfo>(decodeAll(a)).size(), 2u);
}

TEST(SimulatedBoard, ASweepAnnouncesEveryCellBeforeItsReadings)
{
    ScenarioConfig config = cleanSweep();
    config.sweep.settleS = 0.2;
    SimulatedBoard board(config, 1);
    const auto frames = runBoard(board, 60 * kSecond, 100'000);
    const auto markers = messagesOf<proto::CellMarker>(frames);
    ASSERT_EQ(markers.size(), config.sweep.cellCount());
    for (std::size_t i = 0; i < markers.size(); ++i) {
        EXPECT_EQ(markers[i].cellIndex, i);
        EXPECT_EQ(markers[i].readings, 5);
        EXPECT_FLOAT_EQ(markers[i].trueRangeM, 2.5f);
    }
    // At 2.5 m every cell gets its readings, and they follow its marker.
    std::map<std::uint32_t, int> perCell;
    for (const SweepReading &r : sweepReadings(frames))
        ++perCell[r.cell.cellIndex];
    ASSERT_EQ(perCell.size(), markers.size());
    for (const auto &[cell, count] : perCell)
        EXPECT_EQ(count, 5) << "cell " << cell;
    bool finished = false;
    for (const proto::LogLine &line : messagesOf<proto::LogLine>(frames))
        finished |= line.text.find("sweep finished") != std::string::npos;
    EXPECT_TRUE(finished);
}

TEST(SimulatedBoard, TheRigCanCarryAnotherBoardsHardware)
{
    // The paper scenario's receiver (board 3) of board seed 7 ...
    ScenarioConfig paper;
    paper.seed = 7;
    const SimulatedBoard receiver(paper, 3);
    // ... put on the rig of a sweep with other noise: the same cable
    // offsets and the same distortion, while the rig still answers as board 1.
    ScenarioConfig sweep = cleanSweep(99);
    sweep.boardSeed = 7;
    sweep.rigHardwareOf = 3;
    ASSERT_FALSE(sweep.problem()) << *sweep.problem();
    const SimulatedBoard rig(sweep, 1);
    EXPECT_EQ(rig.boardInfo().boardId, 1);
    const Carrier carrier = *Carrier::forChannel(5);
    EXPECT_EQ(rig.physics().pairOffsetsRad(carrier), receiver.physics().pairOffsetsRad(carrier));
    const auto &positions = rig.physics().antennaPositionsM();
    const double k = 2.0 * kPi / carrier.wavelength();
    for (double elevationDeg : {-70.0, 0.0, 40.0}) {
        const Eigen::Vector3d u = directionFromAzEl(degToRad(30.0), degToRad(elevationDeg));
        EXPECT_EQ(rig.physics().distortion().at(u, positions, k).phaseRad,
                  receiver.physics().distortion().at(u, positions, k).phaseRad)
            << elevationDeg;
    }
    // The source keeps its own hardware, and without the option the rig too.
    EXPECT_EQ(sweep.hardwareId(2), 2);
    sweep.rigHardwareOf.reset();
    EXPECT_NE(SimulatedBoard(sweep, 1).physics().pairOffsetsRad(carrier), receiver.physics().pairOffsetsRad(carrier));

    // Only a sweep has a rig, and only boards 1..16 have hardware to lend.
    paper.rigHardwareOf = 3;
    EXPECT_TRUE(paper.problem());
    for (std::uint16_t board : {0, 17}) {
        sweep.rigHardwareOf = board;
        EXPECT_TRUE(sweep.problem()) << board;
    }
}

TEST(SimulatedBoard, PowerCycleBootsAgainAndDropsWhatWasNotSent)
{
    SimulatedBoard board(ScenarioConfig{}, 3);
    std::vector<std::uint8_t> bytes;
    board.advanceTo(2 * kSecond, bytes);
    request(board, proto::BoardInfoRequest{});
    board.powerOff(2 * kSecond);
    EXPECT_FALSE(board.poweredOn());
    std::vector<std::uint8_t> whileOff;
    board.advanceTo(4 * kSecond, whileOff);
    EXPECT_TRUE(whileOff.empty());
    board.powerOn(4 * kSecond);
    std::vector<std::uint8_t> after;
    board.advanceTo(5 * kSecond, after);
    const auto frames = decodeAll(after);
    ASSERT_FALSE(frames.empty());
    EXPECT_TRUE(std::holds_alternative<proto::BoardInfo>(frames.front().message));
    EXPECT_EQ(frames.front().seq, 0);
}
