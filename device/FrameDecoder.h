#pragma once

#include "Frame.h"
#include "Messages.h"

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace reloki::proto {

/// One valid frame out of the byte stream.
struct DecodedFrame {
    std::uint8_t type = 0;
    std::uint16_t seq = 0;
    std::uint64_t deviceTimeUs = 0;
    Message message;
    /// Frames missing just before this one (sequence gap).
    std::uint32_t missedBefore = 0;
    /// The board rebooted just before this frame (sequence or device time
    /// went back): a new segment starts here.
    bool newSegment = false;
};

/// What one link's stream looked like (docs/protocol.md, "Counters").
struct LinkCounters {
    std::uint64_t bytes = 0;
    std::uint64_t frames = 0; ///< valid frames of known types
    std::uint64_t crcErrors = 0;
    std::uint64_t resyncs = 0;        ///< times bytes were skipped to find the next frame
    std::uint64_t droppedBytes = 0;   ///< bytes skipped while resynchronising
    std::uint64_t oversizeFrames = 0; ///< headers announcing more than kMaxPayloadBytes
    std::uint64_t unknownTypes = 0;   ///< valid frames of a type this station does not know (skipped)
    std::uint64_t malformed = 0;      ///< valid frames whose payload did not decode (skipped)
    std::uint64_t seqGaps = 0;        ///< frames missing according to the sequence numbers
    std::uint64_t reboots = 0;        ///< sequence or device time went back
    std::array<std::uint64_t, 256> framesByType{};
};

/// Streaming frame decoder: bytes in any chunking, same frames out.
/// Resynchronises on garbage, keeps at most one partial frame buffered,
/// skips unknown types; counts everything in LinkCounters.
class FrameDecoder {
public:
    using FrameHandler = std::function<void(DecodedFrame &&)>;
    /// A frame with a good CRC that carries no message: its type is not
    /// one this station knows, or its payload does not decode. `frame` has
    /// the header's type, seq and time and no message. A board answers
    /// such a request (docs/protocol.md); the station only counts it.
    using RejectHandler = std::function<void(const DecodedFrame &frame, bool unknownType)>;

    /// Feeds bytes; `onFrame` is called for each complete valid frame,
    /// `onReject` (when given) for each counted as unknown or malformed.
    void feed(std::span<const std::uint8_t> bytes, const FrameHandler &onFrame, const RejectHandler &onReject = {});

    const LinkCounters &counters() const { return m_counters; }
    /// Bytes held back waiting for the rest of a frame (< kMaxFrameBytes).
    std::size_t bufferedBytes() const { return m_buffer.size(); }
    /// Drops a partial frame and the sequence history (a new connection);
    /// the counters keep counting.
    void resetStream();

private:
    void trackSequence(DecodedFrame &frame);

    std::vector<std::uint8_t> m_buffer;
    LinkCounters m_counters;
    bool m_haveLast = false;
    bool m_skipping = false;
    std::uint16_t m_lastSeq = 0;
    std::uint64_t m_lastTimeUs = 0;
};

} // namespace reloki::proto
