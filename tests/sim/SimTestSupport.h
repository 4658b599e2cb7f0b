#pragma once

// Helpers shared by the simulator tests: run a board, decode what it sent.

#include "FrameDecoder.h"
#include "SimulatedBoard.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace reloki::sim::testing {

/// Every valid frame in `bytes`.
inline std::vector<proto::DecodedFrame> decodeAll(const std::vector<std::uint8_t> &bytes,
                                                  proto::FrameDecoder *decoder = nullptr)
{
    proto::FrameDecoder local;
    proto::FrameDecoder &d = decoder ? *decoder : local;
    std::vector<proto::DecodedFrame> frames;
    d.feed(bytes, [&](proto::DecodedFrame &&f) { frames.push_back(std::move(f)); });
    return frames;
}

/// Runs `board` to `untilUs` in steps of `stepUs` and decodes what it sent.
inline std::vector<proto::DecodedFrame> runBoard(SimulatedBoard &board, std::uint64_t untilUs,
                                                 std::uint64_t stepUs = 10'000)
{
    std::vector<std::uint8_t> bytes;
    for (std::uint64_t t = board.simTimeUs() + stepUs; t < untilUs; t += stepUs)
        board.advanceTo(t, bytes);
    board.advanceTo(untilUs, bytes);
    return decodeAll(bytes);
}

/// Sends one host request to `board` (frame sequence `seq`).
inline void request(SimulatedBoard &board, const proto::Message &message, std::uint16_t seq = 1)
{
    board.receiveHostBytes(proto::encodeFrame(message, seq, 0));
}

template <typename T>
std::vector<T> messagesOf(const std::vector<proto::DecodedFrame> &frames)
{
    std::vector<T> out;
    for (const proto::DecodedFrame &f : frames) {
        if (const T *m = std::get_if<T>(&f.message))
            out.push_back(*m);
    }
    return out;
}

/// One sweep reading: the cell it belongs to and the report.
struct SweepReading {
    proto::CellMarker cell;
    proto::RppReport report;
};

/// Pairs each RppReport with the CellMarker before it.
inline std::vector<SweepReading> sweepReadings(const std::vector<proto::DecodedFrame> &frames)
{
    std::vector<SweepReading> readings;
    std::optional<proto::CellMarker> cell;
    for (const proto::DecodedFrame &f : frames) {
        if (const auto *marker = std::get_if<proto::CellMarker>(&f.message))
            cell = *marker;
        else if (const auto *report = std::get_if<proto::RppReport>(&f.message); report && cell)
            readings.push_back({*cell, *report});
    }
    return readings;
}

} // namespace reloki::sim::testing
