// The firmware library's encoders (firmware/src/reloki_encode.c) against the
// station: every board-to-host message with random fields, encoded by the
// C library, must be the very bytes proto::encodeFrame gives for the same
// values, and decode through the station's FrameDecoder to those values.
#include "FirmwareStructs.h"
#include "FirmwareTestSupport.h"

#include "ByteIo.h"
#include "Frame.h"
#include "FrameDecoder.h"
#include "Messages.h"

#include "reloki_encode.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

using namespace reloki::proto;
using reloki::firmware_test::RandomValues;
using reloki::sim::firmwareStruct;
using reloki::sim::firmwareText;
using reloki::sim::firmwareValue;

namespace {

constexpr int kRounds = 300;

// What the station decodes from a message it encoded: its strings as the
// wire carries them.
Message asOnTheWire(Message message)
{
    std::visit(
        [](auto &m) {
            using T = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<T, BoardInfo>)
                m.usbSerial = wireUtf8(m.usbSerial);
            else if constexpr (std::is_same_v<T, LogLine>)
                m.text = wireUtf8(m.text);
            else if constexpr (std::is_same_v<T, ParamValue>)
                m.name = wireUtf8(m.name);
            else if constexpr (std::is_same_v<T, Ack>)
                m.detail = wireUtf8(m.detail);
        },
        message);
    return message;
}

// Encodes `c` with the C encoder and checks it byte for byte against the
// station's encoding of `expected`, then through the station's decoder;
// also that every buffer one byte too small is refused.
template <typename C>
void checkAgainstStation(size_t (*encode)(const reloki_frame_out *, const C *), const C &c, const Message &expected,
                         std::uint16_t seq, std::uint64_t timeUs, bool compareFields = true)
{
    std::vector<std::uint8_t> buffer(RELOKI_MAX_FRAME_BYTES + 8, 0xEE);
    reloki_frame_out out{buffer.data(), RELOKI_MAX_FRAME_BYTES, seq, timeUs};
    const std::size_t size = encode(&out, &c);
    const std::vector<std::uint8_t> station = encodeFrame(expected, seq, timeUs);
    ASSERT_EQ(size, station.size()) << messageTypeName(static_cast<std::uint8_t>(messageType(expected)));
    ASSERT_EQ(std::vector<std::uint8_t>(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(size)), station);

    FrameDecoder decoder;
    std::vector<DecodedFrame> frames;
    decoder.feed(std::span(buffer.data(), size), [&](DecodedFrame &&f) { frames.push_back(std::move(f)); });
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].type, static_cast<std::uint8_t>(messageType(expected)));
    EXPECT_EQ(frames[0].seq, seq);
    EXPECT_EQ(frames[0].deviceTimeUs, timeUs);
    if (compareFields) {
        EXPECT_EQ(frames[0].message, asOnTheWire(expected));
    }

    for (const std::size_t capacity : {std::size_t{0}, std::size_t{1}, std::size_t{15}, size - 1}) {
        std::vector<std::uint8_t> small(capacity + 1, 0xEE);
        reloki_frame_out tight{small.data(), capacity, seq, timeUs};
        EXPECT_EQ(encode(&tight, &c), 0u) << "capacity " << capacity;
        EXPECT_EQ(small[capacity], 0xEE) << "wrote past the capacity";
    }
}

} // namespace

TEST(FirmwareEncoder, BoardInfoMatchesTheStationForRandomFields)
{
    RandomValues rnd(1);
    for (int round = 0; round < kRounds; ++round) {
        BoardInfo m;
        m.boardId = rnd.integer<std::uint16_t>();
        m.usbSerial = rnd.text();
        for (auto &v : m.firmwareVersion)
            v = rnd.integer<std::uint8_t>();
        m.protocolVersion = rnd.integer<std::uint16_t>();
        m.arrayKind = static_cast<ArrayKindCode>(rnd.below(3));
        for (auto &p : m.antennaPositionsMm)
            for (float &v : p)
                v = rnd.finiteFloat();
        m.channel = rnd.integer<std::uint8_t>();

        reloki_board_info c{};
        c.board_id = m.boardId;
        c.usb_serial = firmwareText(m.usbSerial);
        std::memcpy(c.firmware, m.firmwareVersion.data(), 3);
        c.protocol_version = m.protocolVersion;
        c.array_kind = static_cast<std::uint8_t>(m.arrayKind);
        for (int a = 0; a < 4; ++a)
            for (int axis = 0; axis < 3; ++axis)
                c.antenna_mm[a][axis] =
                    m.antennaPositionsMm[static_cast<std::size_t>(a)][static_cast<std::size_t>(axis)];
        c.channel = m.channel;
        checkAgainstStation(reloki_encode_board_info, c, m, rnd.integer<std::uint16_t>(), rnd.u64());
    }
}

namespace {

RppReport randomRpp(RandomValues &rnd)
{
    RppReport m;
    m.sourceId = rnd.integer<std::uint16_t>();
    m.rppSeq = rnd.integer<std::uint16_t>();
    m.twrOk = rnd.chance(2);
    m.rangeM = rnd.finiteFloat();
    for (AntennaSample &a : m.antennas) {
        a.i = rnd.integer<std::int16_t>();
        a.q = rnd.integer<std::int16_t>();
        a.sfdAngleRad = rnd.finiteFloat();
        a.firstPathIndex = rnd.integer<std::uint16_t>();
        a.firstPathPowerDbm = rnd.finiteFloat();
        a.rxPowerDbm = rnd.finiteFloat();
    }
    m.boardStatus = static_cast<BoardBearingStatus>(rnd.below(4));
    m.boardMask = rnd.integer<std::uint8_t>();
    m.boardAzimuthRad = rnd.finiteFloat();
    m.boardElevationRad = rnd.finiteFloat();
    return m;
}

} // namespace

TEST(FirmwareEncoder, RppReportMatchesTheStationForRandomFields)
{
    RandomValues rnd(2);
    for (int round = 0; round < kRounds; ++round) {
        const RppReport m = randomRpp(rnd);
        checkAgainstStation(reloki_encode_rpp_report, firmwareStruct(m), m, rnd.integer<std::uint16_t>(), rnd.u64());
    }
}

TEST(FirmwareEncoder, NanAndInfinityCrossBitForBit)
{
    RandomValues rnd(3);
    for (int round = 0; round < kRounds; ++round) {
        RppReport m = randomRpp(rnd);
        const std::uint32_t special[] = {0x7FC00000u, 0x7F800001u, 0xFFFFFFFFu, 0x7F800000u, 0xFF800000u, 0x80000000u};
        std::uint32_t bits =
            special[rnd.below(6)] ^ (rnd.chance(2) ? 0u : static_cast<std::uint32_t>(rnd.below(0x3FFFFF)));
        if ((bits & 0x7F800000u) != 0x7F800000u)
            bits = special[0];
        std::memcpy(&m.rangeM, &bits, 4);
        std::memcpy(&m.boardAzimuthRad, &bits, 4);
        checkAgainstStation(reloki_encode_rpp_report, firmwareStruct(m), m, 1, 2, false);

        ParamValue p;
        p.name = "pdoa.threshold_deg";
        std::uint64_t bits64 = 0x7FF0000000000000ull | (rnd.u64() & 0x000FFFFFFFFFFFFFull);
        if (rnd.chance(2))
            bits64 |= 0x8000000000000000ull;
        double d;
        std::memcpy(&d, &bits64, 8);
        p.value = d;
        reloki_param_value c{};
        c.name = firmwareText(p.name);
        c.value = firmwareValue(p.value);
        checkAgainstStation(reloki_encode_param_value, c, p, 1, 2, false);
    }
}

TEST(FirmwareEncoder, AppMessageMatchesTheStationUpTo960Bytes)
{
    RandomValues rnd(4);
    for (int round = 0; round < kRounds; ++round) {
        AppMessage m;
        m.sourceId = rnd.integer<std::uint16_t>();
        m.messageId = rnd.integer<std::uint16_t>();
        m.packetCount = rnd.integer<std::uint8_t>();
        m.data.resize(static_cast<std::size_t>(round == 0 ? 960 : round == 1 ? 0 : rnd.below(961)));
        for (auto &b : m.data)
            b = rnd.integer<std::uint8_t>();
        const reloki_app_message c{m.sourceId, m.messageId, m.packetCount, m.data.data(), m.data.size()};
        checkAgainstStation(reloki_encode_app_message, c, m, rnd.integer<std::uint16_t>(), rnd.u64());
    }
}

TEST(FirmwareEncoder, HealthMatchesTheStationForRandomFields)
{
    RandomValues rnd(5);
    for (int round = 0; round < kRounds; ++round) {
        Health m;
        for (std::uint32_t *v : {&m.uptimeS, &m.rppAttempts, &m.failuresInit, &m.failuresData, &m.failuresRanging,
                                 &m.failuresBearing, &m.csmaBackoffs})
            *v = rnd.integer<std::uint32_t>();
        m.queueDepth = rnd.integer<std::uint16_t>();
        const reloki_health c{m.uptimeS,         m.rppAttempts,     m.failuresInit, m.failuresData,
                              m.failuresRanging, m.failuresBearing, m.csmaBackoffs, m.queueDepth};
        checkAgainstStation(reloki_encode_health, c, m, rnd.integer<std::uint16_t>(), rnd.u64());
    }
}

TEST(FirmwareEncoder, LogLineCutsAndRepairsTextAsTheStationDoes)
{
    RandomValues rnd(6);
    for (int round = 0; round < kRounds; ++round) {
        LogLine m;
        m.severity = static_cast<Severity>(rnd.below(4));
        m.text = rnd.text(600);
        const reloki_log_line c{static_cast<std::uint8_t>(m.severity), firmwareText(m.text)};
        checkAgainstStation(reloki_encode_log_line, c, m, rnd.integer<std::uint16_t>(), rnd.u64());
    }
}

TEST(FirmwareEncoder, ParamValueMatchesTheStationForEveryValueKind)
{
    RandomValues rnd(7);
    for (int round = 0; round < kRounds; ++round) {
        ParamValue m;
        m.index = rnd.integer<std::uint16_t>();
        m.count = rnd.integer<std::uint16_t>();
        m.name = rnd.text(300);
        switch (rnd.below(3)) {
        case 0:
            m.value = rnd.integer<std::int32_t>();
            break;
        case 1:
            m.value = rnd.finiteDouble();
            break;
        default:
            m.value = rnd.chance(2);
            break;
        }
        const reloki_param_value c{m.index, m.count, firmwareText(m.name), firmwareValue(m.value)};
        checkAgainstStation(reloki_encode_param_value, c, m, rnd.integer<std::uint16_t>(), rnd.u64());
    }
}

TEST(FirmwareEncoder, AckMatchesTheStationForEveryCode)
{
    RandomValues rnd(8);
    for (int round = 0; round < kRounds; ++round) {
        Ack m;
        m.requestType = rnd.integer<std::uint8_t>();
        m.requestSeq = rnd.integer<std::uint16_t>();
        m.code = static_cast<AckCode>(rnd.below(8));
        m.detail = rnd.text();
        const reloki_ack c{m.requestType, m.requestSeq, static_cast<std::uint8_t>(m.code), firmwareText(m.detail)};
        checkAgainstStation(reloki_encode_ack, c, m, rnd.integer<std::uint16_t>(), rnd.u64());
    }
}

TEST(FirmwareEncoder, CirReplyMatchesTheStationUpTo63Taps)
{
    RandomValues rnd(9);
    for (int round = 0; round < kRounds; ++round) {
        CirReply m;
        m.sourceId = rnd.integer<std::uint16_t>();
        m.rppSeq = rnd.integer<std::uint16_t>();
        m.firstTapIndex = rnd.integer<std::uint16_t>();
        const std::size_t count = round == 0 ? 63 : round == 1 ? 1 : static_cast<std::size_t>(1 + rnd.below(63));
        std::array<std::vector<reloki_cir_tap>, 4> taps;
        for (std::size_t a = 0; a < 4; ++a) {
            m.taps[a].resize(count);
            for (CirTap &t : m.taps[a]) {
                t = {rnd.integer<std::int16_t>(), rnd.integer<std::int16_t>()};
                taps[a].push_back({t.i, t.q});
            }
        }
        const reloki_cir_reply c{m.sourceId,
                                 m.rppSeq,
                                 m.firstTapIndex,
                                 static_cast<std::uint8_t>(count),
                                 {taps[0].data(), taps[1].data(), taps[2].data(), taps[3].data()}};
        checkAgainstStation(reloki_encode_cir_reply, c, m, rnd.integer<std::uint16_t>(), rnd.u64());
    }
}

TEST(FirmwareEncoder, CellMarkerMatchesTheStationForRandomFields)
{
    RandomValues rnd(10);
    for (int round = 0; round < kRounds; ++round) {
        CellMarker m;
        m.cellIndex = rnd.integer<std::uint32_t>();
        m.trueRangeM = rnd.finiteFloat();
        m.panRad = rnd.finiteFloat();
        m.tiltRad = rnd.finiteFloat();
        m.readings = rnd.integer<std::uint16_t>();
        const reloki_cell_marker c{m.cellIndex, m.trueRangeM, m.panRad, m.tiltRad, m.readings};
        checkAgainstStation(reloki_encode_cell_marker, c, m, rnd.integer<std::uint16_t>(), rnd.u64());
    }
}

TEST(FirmwareEncoder, RefusesCountsOverTheirBoundsAndUndefinedCodes)
{
    std::uint8_t buffer[RELOKI_MAX_FRAME_BYTES];
    const reloki_frame_out out{buffer, sizeof buffer, 0, 0};

    std::vector<reloki_cir_tap> taps(64);
    reloki_cir_reply cir{1, 2, 3, 64, {taps.data(), taps.data(), taps.data(), taps.data()}};
    EXPECT_EQ(reloki_encode_cir_reply(&out, &cir), 0u);
    cir.count = 0;
    EXPECT_EQ(reloki_encode_cir_reply(&out, &cir), 0u);
    cir.count = 63;
    EXPECT_EQ(reloki_encode_cir_reply(&out, &cir), 7u + 16u * 63u + 20u);

    std::vector<std::uint8_t> data(961);
    reloki_app_message app{1, 2, 9, data.data(), 961};
    EXPECT_EQ(reloki_encode_app_message(&out, &app), 0u);
    app.length = 960;
    EXPECT_EQ(reloki_encode_app_message(&out, &app), 7u + 960u + 20u);

    const reloki_log_line log{4, reloki_text_of("x")};
    EXPECT_EQ(reloki_encode_log_line(&out, &log), 0u);
    const reloki_ack ack{0x12, 7, 8, reloki_text_of("")};
    EXPECT_EQ(reloki_encode_ack(&out, &ack), 0u);
    reloki_rpp_report rpp{};
    rpp.board_status = 4;
    EXPECT_EQ(reloki_encode_rpp_report(&out, &rpp), 0u);
    reloki_board_info info{};
    info.array_kind = 3;
    EXPECT_EQ(reloki_encode_board_info(&out, &info), 0u);
    reloki_param_value value{};
    value.value.tag = 3;
    EXPECT_EQ(reloki_encode_param_value(&out, &value), 0u);
}

TEST(FirmwareEncoder, CutsAStringOnACharacterBoundaryWithin255Bytes)
{
    // Two ASCII bytes and 84 three-byte characters are 254 bytes; the 85th
    // character would pass 255.
    std::string euros = "ab";
    for (int n = 0; n < 100; ++n)
        euros += "\xE2\x82\xAC";
    std::uint8_t buffer[RELOKI_MAX_FRAME_BYTES];
    const reloki_frame_out out{buffer, sizeof buffer, 0, 0};
    const reloki_log_line log{RELOKI_LOG_INFO, firmwareText(euros)};
    ASSERT_EQ(reloki_encode_log_line(&out, &log), 16u + 2u + 254u + 4u);
    EXPECT_EQ(buffer[17], 254);

    const std::string invalid = "a\xFF"
                                "b";
    const reloki_log_line bad{RELOKI_LOG_INFO, firmwareText(invalid)};
    ASSERT_EQ(reloki_encode_log_line(&out, &bad), 16u + 2u + 5u + 4u);
    EXPECT_EQ(std::string(reinterpret_cast<const char *>(buffer + 18), 5), "a\xEF\xBF\xBD"
                                                                           "b");
}

TEST(FirmwareEncoder, MatchesTheCrcCheckValue)
{
    const char *check = "123456789";
    EXPECT_EQ(reloki_crc32(reinterpret_cast<const std::uint8_t *>(check), 9, 0), 0xCBF43926u);
    // In two pieces, continued.
    const std::uint32_t first = reloki_crc32(reinterpret_cast<const std::uint8_t *>(check), 4, 0);
    EXPECT_EQ(reloki_crc32(reinterpret_cast<const std::uint8_t *>(check) + 4, 5, first), 0xCBF43926u);
}
