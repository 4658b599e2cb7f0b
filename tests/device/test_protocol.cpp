#include "ByteIo.h"
#include "Conformance.h"
#include "Crc32.h"
#include "EstimateCsv.h"
#include "Frame.h"
#include "FrameDecoder.h"
#include "Messages.h"
#include "ParameterSchema.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>

using namespace reloki::proto;

namespace {

// One of every message, with every field away from its default.
std::vector<Message> sampleMessages()
{
    BoardInfo info;
    info.boardId = 3;
    info.usbSerial = "RLK-000123";
    info.firmwareVersion = {1, 4, 2};
    info.arrayKind = ArrayKindCode::Rta;
    info.antennaPositionsMm = {
        {{12.67f, 0.0f, -4.48f}, {-6.33f, 10.97f, -4.48f}, {-6.33f, -10.97f, -4.48f}, {0.0f, 0.0f, 13.43f}}};
    info.channel = 5;

    RppReport rpp;
    rpp.sourceId = 1;
    rpp.rppSeq = 4711;
    rpp.twrOk = true;
    rpp.rangeM = 2.345f;
    for (int n = 0; n < 4; ++n)
        rpp.antennas[static_cast<std::size_t>(n)] = {static_cast<std::int16_t>(1200 + n),
                                                     static_cast<std::int16_t>(-800 - n),
                                                     0.25f * static_cast<float>(n),
                                                     static_cast<std::uint16_t>(47000 + n),
                                                     -81.5f,
                                                     -79.25f};
    rpp.boardStatus = BoardBearingStatus::Ok;
    rpp.boardMask = 0x3F;
    rpp.boardAzimuthRad = 0.5f;
    rpp.boardElevationRad = -0.25f;

    AppMessage app{2, 17, 2, std::vector<std::uint8_t>(150, 0x42)};
    Health health{3600, 72000, 12, 30, 44, 5, 800, 3};
    LogLine log{Severity::Warning, "TWR timeout from 2"};
    ParamValue value{7, 42, "pdoa.threshold_deg", 165.0};
    Ack ack{static_cast<std::uint8_t>(MessageType::ParamSet), 99, AckCode::OutOfRange,
            "pdoa.threshold_deg: 200 outside 90..180"};
    CirReply cir;
    cir.sourceId = 2;
    cir.rppSeq = 8;
    cir.firstTapIndex = 740;
    for (auto &antenna : cir.taps)
        antenna = {{10, -20}, {300, 400}, {-5, 6}};
    return {info,
            rpp,
            app,
            health,
            log,
            BoardInfoRequest{},
            ParamListRequest{},
            ParamGet{"pdoa.bias_21_deg"},
            ParamSet{"radio.channel", std::int32_t{9}},
            value,
            ParamValue{0, 42, "report.raw_iq", true},
            ParamSave{},
            ParamReset{},
            Reboot{},
            ack,
            CirRequest{4, 12},
            cir,
            CellMarker{123, 3.5f, 0.2618f, -0.5236f, 50}};
}

std::vector<std::uint8_t> streamOf(const std::vector<Message> &messages, std::uint16_t firstSeq = 0)
{
    std::vector<std::uint8_t> bytes;
    std::uint16_t seq = firstSeq;
    std::uint64_t time = 1000;
    for (const Message &m : messages)
        encodeFrame(m, seq++, time += 46000, bytes);
    return bytes;
}

std::vector<DecodedFrame> decodeAll(FrameDecoder &decoder, std::span<const std::uint8_t> bytes, std::size_t chunk)
{
    std::vector<DecodedFrame> frames;
    for (std::size_t pos = 0; pos < bytes.size(); pos += chunk)
        decoder.feed(bytes.subspan(pos, std::min(chunk, bytes.size() - pos)),
                     [&](DecodedFrame &&f) { frames.push_back(std::move(f)); });
    return frames;
}

} // namespace

TEST(Crc32, MatchesTheStandardCheckValue)
{
    const std::string check = "123456789";
    EXPECT_EQ(crc32(std::span(reinterpret_cast<const std::uint8_t *>(check.data()), check.size())), 0xCBF43926u);
    EXPECT_EQ(crc32({}), 0u);
    // Every length through the 4-byte fast path and the tail.
    std::vector<std::uint8_t> data(37);
    for (std::size_t i = 0; i < data.size(); ++i)
        data[i] = static_cast<std::uint8_t>(i * 7 + 1);
    for (std::size_t n = 0; n <= data.size(); ++n) {
        std::uint32_t slow = 0xFFFFFFFFu;
        for (std::size_t i = 0; i < n; ++i) {
            slow ^= data[i];
            for (int k = 0; k < 8; ++k)
                slow = (slow & 1u) ? 0xEDB88320u ^ (slow >> 1) : slow >> 1;
        }
        EXPECT_EQ(crc32(std::span(data).first(n)), ~slow) << n;
    }
}

TEST(Protocol, EveryMessageRoundTrips)
{
    const auto messages = sampleMessages();
    ASSERT_EQ(messages.size(), std::variant_size_v<Message> + 1); // ParamValue twice
    for (const Message &message : messages) {
        const std::vector<std::uint8_t> frame = encodeFrame(message, 513, 0x0102030405060708ull);
        ASSERT_LE(frame.size(), kMaxFrameBytes);
        FrameDecoder decoder;
        const auto frames = decodeAll(decoder, frame, frame.size());
        ASSERT_EQ(frames.size(), 1u) << messageTypeName(static_cast<std::uint8_t>(messageType(message)));
        EXPECT_EQ(frames[0].message, message);
        EXPECT_EQ(frames[0].seq, 513);
        EXPECT_EQ(frames[0].deviceTimeUs, 0x0102030405060708ull);
        EXPECT_EQ(frames[0].type, static_cast<std::uint8_t>(messageType(message)));
        EXPECT_EQ(decoder.counters().frames, 1u);
        EXPECT_EQ(decoder.bufferedBytes(), 0u);
    }
}

TEST(Protocol, HeaderIsLittleEndianAsDocumented)
{
    const auto frame = encodeFrame(ParamGet{"ab"}, 0x1234, 0x1122334455667788ull);
    ASSERT_EQ(frame.size(), kHeaderBytes + 3 + kCrcBytes);
    const std::vector<std::uint8_t> header(frame.begin(), frame.begin() + kHeaderBytes);
    EXPECT_EQ(header, (std::vector<std::uint8_t>{0xA5, 0x5A, 0x03, 0x00, 0x11, 0x00, 0x34, 0x12, 0x88, 0x77, 0x66, 0x55,
                                                 0x44, 0x33, 0x22, 0x11}));
    EXPECT_EQ(frame[16], 2);
    EXPECT_EQ(frame[17], 'a');
}

TEST(FrameDecoder, SameFramesWhateverTheChunking)
{
    const auto bytes = streamOf(sampleMessages());
    FrameDecoder whole;
    const auto expected = decodeAll(whole, bytes, bytes.size());
    ASSERT_EQ(expected.size(), sampleMessages().size());
    for (std::size_t chunk : {1u, 2u, 3u, 7u, 16u, 17u, 100u, 1043u}) {
        FrameDecoder decoder;
        const auto frames = decodeAll(decoder, bytes, chunk);
        ASSERT_EQ(frames.size(), expected.size()) << chunk;
        for (std::size_t i = 0; i < frames.size(); ++i) {
            EXPECT_EQ(frames[i].message, expected[i].message);
            EXPECT_EQ(frames[i].seq, expected[i].seq);
        }
        EXPECT_EQ(decoder.counters().bytes, bytes.size());
        EXPECT_EQ(decoder.counters().resyncs, 0u);
        EXPECT_LT(decoder.bufferedBytes(), kMaxFrameBytes);
    }
}

TEST(FrameDecoder, ResynchronisesAfterGarbageAndDeliversEveryValidFrame)
{
    const auto messages = sampleMessages();
    std::mt19937 rng(5);
    std::vector<std::uint8_t> bytes;
    std::uint16_t seq = 0;
    int garbageRuns = 0;
    for (int round = 0; round < 20; ++round) {
        for (const Message &m : messages) {
            if (rng() % 3 == 0) {
                // Garbage, sometimes with fake sync bytes and plausible lengths.
                const std::size_t n = 1 + rng() % 300;
                for (std::size_t i = 0; i < n; ++i)
                    bytes.push_back(static_cast<std::uint8_t>(rng()));
                if (rng() % 2)
                    bytes.insert(bytes.end(), {kSync0, kSync1, 0x10, 0x00});
                ++garbageRuns;
            }
            encodeFrame(m, seq, 1000u + seq, bytes);
            ++seq;
        }
    }
    for (std::size_t chunk : {std::size_t{1}, std::size_t{64}, bytes.size()}) {
        FrameDecoder decoder;
        const auto frames = decodeAll(decoder, bytes, chunk);
        ASSERT_EQ(frames.size(), 20 * messages.size()) << chunk;
        for (std::size_t i = 0; i < frames.size(); ++i)
            EXPECT_EQ(frames[i].message, messages[i % messages.size()]);
        EXPECT_GE(decoder.counters().resyncs, 1u);
        EXPECT_LE(decoder.counters().resyncs, static_cast<std::uint64_t>(garbageRuns));
        EXPECT_EQ(decoder.counters().seqGaps, 0u);
        EXPECT_GT(decoder.counters().droppedBytes, 0u);
    }
}

TEST(FrameDecoder, BitFlipsCostOnlyTheFramesTheyHit)
{
    std::vector<Message> messages;
    for (int i = 0; i < 2000; ++i)
        messages.push_back(sampleMessages()[1]); // RPP reports
    auto bytes = streamOf(messages);
    // Flip one bit in every 10th frame's payload.
    const std::size_t frameSize = bytes.size() / messages.size();
    std::size_t flipped = 0;
    for (std::size_t f = 5; f < messages.size(); f += 10) {
        bytes[f * frameSize + kHeaderBytes + 5] ^= 0x10;
        ++flipped;
    }
    FrameDecoder decoder;
    const auto frames = decodeAll(decoder, bytes, 4096);
    EXPECT_EQ(frames.size(), messages.size() - flipped);
    EXPECT_EQ(decoder.counters().crcErrors, flipped);
    EXPECT_EQ(decoder.counters().seqGaps, flipped); // each lost frame is one missing sequence number
    EXPECT_EQ(decoder.counters().reboots, 0u);
}

TEST(FrameDecoder, OversizeHeadersAndUnknownTypesAreCountedAndSkipped)
{
    std::vector<std::uint8_t> bytes(40, 0);
    bytes[0] = kSync0;
    bytes[1] = kSync1;
    bytes[2] = 0xFF; // length 32767 > max
    bytes[3] = 0x7F;
    const std::vector<std::uint8_t> payload{1, 2, 3};
    encodeRawFrame(0xEE, payload, 0, 10, bytes); // unknown type
    encodeRawFrame(0x02, payload, 1, 20, bytes); // RPP report too short: malformed
    encodeFrame(LogLine{Severity::Info, "hello"}, 2, 30, bytes);
    FrameDecoder decoder;
    const auto frames = decodeAll(decoder, bytes, bytes.size());
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(std::get<LogLine>(frames[0].message).text, "hello");
    EXPECT_EQ(decoder.counters().oversizeFrames, 1u);
    EXPECT_EQ(decoder.counters().unknownTypes, 1u);
    EXPECT_EQ(decoder.counters().malformed, 1u);
    EXPECT_EQ(decoder.counters().seqGaps, 0u);
    EXPECT_EQ(decoder.counters().framesByType[static_cast<std::size_t>(MessageType::LogLine)], 1u);
}

TEST(FrameDecoder, CountsSequenceGapsAndReboots)
{
    std::vector<std::uint8_t> bytes;
    const LogLine line{Severity::Info, "x"};
    encodeFrame(line, 10, 100, bytes);
    encodeFrame(line, 11, 200, bytes);
    encodeFrame(line, 15, 300, bytes); // 3 missing
    encodeFrame(line, 0, 50, bytes);   // reboot: time and sequence back
    encodeFrame(line, 1, 60, bytes);
    encodeFrame(line, 2, 40, bytes);     // reboot: time back
    encodeFrame(line, 65535, 70, bytes); // sequence back (diff > 32768): reboot
    encodeFrame(line, 0, 80, bytes);     // wrap-around is not a gap
    FrameDecoder decoder;
    const auto frames = decodeAll(decoder, bytes, 3);
    ASSERT_EQ(frames.size(), 8u);
    EXPECT_EQ(frames[2].missedBefore, 3u);
    EXPECT_TRUE(frames[3].newSegment);
    EXPECT_TRUE(frames[5].newSegment);
    EXPECT_TRUE(frames[6].newSegment);
    EXPECT_FALSE(frames[7].newSegment);
    EXPECT_EQ(frames[7].missedBefore, 0u);
    EXPECT_EQ(decoder.counters().seqGaps, 3u);
    EXPECT_EQ(decoder.counters().reboots, 3u);
}

TEST(FrameDecoder, MalformedPayloadBoundsAreRefused)
{
    // A CIR reply announcing more taps than it carries, an app message
    // longer than its payload, bad enum values.
    const std::vector<std::vector<std::uint8_t>> payloads{
        {2, 0, 8, 0, 0xE4, 0x02, 60}, // cir_reply: 60 taps announced, none present
        {2, 0, 17, 0, 1, 0xFF, 0x0F}, // app_message: 4095 bytes announced
    };
    std::vector<std::uint8_t> bytes;
    encodeRawFrame(static_cast<std::uint8_t>(MessageType::CirReply), payloads[0], 0, 1, bytes);
    encodeRawFrame(static_cast<std::uint8_t>(MessageType::AppMessage), payloads[1], 1, 2, bytes);
    encodeRawFrame(static_cast<std::uint8_t>(MessageType::LogLine), std::vector<std::uint8_t>{9, 0}, 2, 3, bytes);
    FrameDecoder decoder;
    EXPECT_TRUE(decodeAll(decoder, bytes, 5).empty());
    EXPECT_EQ(decoder.counters().malformed, 3u);
}

TEST(Protocol, StringsCrossTheWireAsUtf8CutOnACharacterBoundary)
{
    std::string euros;
    for (int i = 0; i < 86; ++i)
        euros += "\xE2\x82\xAC"; // 258 bytes
    const std::string cut = wireUtf8(euros);
    EXPECT_EQ(cut.size(), 255u) << "85 whole signs";
    EXPECT_EQ(cut, euros.substr(0, 255));
    EXPECT_EQ(wireUtf8("a" + euros).size(), 253u) << "a and 84 signs: the 85th would not fit";
    EXPECT_EQ(wireUtf8("ok \xFF\xC0\xAF end"), "ok \xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD end");
    EXPECT_EQ(wireUtf8("\xED\xA0\x80"), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD") << "a surrogate is not UTF-8";
    EXPECT_EQ(wireUtf8("\xF0\x9F\x93\xA1 antenna"), "\xF0\x9F\x93\xA1 antenna");

    // What the encoder puts on the wire decodes to the cut, valid text.
    std::vector<std::uint8_t> payload;
    encodePayload(LogLine{Severity::Info, "\xFF" + euros}, payload);
    const std::optional<Message> decoded = decodePayload(static_cast<std::uint8_t>(MessageType::LogLine), payload);
    ASSERT_TRUE(decoded);
    EXPECT_EQ(std::get<LogLine>(*decoded).text, wireUtf8("\xFF" + euros));
}

TEST(Protocol, VersionText)
{
    EXPECT_EQ(protocolVersionText(kProtocolVersion), "1.0");
    EXPECT_EQ(protocolVersionText(0x0203), "2.3");
    EXPECT_EQ(protocolMajor(0x0203), 2);
}

// docs/protocol.md carries a worked hex example of every message; each must
// decode to a valid frame of the type it is labelled with.
TEST(Protocol, DocumentedHexExamplesDecode)
{
    std::ifstream file(RELOKI_DOCS_DIR "/protocol.md");
    ASSERT_TRUE(file) << "docs/protocol.md";
    std::stringstream text;
    text << file.rdbuf();
    const std::string doc = text.str();
    const std::regex block("```hex ([a-z_]+)\\n([0-9a-fA-F \\n]+)```");
    std::set<std::string> seen;
    for (auto it = std::sregex_iterator(doc.begin(), doc.end(), block); it != std::sregex_iterator(); ++it) {
        const std::string name = (*it)[1];
        std::vector<std::uint8_t> bytes;
        std::istringstream hex((*it)[2]);
        for (std::string byte; hex >> byte;)
            bytes.push_back(static_cast<std::uint8_t>(std::stoul(byte, nullptr, 16)));
        FrameDecoder decoder;
        const auto frames = decodeAll(decoder, bytes, bytes.size());
        ASSERT_EQ(frames.size(), 1u) << name;
        EXPECT_EQ(messageTypeName(frames[0].type), name);
        seen.insert(name);
    }
    for (std::uint8_t type = 0; type < 255; ++type) {
        if (isKnownMessageType(type)) {
            EXPECT_TRUE(seen.count(std::string{messageTypeName(type)})) << "no example of " << messageTypeName(type);
        }
    }
}

namespace {

std::string protocolPage()
{
    std::ifstream file(RELOKI_DOCS_DIR "/protocol.md");
    std::stringstream text;
    text << file.rdbuf();
    return text.str();
}

// The bytes a field table's type column stands for: "u16", "f32, f32",
// "4 × 3 × f32", "4 × 18 bytes", "str" (the byte count of an empty
// string) and "`length` bytes" (none, in an empty message).
std::size_t sizeOfType(std::string type)
{
    type.erase(std::remove(type.begin(), type.end(), '`'), type.end());
    if (const std::size_t comma = type.find(", "); comma != std::string::npos)
        return sizeOfType(type.substr(0, comma)) + sizeOfType(type.substr(comma + 2));
    if (const std::size_t times = type.find(" × "); times != std::string::npos)
        return std::stoul(type.substr(0, times)) * sizeOfType(type.substr(times + 4));
    static const std::map<std::string, std::size_t> sizes{{"u8", 1},  {"u16", 2}, {"u32", 4},
                                                          {"i16", 2}, {"i32", 4}, {"f32", 4},
                                                          {"f64", 8}, {"str", 1}, {"length bytes", 0}};
    if (const auto known = sizes.find(type); known != sizes.end())
        return known->second;
    if (type.ends_with(" bytes"))
        return std::stoul(type);
    ADD_FAILURE() << "a type the page does not define: '" << type << "'";
    return 0;
}

// The sizes of the field tables under `heading`, one sum per table, up to
// the next heading.
std::vector<std::size_t> tableSizesUnder(const std::string &page, const std::string &heading)
{
    const std::size_t start = page.find(heading);
    EXPECT_NE(start, std::string::npos) << heading;
    const std::size_t end = page.find("\n#", start + heading.size());
    std::istringstream section(page.substr(start, end - start));
    std::vector<std::size_t> sums;
    bool inTable = false;
    for (std::string line; std::getline(section, line);) {
        if (!line.starts_with("| ")) {
            inTable = false;
            continue;
        }
        if (line.starts_with("| field ") || line.starts_with("| ---")) {
            if (!inTable)
                sums.push_back(0);
            inTable = true;
            continue;
        }
        // | name | type | notes |
        const std::size_t typeStart = line.find(" | ") + 3;
        const std::size_t typeEnd = line.find(" | ", typeStart);
        sums.back() += sizeOfType(line.substr(typeStart, typeEnd - typeStart));
    }
    return sums;
}

std::size_t payloadSize(const Message &message)
{
    std::vector<std::uint8_t> payload;
    encodePayload(message, payload);
    return payload.size();
}

template <typename T>
T exampleOf(const std::string &page, const std::string &name)
{
    const std::regex block("```hex " + name + "\\n([0-9a-fA-F \\n]+)```");
    std::smatch found;
    EXPECT_TRUE(std::regex_search(page, found, block)) << name;
    std::vector<std::uint8_t> bytes;
    std::istringstream hex(found[1].str());
    for (std::string byte; hex >> byte;)
        bytes.push_back(static_cast<std::uint8_t>(std::stoul(byte, nullptr, 16)));
    FrameDecoder decoder;
    const auto frames = decodeAll(decoder, bytes, bytes.size());
    EXPECT_EQ(frames.size(), 1u) << name;
    return frames.empty() ? T{} : std::get<T>(frames.front().message);
}

} // namespace

// A firmware engineer builds the payloads from these tables: their sizes
// are the encoder's.
TEST(ProtocolPage, FieldTablesAddUpToWhatTheEncoderWrites)
{
    const std::string page = protocolPage();
    EXPECT_EQ(tableSizesUnder(page, "### `board_info` (0x01)"), std::vector<std::size_t>{payloadSize(BoardInfo{})});
    const RppReport report;
    const std::vector<std::size_t> rpp = tableSizesUnder(page, "### `rpp_report` (0x02)");
    ASSERT_EQ(rpp.size(), 2u) << "the report and its antenna block";
    EXPECT_EQ(rpp[0], payloadSize(report));
    EXPECT_EQ(rpp[1], 18u) << "the antenna block";
    EXPECT_EQ(payloadSize(report), 91u);
    EXPECT_NE(page.find("91 bytes"), std::string::npos);
    EXPECT_EQ(tableSizesUnder(page, "### `app_message` (0x03)"), std::vector<std::size_t>{payloadSize(AppMessage{})});
}

// The examples tell one story: the ack answers the param_set example, the
// param_value shows what the board stores at the index the board uses, the
// cir_reply answers the cir_request for the rpp_report shown.
TEST(ProtocolPage, TheExamplesAgreeWithTheSchemaAndWithEachOther)
{
    const std::string page = protocolPage();
    const reloki::ParameterSchema &schema = reloki::ParameterSchema::board();

    const auto set = exampleOf<ParamSet>(page, "param_set");
    const reloki::ParameterSpec *spec = schema.find(set.name);
    ASSERT_TRUE(spec) << set.name;
    const auto value = exampleOf<ParamValue>(page, "param_value");
    const auto ack = exampleOf<Ack>(page, "ack");
    EXPECT_EQ(ack.requestType, static_cast<std::uint8_t>(MessageType::ParamSet));
    const bool inRange = !reloki::ParameterSchema::validateValue(*spec, set.value);
    EXPECT_TRUE(inRange) << "the set example is in range";
    EXPECT_EQ(ack.code, AckCode::Ok) << "an in-range set is answered ok";
    EXPECT_TRUE(ack.detail.empty()) << "detail is empty on ok";
    EXPECT_EQ(value.name, set.name);
    EXPECT_EQ(value.value, set.value) << "the stored value";
    const auto parameters = schema.parameters();
    const auto at = std::find_if(parameters.begin(), parameters.end(),
                                 [&](const reloki::ParameterSpec &p) { return p.name == set.name; });
    EXPECT_EQ(value.index, at - parameters.begin());
    EXPECT_EQ(value.count, parameters.size());

    const auto request = exampleOf<CirRequest>(page, "cir_request");
    const auto reply = exampleOf<CirReply>(page, "cir_reply");
    const auto rpp = exampleOf<RppReport>(page, "rpp_report");
    EXPECT_EQ(reply.sourceId, rpp.sourceId);
    EXPECT_EQ(reply.rppSeq, rpp.rppSeq);
    for (const auto &taps : reply.taps)
        EXPECT_EQ(taps.size(), std::size_t{request.tapsBefore} + 1u + request.tapsAfter);
    std::uint16_t lowest = rpp.antennas[0].firstPathIndex;
    for (const auto &antenna : rpp.antennas)
        lowest = std::min(lowest, antenna.firstPathIndex);
    EXPECT_EQ(reply.firstTapIndex, lowest / 64 - request.tapsBefore);
}

namespace {

// One row of the page's parameter catalogue, as the schema has it.
std::string catalogueRow(std::size_t index, const reloki::ParameterSpec &spec)
{
    using reloki::formatNumber;
    using reloki::ParameterType;
    const auto valueText = [&spec](const reloki::ParameterValue &value) -> std::string {
        if (const auto *b = std::get_if<bool>(&value))
            return *b ? "1 (true)" : "0 (false)";
        if (const auto *i = std::get_if<std::int32_t>(&value)) {
            if (spec.type == ParameterType::Enum && *i >= 0 && static_cast<std::size_t>(*i) < spec.enumValues.size())
                return std::to_string(*i) + " (" + spec.enumValues[static_cast<std::size_t>(*i)] + ")";
            return std::to_string(*i);
        }
        return formatNumber(std::get<double>(value));
    };
    std::string wire = spec.type == ParameterType::Real ? "f64" : spec.type == ParameterType::Bool ? "bool" : "i32";
    std::string limits;
    switch (spec.type) {
    case ParameterType::Int:
    case ParameterType::Real:
        limits = formatNumber(spec.minimum) + " .. " + formatNumber(spec.maximum);
        break;
    case ParameterType::Bool:
        limits = "0, 1";
        break;
    case ParameterType::Enum:
        for (std::size_t i = 0; i < spec.enumValues.size(); ++i)
            limits += (i ? ", " : "") + std::to_string(i) + " " + spec.enumValues[i];
        break;
    }
    std::string flags;
    if (spec.readOnly)
        flags = "read-only";
    else if (spec.rebootRequired)
        flags = "after save and reboot";
    // A "|" in a description would end its cell.
    std::string notes = (flags.empty() ? "" : flags + "; ") + spec.description;
    for (std::size_t at = notes.find('|'); at != std::string::npos; at = notes.find('|', at + 2))
        notes.insert(at, "\\");
    return "| " + std::to_string(index) + " | `" + spec.name + "` | " + wire + " | " +
           (spec.unit.empty() ? "-" : spec.unit) + " | " + limits + " | " +
           (spec.type == ParameterType::Int || spec.type == ParameterType::Real ? formatNumber(spec.step) : "-") +
           " | " + valueText(spec.defaultValue) + " | " + notes + " |";
}

} // namespace

// The catalogue a firmware engineer implements the parameter service from
// is the schema's, row for row, in the board's index order.
TEST(ProtocolPage, TheParameterCatalogueIsTheSchema)
{
    const std::string page = protocolPage();
    const reloki::ParameterSchema &schema = reloki::ParameterSchema::board();
    std::string expected;
    for (std::size_t i = 0; i < schema.size(); ++i)
        expected += catalogueRow(i, schema.at(i)) + "\n";
    const std::string begin = "<!-- catalogue: rows checked against model/ParameterSchema -->\n";
    const std::size_t start = page.find(begin);
    ASSERT_NE(start, std::string::npos) << "the catalogue's marker; its rows are:\n" << expected;
    const std::size_t header = page.find("| --- |", start);
    ASSERT_NE(header, std::string::npos);
    const std::size_t first = page.find('\n', header) + 1;
    const std::size_t end = page.find("\n\n", first);
    EXPECT_EQ(page.substr(first, end - first + 1), expected) << "docs/protocol.md's catalogue rows should be:\n"
                                                             << expected;
}

// The page numbers its rules R1 .. Rn, each once, and `reloki conform`
// checks every one of them.
TEST(ProtocolPage, EveryNumberedRequirementAppearsOnceAndTheConformanceSuiteChecksIt)
{
    const std::string page = protocolPage();
    const std::regex bold("\\*\\*R([0-9]+)\\*\\*");
    std::map<int, int> times;
    for (auto it = std::sregex_iterator(page.begin(), page.end(), bold); it != std::sregex_iterator(); ++it)
        ++times[std::stoi((*it)[1].str())];
    ASSERT_FALSE(times.empty());
    std::vector<std::string> pageIds;
    for (int id = 1; id <= times.rbegin()->first; ++id) {
        EXPECT_EQ(times[id], 1) << "R" << id << " in docs/protocol.md";
        pageIds.push_back("R" + std::to_string(id));
    }
    EXPECT_GE(pageIds.size(), 15u);
    EXPECT_LE(pageIds.size(), 25u);
    const std::span<const std::string_view> suiteIds = reloki::ConformanceSuite::requirementIds();
    EXPECT_EQ(std::vector<std::string>(suiteIds.begin(), suiteIds.end()), pageIds);
}
