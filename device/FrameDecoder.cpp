#include "FrameDecoder.h"

#include "Crc32.h"

#include <algorithm>
#include <cstring>

namespace reloki::proto {

namespace {

std::uint16_t readU16(const std::uint8_t *p) { return static_cast<std::uint16_t>(p[0] | p[1] << 8); }

std::uint32_t readU32(const std::uint8_t *p)
{
    return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
           static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

std::uint64_t readU64(const std::uint8_t *p)
{
    return static_cast<std::uint64_t>(readU32(p)) | static_cast<std::uint64_t>(readU32(p + 4)) << 32;
}

} // namespace

void FrameDecoder::resetStream()
{
    m_buffer.clear();
    m_haveLast = false;
    m_skipping = false;
}

void FrameDecoder::trackSequence(DecodedFrame &frame)
{
    if (m_haveLast) {
        const std::uint16_t diff = static_cast<std::uint16_t>(frame.seq - m_lastSeq);
        if (frame.deviceTimeUs < m_lastTimeUs || diff > 0x8000) {
            frame.newSegment = true;
            ++m_counters.reboots;
        } else if (diff > 1) {
            frame.missedBefore = diff - 1u;
            m_counters.seqGaps += frame.missedBefore;
        }
    }
    m_haveLast = true;
    m_lastSeq = frame.seq;
    m_lastTimeUs = frame.deviceTimeUs;
}

void FrameDecoder::feed(std::span<const std::uint8_t> bytes, const FrameHandler &onFrame, const RejectHandler &onReject)
{
    m_counters.bytes += bytes.size();
    // Parse straight from the caller's bytes when nothing is buffered, the
    // common case for large reads; otherwise append and parse the buffer.
    std::span<const std::uint8_t> data = bytes;
    if (!m_buffer.empty()) {
        m_buffer.insert(m_buffer.end(), bytes.begin(), bytes.end());
        data = m_buffer;
    }

    std::size_t pos = 0;
    const std::size_t size = data.size();
    auto skipTo = [&](std::size_t next) {
        if (!m_skipping) {
            m_skipping = true;
            ++m_counters.resyncs;
        }
        m_counters.droppedBytes += next - pos;
        pos = next;
    };

    while (pos < size) {
        if (data[pos] != kSync0 || (pos + 1 < size && data[pos + 1] != kSync1)) {
            // Garbage: jump to the next possible sync byte.
            const auto *start = data.data() + pos + 1;
            const auto *found = static_cast<const std::uint8_t *>(std::memchr(start, kSync0, size - pos - 1));
            skipTo(found ? static_cast<std::size_t>(found - data.data()) : size);
            continue;
        }
        if (size - pos < kHeaderBytes)
            break; // wait for the header
        const std::uint8_t *header = data.data() + pos;
        const std::size_t length = readU16(header + 2);
        if (length > kMaxPayloadBytes) {
            ++m_counters.oversizeFrames;
            skipTo(pos + 1);
            continue;
        }
        const std::size_t frameBytes = kHeaderBytes + length + kCrcBytes;
        if (size - pos < frameBytes)
            break; // wait for the rest
        const std::uint32_t expected = readU32(header + kHeaderBytes + length);
        if (crc32(data.subspan(pos + 2, kHeaderBytes - 2 + length)) != expected) {
            ++m_counters.crcErrors;
            skipTo(pos + 1);
            continue;
        }

        m_skipping = false;
        DecodedFrame frame;
        frame.type = header[4];
        frame.seq = readU16(header + 6);
        frame.deviceTimeUs = readU64(header + 8);
        const std::span<const std::uint8_t> payload = data.subspan(pos + kHeaderBytes, length);
        pos += frameBytes;
        trackSequence(frame);
        if (!isKnownMessageType(frame.type)) {
            ++m_counters.unknownTypes;
            if (onReject)
                onReject(frame, true);
            continue;
        }
        std::optional<Message> message = decodePayload(frame.type, payload);
        if (!message) {
            ++m_counters.malformed;
            if (onReject)
                onReject(frame, false);
            continue;
        }
        frame.message = std::move(*message);
        ++m_counters.frames;
        ++m_counters.framesByType[frame.type];
        onFrame(std::move(frame));
    }

    // Keep only the unfinished tail (less than one frame).
    if (data.data() == m_buffer.data()) {
        m_buffer.erase(m_buffer.begin(), m_buffer.begin() + static_cast<std::ptrdiff_t>(pos));
    } else {
        m_buffer.assign(data.begin() + static_cast<std::ptrdiff_t>(pos), data.end());
    }
}

} // namespace reloki::proto
