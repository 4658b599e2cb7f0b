#include "Frame.h"

#include "ByteIo.h"
#include "Crc32.h"

namespace reloki::proto {

void encodeRawFrame(std::uint8_t type, std::span<const std::uint8_t> payload, std::uint16_t seq,
                    std::uint64_t deviceTimeUs, std::vector<std::uint8_t> &out)
{
    const std::size_t start = out.size();
    ByteWriter w(out);
    w.u8(kSync0);
    w.u8(kSync1);
    w.u16(static_cast<std::uint16_t>(payload.size()));
    w.u8(type);
    w.u8(0); // flags, reserved
    w.u16(seq);
    w.u64(deviceTimeUs);
    w.bytes(payload);
    w.u32(crc32(std::span(out).subspan(start + 2)));
}

void encodeFrame(const Message &message, std::uint16_t seq, std::uint64_t deviceTimeUs, std::vector<std::uint8_t> &out)
{
    const std::size_t start = out.size();
    ByteWriter w(out);
    w.u8(kSync0);
    w.u8(kSync1);
    w.u16(0); // length, patched below
    w.u8(static_cast<std::uint8_t>(messageType(message)));
    w.u8(0);
    w.u16(seq);
    w.u64(deviceTimeUs);
    encodePayload(message, out);
    const std::size_t length = out.size() - start - kHeaderBytes;
    out[start + 2] = static_cast<std::uint8_t>(length);
    out[start + 3] = static_cast<std::uint8_t>(length >> 8);
    w.u32(crc32(std::span(out).subspan(start + 2)));
}

std::vector<std::uint8_t> encodeFrame(const Message &message, std::uint16_t seq, std::uint64_t deviceTimeUs)
{
    std::vector<std::uint8_t> out;
    encodeFrame(message, seq, deviceTimeUs, out);
    return out;
}

} // namespace reloki::proto
