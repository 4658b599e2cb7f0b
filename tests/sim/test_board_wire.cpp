// BoardWire: the simulated board's frames come from firmware/'s encoders
// and its requests from firmware/'s parser, and both agree with what the
// station encodes and decodes.
#include "BoardWire.h"

#include "Crc32.h"
#include "Frame.h"
#include "FrameDecoder.h"
#include "Messages.h"

#include <gtest/gtest.h>

#include <vector>

using namespace reloki;
using namespace reloki::proto;
using reloki::sim::BoardWire;
using reloki::sim::HostRequest;

namespace {

std::vector<HostRequest> parseAll(BoardWire &wire, const std::vector<std::uint8_t> &bytes, std::size_t chunk)
{
    std::vector<HostRequest> requests;
    for (std::size_t at = 0; at < bytes.size(); at += chunk) {
        const std::size_t count = std::min(chunk, bytes.size() - at);
        wire.receive(std::span(bytes).subspan(at, count), [&](const HostRequest &r) { requests.push_back(r); });
    }
    return requests;
}

CirReply cirReply(std::size_t taps)
{
    CirReply reply;
    reply.sourceId = 2;
    reply.rppSeq = 9;
    reply.firstTapIndex = 740;
    for (std::size_t n = 0; n < 4; ++n)
        for (std::size_t t = 0; t < taps; ++t)
            reply.taps[n].push_back(CirTap{static_cast<std::int16_t>(n * 100 + t), static_cast<std::int16_t>(-1)});
    return reply;
}

} // namespace

TEST(BoardWire, EveryBoardMessageIsTheFrameTheStationEncodes)
{
    BoardInfo info;
    info.boardId = 3;
    info.usbSerial = "RLKSIM-0003-00000001";
    info.firmwareVersion = {0, 4, 0};
    info.antennaPositionsMm[1] = {21.9f, 0.0f, 0.0f};
    RppReport rpp;
    rpp.sourceId = 1;
    rpp.twrOk = true;
    rpp.rangeM = 2.5f;
    rpp.antennas[2] = {120, -340, 0.25f, 47872, -81.5f, -79.0f};
    rpp.boardStatus = BoardBearingStatus::Ok;
    rpp.boardMask = 0x3F;
    Health health;
    health.uptimeS = 12;
    health.rppAttempts = 200;
    const std::vector<Message> messages{
        info,
        rpp,
        AppMessage{1, 7, 3, std::vector<std::uint8_t>(300, 0x41)},
        health,
        LogLine{Severity::Warning, "neighbour 2 lost (no RPP for 3 s)"},
        ParamValue{22, 40, "pdoa.threshold_deg", 165.0},
        Ack{0x12, 5, AckCode::OutOfRange, "caf\xE9 is not UTF-8"},
        cirReply(63),
        CellMarker{4, 1.5f, 0.25f, -0.5f, 50},
    };
    for (const Message &message : messages) {
        std::vector<std::uint8_t> out{0xEE};
        ASSERT_TRUE(BoardWire::encode(message, 513, 1'250'000, out)) << describeMessage(message);
        const std::vector<std::uint8_t> station = encodeFrame(message, 513, 1'250'000);
        EXPECT_EQ(std::vector<std::uint8_t>(out.begin() + 1, out.end()), station) << describeMessage(message);
    }
}

TEST(BoardWire, WhatTheLibraryRefusesIsNotSent)
{
    std::vector<std::uint8_t> out;
    EXPECT_FALSE(BoardWire::encode(cirReply(64), 1, 0, out)); // more taps than a frame holds
    EXPECT_FALSE(BoardWire::encode(AppMessage{1, 1, 9, std::vector<std::uint8_t>(961, 0)}, 1, 0, out));
    EXPECT_FALSE(BoardWire::encode(ParamGet{"board.node_id"}, 1, 0, out)); // a host's message
    EXPECT_TRUE(out.empty());
}

TEST(BoardWire, HostRequestsArriveWithTheirFieldsInAnyChunking)
{
    const std::vector<Message> requests{BoardInfoRequest{},
                                        ParamListRequest{},
                                        ParamGet{"radio.channel"},
                                        ParamSet{"pdoa.threshold_deg", 150.0},
                                        ParamSet{"report.raw_iq", false},
                                        ParamSet{"rpp.timeout_ms", 40},
                                        ParamSave{},
                                        ParamReset{},
                                        Reboot{},
                                        CirRequest{31, 31}};
    std::vector<std::uint8_t> bytes{0x00, 0xA5, 0x13}; // garbage first
    for (std::size_t n = 0; n < requests.size(); ++n) {
        const std::vector<std::uint8_t> frame = encodeFrame(requests[n], static_cast<std::uint16_t>(100 + n), 7);
        bytes.insert(bytes.end(), frame.begin(), frame.end());
    }
    for (const std::size_t chunk : {std::size_t{1}, std::size_t{5}, bytes.size()}) {
        BoardWire wire;
        const std::vector<HostRequest> parsed = parseAll(wire, bytes, chunk);
        ASSERT_EQ(parsed.size(), requests.size()) << "chunk " << chunk;
        for (std::size_t n = 0; n < requests.size(); ++n) {
            EXPECT_EQ(parsed[n].seq, 100 + n);
            EXPECT_EQ(parsed[n].type, static_cast<std::uint8_t>(messageType(requests[n])));
            ASSERT_TRUE(parsed[n].message);
            EXPECT_EQ(*parsed[n].message, requests[n]);
        }
    }
}

TEST(BoardWire, ARequestItCannotReadIsAnsweredBadRequest)
{
    std::vector<std::uint8_t> bytes = encodeFrame(Health{}, 3, 0); // a board's type
    encodeRawFrame(0x7E, std::vector<std::uint8_t>{}, 4, 0, bytes);
    encodeRawFrame(0x11, std::vector<std::uint8_t>{9, 'a'}, 5, 0, bytes); // a name longer than its bytes
    BoardWire wire;
    const std::vector<HostRequest> parsed = parseAll(wire, bytes, bytes.size());
    ASSERT_EQ(parsed.size(), 3u);
    std::vector<std::uint8_t> answers;
    for (const HostRequest &request : parsed) {
        EXPECT_FALSE(request.message);
        ASSERT_TRUE(BoardWire::encodeBadRequest(request, 0, 0, answers));
    }
    FrameDecoder decoder;
    std::vector<std::string> details;
    decoder.feed(answers, [&](DecodedFrame &&frame) {
        const auto &ack = std::get<Ack>(frame.message);
        EXPECT_EQ(ack.code, AckCode::BadRequest);
        details.push_back(ack.detail);
    });
    EXPECT_EQ(details, (std::vector<std::string>{"the board does not accept health from the host",
                                                 "unknown message type 0x7e", "malformed param_get payload (0x11)"}));
}

TEST(BoardWire, ResealPutsTheCrcOnRewrittenBytes)
{
    std::vector<std::uint8_t> frame;
    ASSERT_TRUE(BoardWire::encode(LogLine{Severity::Info, "abc"}, 1, 0, frame));
    frame[kHeaderBytes + 2] = 'x';
    FrameDecoder decoder;
    int decoded = 0;
    decoder.feed(frame, [&](DecodedFrame &&) { ++decoded; });
    EXPECT_EQ(decoded, 0); // the CRC no longer matches
    BoardWire::reseal(frame);
    decoder.feed(frame, [&](DecodedFrame &&f) {
        ++decoded;
        EXPECT_EQ(std::get<LogLine>(f.message).text, "xbc");
    });
    EXPECT_EQ(decoded, 1);
    BoardWire::reseal(frame, 0xFFFFFFFFu); // the initial value 0
    EXPECT_EQ(frame, [&] {
        std::vector<std::uint8_t> copy = frame;
        const std::uint32_t crc = crc32(std::span(copy).subspan(2, copy.size() - 6), 0xFFFFFFFFu);
        for (int n = 0; n < 4; ++n)
            copy[copy.size() - 4 + static_cast<std::size_t>(n)] = static_cast<std::uint8_t>(crc >> (8 * n));
        return copy;
    }());
}
