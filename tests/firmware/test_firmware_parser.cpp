// The firmware library's request parser (firmware/src/reloki_parser.c)
// against the station: every host request the station encodes, in random
// chunkings with garbage, corrupted copies, board frames, unknown types and
// malformed payloads between them, is delivered field for field, and the
// counters match what the station's own FrameDecoder counts on the stream.
#include "FirmwareTestSupport.h"

#include "ByteIo.h"
#include "Frame.h"
#include "FrameDecoder.h"
#include "Messages.h"

#include "reloki_parser.h"

#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <vector>

using namespace reloki::proto;
using reloki::firmware_test::RandomValues;

namespace {

struct ExpectedRequest {
    std::uint8_t problem = RELOKI_REQUEST_OK;
    std::uint8_t type = 0;
    std::uint16_t seq = 0;
    std::uint64_t timeUs = 0;
    std::string name;
    ParamWireValue value = std::int32_t{0};
    std::uint8_t tapsBefore = 0;
    std::uint8_t tapsAfter = 0;
};

struct Stream {
    std::vector<std::uint8_t> bytes;
    std::vector<ExpectedRequest> requests; // every frame with a good CRC, in order
    std::uint32_t unknownTypes = 0;
    std::uint32_t boardTypes = 0;
    std::uint32_t malformed = 0;
    std::uint32_t valid = 0;

    void expect(std::uint8_t problem, std::uint8_t type, std::uint16_t seq, std::uint64_t timeUs)
    {
        ExpectedRequest e;
        e.problem = problem;
        e.type = type;
        e.seq = seq;
        e.timeUs = timeUs;
        requests.push_back(e);
    }
};

ParamWireValue randomValue(RandomValues &rnd)
{
    switch (rnd.below(3)) {
    case 0:
        return rnd.integer<std::int32_t>();
    case 1:
        return rnd.finiteDouble();
    default:
        return rnd.chance(2);
    }
}

// A host request as the station sends it, and what the board must see.
std::pair<Message, ExpectedRequest> randomRequest(RandomValues &rnd)
{
    ExpectedRequest e;
    Message m;
    switch (rnd.below(8)) {
    case 0:
        m = BoardInfoRequest{};
        break;
    case 1:
        m = ParamListRequest{};
        break;
    case 2: {
        ParamGet get{rnd.text(300)};
        e.name = wireUtf8(get.name);
        m = get;
        break;
    }
    case 3: {
        ParamSet set{rnd.text(300), randomValue(rnd)};
        e.name = wireUtf8(set.name);
        e.value = set.value;
        m = set;
        break;
    }
    case 4:
        m = ParamSave{};
        break;
    case 5:
        m = ParamReset{};
        break;
    case 6:
        m = Reboot{};
        break;
    default: {
        CirRequest cir{rnd.integer<std::uint8_t>(), rnd.integer<std::uint8_t>()};
        e.tapsBefore = cir.tapsBefore;
        e.tapsAfter = cir.tapsAfter;
        m = cir;
        break;
    }
    }
    e.type = static_cast<std::uint8_t>(messageType(m));
    return {m, e};
}

void append(std::vector<std::uint8_t> &to, const std::vector<std::uint8_t> &bytes)
{
    to.insert(to.end(), bytes.begin(), bytes.end());
}

// A payload that passes the CRC but does not decode as its request.
std::pair<std::uint8_t, std::vector<std::uint8_t>> malformedRequest(RandomValues &rnd)
{
    switch (rnd.below(5)) {
    case 0:
        return {0x12, {4, 'a', 'b', 'c', 'd', 3, 0, 0, 0, 0}}; // value tag 3
    case 1:
        return {0x12, {1, 'x', 2, 2}}; // boolean 2
    case 2:
        return {0x11, {10, 'a', 'b'}}; // name past the payload
    case 3:
        return {0x20, {5}}; // one byte of two
    default:
        return {0x12, {1, 'x', 1, 0, 0, 0}}; // f64 cut short
    }
}

Stream randomStream(RandomValues &rnd, int items)
{
    Stream s;
    for (int n = 0; n < items; ++n) {
        const std::uint16_t seq = rnd.integer<std::uint16_t>();
        const std::uint64_t timeUs = rnd.u64();
        switch (rnd.below(10)) {
        case 0: { // garbage, sync bytes included now and then
            const int length = rnd.below(80);
            for (int b = 0; b < length; ++b)
                s.bytes.push_back(rnd.chance(8) ? kSync0 : rnd.integer<std::uint8_t>());
            break;
        }
        case 1: { // a corrupted request: one to three bits flipped
            std::vector<std::uint8_t> frame = encodeFrame(randomRequest(rnd).first, seq, timeUs);
            // Distinct bits, so that no flip undoes another: CRC-32 catches
            // every error of up to three bits at these lengths.
            const std::size_t flips = static_cast<std::size_t>(1 + rnd.below(3));
            std::set<std::size_t> bits;
            while (bits.size() < flips)
                bits.insert(static_cast<std::size_t>(rnd.below(static_cast<int>(frame.size() * 8))));
            for (const std::size_t bit : bits)
                frame[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
            append(s.bytes, frame);
            break;
        }
        case 2: { // a board's frame or an unknown type: valid, but no request
            Health health;
            health.uptimeS = 5;
            if (rnd.chance(2)) {
                append(s.bytes, encodeFrame(health, seq, timeUs));
                s.expect(RELOKI_REQUEST_BOARD_TYPE, 0x04, seq, timeUs);
                ++s.boardTypes;
            } else {
                encodeRawFrame(0x7E, std::vector<std::uint8_t>(static_cast<std::size_t>(rnd.below(40)), 1), seq, timeUs,
                               s.bytes);
                s.expect(RELOKI_REQUEST_UNKNOWN_TYPE, 0x7E, seq, timeUs);
                ++s.unknownTypes;
            }
            break;
        }
        case 3: {
            const auto [type, payload] = malformedRequest(rnd);
            encodeRawFrame(type, payload, seq, timeUs, s.bytes);
            s.expect(RELOKI_REQUEST_MALFORMED, type, seq, timeUs);
            ++s.malformed;
            break;
        }
        case 4: { // a header announcing more than 1024 bytes
            const std::uint8_t header[] = {kSync0, kSync1, 0x01, 0x04, 0x11, 0, 0, 0};
            s.bytes.insert(s.bytes.end(), std::begin(header), std::end(header));
            break;
        }
        case 5: { // a param_get whose name is raw bytes, invalid UTF-8 too
            ExpectedRequest e;
            e.type = 0x11;
            e.name = rnd.text(255).substr(0, 255);
            std::vector<std::uint8_t> payload{static_cast<std::uint8_t>(e.name.size())};
            payload.insert(payload.end(), e.name.begin(), e.name.end());
            payload.push_back(0x99); // a field a newer minor version appended
            encodeRawFrame(0x11, payload, seq, timeUs, s.bytes);
            e.seq = seq;
            e.timeUs = timeUs;
            s.requests.push_back(e);
            ++s.valid;
            break;
        }
        default: {
            auto [message, expected] = randomRequest(rnd);
            append(s.bytes, encodeFrame(message, seq, timeUs));
            expected.seq = seq;
            expected.timeUs = timeUs;
            s.requests.push_back(expected);
            ++s.valid;
            break;
        }
        }
    }
    // Enough bytes after the last frame that a corrupted length cannot keep
    // a frame waiting at the end.
    s.bytes.insert(s.bytes.end(), RELOKI_MAX_FRAME_BYTES, 0x00);
    return s;
}

void expectSameRequest(const reloki_request &got, const ExpectedRequest &want, std::size_t index)
{
    SCOPED_TRACE("request " + std::to_string(index));
    EXPECT_EQ(got.problem, want.problem);
    EXPECT_EQ(got.type, want.type);
    EXPECT_EQ(got.seq, want.seq);
    EXPECT_EQ(got.time_us, want.timeUs);
    EXPECT_EQ(std::string(got.name, got.name_length), want.name);
    EXPECT_EQ(got.name[got.name_length], '\0');
    if (want.type == static_cast<std::uint8_t>(MessageType::ParamSet)) {
        ASSERT_EQ(got.value.tag, want.value.index());
        if (const auto *i = std::get_if<std::int32_t>(&want.value))
            EXPECT_EQ(got.value.as.i32, *i);
        else if (const auto *d = std::get_if<double>(&want.value))
            EXPECT_EQ(std::memcmp(&got.value.as.f64, d, 8), 0);
        else
            EXPECT_EQ(got.value.as.boolean, std::get<bool>(want.value) ? 1 : 0);
    }
    EXPECT_EQ(got.taps_before, want.tapsBefore);
    EXPECT_EQ(got.taps_after, want.tapsAfter);
}

// The station's decoder on the same bytes: the framing counters must agree.
void expectStationCounters(const reloki_parser_counters &got, const Stream &stream)
{
    FrameDecoder station;
    station.feed(stream.bytes, [](DecodedFrame &&) {});
    const LinkCounters &want = station.counters();
    EXPECT_EQ(got.bytes, want.bytes);
    EXPECT_EQ(got.crc_errors, want.crcErrors);
    EXPECT_EQ(got.resyncs, want.resyncs);
    EXPECT_EQ(got.dropped_bytes, want.droppedBytes);
    EXPECT_EQ(got.oversize_headers, want.oversizeFrames);
    EXPECT_EQ(got.malformed, want.malformed);
    EXPECT_EQ(got.unknown_types, want.unknownTypes);
    EXPECT_EQ(got.requests, stream.valid);
    EXPECT_EQ(got.unknown_types, stream.unknownTypes);
    EXPECT_EQ(got.board_types, stream.boardTypes);
    EXPECT_EQ(got.malformed, stream.malformed);
}

struct Collected {
    std::vector<reloki_request> requests;
};

void collect(const reloki_request *request, void *context)
{
    static_cast<Collected *>(context)->requests.push_back(*request);
}

} // namespace

TEST(FirmwareParser, DeliversEveryStationRequestInAnyChunking)
{
    RandomValues rnd(21);
    for (int trial = 0; trial < 40; ++trial) {
        SCOPED_TRACE("trial " + std::to_string(trial));
        const Stream stream = randomStream(rnd, 60);
        // Byte by byte, then chunks up to a few frames.
        const int maxChunk = trial == 0 ? 1 : trial == 1 ? static_cast<int>(stream.bytes.size()) : 1 + rnd.below(3000);
        auto parser = std::make_unique<reloki_parser>();
        reloki_parser_init(parser.get());
        Collected got;
        std::size_t pos = 0;
        while (pos < stream.bytes.size()) {
            const std::size_t chunk =
                std::min(stream.bytes.size() - pos, static_cast<std::size_t>(1 + rnd.below(maxChunk)));
            reloki_parser_feed(parser.get(), stream.bytes.data() + pos, chunk, collect, &got);
            pos += chunk;
        }
        ASSERT_EQ(got.requests.size(), stream.requests.size());
        for (std::size_t n = 0; n < got.requests.size(); ++n)
            expectSameRequest(got.requests[n], stream.requests[n], n);
        expectStationCounters(parser->counters, stream);
    }
}

TEST(FirmwareParser, PollApiDeliversTheSameAsTheCallback)
{
    RandomValues rnd(22);
    for (int trial = 0; trial < 20; ++trial) {
        const Stream stream = randomStream(rnd, 60);
        auto parser = std::make_unique<reloki_parser>();
        reloki_parser_init(parser.get());
        std::vector<reloki_request> got;
        std::size_t pos = 0;
        reloki_request request;
        while (pos < stream.bytes.size()) {
            // As a main loop draining a receive ring: push what fits, poll until dry.
            const std::size_t offered =
                std::min(stream.bytes.size() - pos, static_cast<std::size_t>(1 + rnd.below(4096)));
            const std::size_t taken = reloki_parser_push(parser.get(), stream.bytes.data() + pos, offered);
            ASSERT_GT(taken, 0u);
            pos += taken;
            while (reloki_parser_poll(parser.get(), &request))
                got.push_back(request);
        }
        ASSERT_EQ(got.size(), stream.requests.size());
        for (std::size_t n = 0; n < got.size(); ++n)
            expectSameRequest(got[n], stream.requests[n], n);
        expectStationCounters(parser->counters, stream);
    }
}

TEST(FirmwareParser, ParsesTheDocumentedParamSetExample)
{
    const std::vector<std::uint8_t> frame = encodeFrame(ParamSet{"pdoa.threshold_deg", 150.0}, 3, 0);
    reloki_parser parser;
    reloki_parser_init(&parser);
    reloki_request request;
    ASSERT_EQ(reloki_parser_push(&parser, frame.data(), frame.size()), frame.size());
    ASSERT_EQ(reloki_parser_poll(&parser, &request), 1);
    EXPECT_EQ(request.type, RELOKI_MSG_PARAM_SET);
    EXPECT_EQ(request.seq, 3);
    EXPECT_STREQ(request.name, "pdoa.threshold_deg");
    EXPECT_EQ(request.value.tag, RELOKI_VALUE_F64);
    EXPECT_EQ(request.value.as.f64, 150.0);
    EXPECT_EQ(reloki_parser_poll(&parser, &request), 0);
}

TEST(FirmwareParser, HoldsLessThanOneFrameAndNeverRefusesAByteAfterPoll)
{
    RandomValues rnd(23);
    const Stream stream = randomStream(rnd, 200);
    auto parser = std::make_unique<reloki_parser>();
    reloki_parser_init(parser.get());
    reloki_request request;
    for (const std::uint8_t byte : stream.bytes) {
        ASSERT_EQ(reloki_parser_push(parser.get(), &byte, 1), 1u);
        while (reloki_parser_poll(parser.get(), &request)) {
        }
        ASSERT_LT(parser->end - parser->start, RELOKI_MAX_FRAME_BYTES);
    }
    EXPECT_EQ(parser->counters.requests, stream.valid);
}

TEST(FirmwareParser, AnswersEveryFrameItCannotActOnAsTheSimulatedBoardDoes)
{
    struct Case {
        std::uint8_t type;
        std::vector<std::uint8_t> payload;
        std::uint8_t problem;
        std::string detail; // the simulated board's words (device/sim/SimulatedBoard.cpp)
    };
    std::vector<Case> cases{
        {0x7E, {}, RELOKI_REQUEST_UNKNOWN_TYPE, "unknown message type 0x7e"},
        {0xFF, {1, 2}, RELOKI_REQUEST_UNKNOWN_TYPE, "unknown message type 0xff"},
        {0x11, {10, 'a'}, RELOKI_REQUEST_MALFORMED, "malformed param_get payload (0x11)"},
        {0x12, {1, 'x', 3}, RELOKI_REQUEST_MALFORMED, "malformed param_set payload (0x12)"},
        {0x20, {}, RELOKI_REQUEST_MALFORMED, "malformed cir_request payload (0x20)"},
    };
    for (const Message &board : {Message{Health{}}, Message{Ack{}}, Message{CellMarker{}}, Message{LogLine{}}}) {
        std::vector<std::uint8_t> payload;
        encodePayload(board, payload);
        const std::uint8_t type = static_cast<std::uint8_t>(messageType(board));
        cases.push_back({type, payload, RELOKI_REQUEST_BOARD_TYPE,
                         "the board does not accept " + std::string(messageTypeName(type)) + " from the host"});
    }
    std::uint16_t seq = 40;
    for (const Case &c : cases) {
        SCOPED_TRACE(c.detail);
        std::vector<std::uint8_t> frame;
        encodeRawFrame(c.type, c.payload, ++seq, 7, frame);
        reloki_parser parser;
        reloki_parser_init(&parser);
        reloki_request request;
        reloki_parser_push(&parser, frame.data(), frame.size());
        ASSERT_EQ(reloki_parser_poll(&parser, &request), 1);
        EXPECT_EQ(request.problem, c.problem);

        std::uint8_t answer[RELOKI_MAX_FRAME_BYTES];
        const reloki_frame_out out{answer, sizeof answer, 9, 1000};
        const std::size_t size = reloki_encode_bad_request(&out, &request);
        ASSERT_GT(size, 0u);
        FrameDecoder station;
        std::vector<DecodedFrame> frames;
        station.feed(std::span(answer, size), [&](DecodedFrame &&f) { frames.push_back(std::move(f)); });
        ASSERT_EQ(frames.size(), 1u);
        EXPECT_EQ(frames[0].message, Message(Ack{c.type, seq, AckCode::BadRequest, c.detail}));
    }
    reloki_request fine{};
    std::uint8_t answer[64];
    const reloki_frame_out out{answer, sizeof answer, 0, 0};
    EXPECT_EQ(reloki_encode_bad_request(&out, &fine), 0u) << "a valid request is no bad request";
}

TEST(FirmwareParser, NamesEveryTypeAsTheStationDoes)
{
    for (int type = 0; type < 256; ++type)
        EXPECT_EQ(std::string(reloki_message_type_name(static_cast<std::uint8_t>(type))),
                  messageTypeName(static_cast<std::uint8_t>(type)));
}
