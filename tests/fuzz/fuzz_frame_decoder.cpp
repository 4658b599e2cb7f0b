// The stream decoder every link feeds (device/FrameDecoder): the fuzzer's
// bytes as a board's stream, whole and in chunks, and as the payload of a
// valid frame so that every message decoder sees them past the CRC.
//
// Checked beyond "no crash": the same frames and counters whatever the
// chunking, less than one frame held back, and every decoded message
// encoding back to bytes that decode to the same encoding.
#include "Frame.h"
#include "FrameDecoder.h"
#include "Messages.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

namespace {

using namespace reloki::proto;

struct Decoded {
    std::vector<std::uint8_t> type;
    std::vector<std::uint16_t> seq;
    std::vector<std::vector<std::uint8_t>> payload; // re-encoded
    std::vector<std::uint32_t> missedBefore;
    std::vector<bool> newSegment;
};

void require(bool condition)
{
    if (!condition)
        std::abort();
}

// Re-encodes a decoded message; what comes back must decode to a message
// that encodes to the very same bytes (a decoder and encoder that agree).
std::vector<std::uint8_t> checkRoundTrip(const DecodedFrame &frame)
{
    std::vector<std::uint8_t> payload;
    encodePayload(frame.message, payload);
    require(static_cast<std::uint8_t>(messageType(frame.message)) == frame.type);
    const std::optional<Message> again = decodePayload(frame.type, payload);
    require(again.has_value());
    std::vector<std::uint8_t> twice;
    encodePayload(*again, twice);
    require(twice == payload);
    (void)describeMessage(frame.message);
    return payload;
}

void collect(Decoded &out, DecodedFrame &&frame)
{
    out.type.push_back(frame.type);
    out.seq.push_back(frame.seq);
    out.payload.push_back(checkRoundTrip(frame));
    out.missedBefore.push_back(frame.missedBefore);
    out.newSegment.push_back(frame.newSegment);
}

bool sameCounters(const LinkCounters &a, const LinkCounters &b)
{
    return a.bytes == b.bytes && a.frames == b.frames && a.crcErrors == b.crcErrors && a.resyncs == b.resyncs &&
           a.droppedBytes == b.droppedBytes && a.oversizeFrames == b.oversizeFrames &&
           a.unknownTypes == b.unknownTypes && a.malformed == b.malformed && a.seqGaps == b.seqGaps &&
           a.reboots == b.reboots && a.framesByType == b.framesByType;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::span<const std::uint8_t> bytes(data, size);

    // The stream whole.
    FrameDecoder whole;
    Decoded wholeFrames;
    whole.feed(bytes, [&](DecodedFrame &&frame) { collect(wholeFrames, std::move(frame)); });
    require(whole.bufferedBytes() < kMaxFrameBytes);

    // The same stream in chunks of 1..64 bytes, sizes taken from the data.
    FrameDecoder chunked;
    Decoded chunkedFrames;
    std::size_t pos = 0;
    while (pos < size) {
        const std::size_t chunk = std::min<std::size_t>(size - pos, 1u + data[pos] % 64u);
        chunked.feed(bytes.subspan(pos, chunk),
                     [&](DecodedFrame &&frame) { collect(chunkedFrames, std::move(frame)); });
        require(chunked.bufferedBytes() < kMaxFrameBytes);
        pos += chunk;
    }
    require(sameCounters(whole.counters(), chunked.counters()));
    require(wholeFrames.type == chunkedFrames.type && wholeFrames.seq == chunkedFrames.seq &&
            wholeFrames.payload == chunkedFrames.payload && wholeFrames.missedBefore == chunkedFrames.missedBefore &&
            wholeFrames.newSegment == chunkedFrames.newSegment);

    // The first byte as a message type, the rest as its payload, in a
    // frame with a valid CRC: the payload decoders see arbitrary bytes.
    if (size >= 1 && size - 1 <= kMaxPayloadBytes) {
        std::vector<std::uint8_t> frame;
        encodeRawFrame(data[0], bytes.subspan(1), 7, 1000, frame);
        FrameDecoder direct;
        Decoded directFrames;
        direct.feed(frame, [&](DecodedFrame &&decoded) { collect(directFrames, std::move(decoded)); });
        const LinkCounters &counters = direct.counters();
        require(counters.crcErrors == 0 && counters.resyncs == 0 && direct.bufferedBytes() == 0);
        require(counters.frames + counters.unknownTypes + counters.malformed == 1);
    }
    return 0;
}
