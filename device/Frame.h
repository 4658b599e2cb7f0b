#pragma once

#include "Messages.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace reloki::proto {

// Frame layout (docs/protocol.md), all little-endian:
//   0 sync 0xA5 0x5A | 2 u16 payload length | 4 u8 type | 5 u8 flags
//   6 u16 sequence   | 8 u64 device time (us) | 16 payload | u32 CRC-32
// The CRC covers bytes 2 .. end of payload (everything but sync and CRC).
inline constexpr std::uint8_t kSync0 = 0xA5;
inline constexpr std::uint8_t kSync1 = 0x5A;
inline constexpr std::size_t kHeaderBytes = 16;
inline constexpr std::size_t kCrcBytes = 4;
inline constexpr std::size_t kMaxPayloadBytes = 1024;
inline constexpr std::size_t kMaxFrameBytes = kHeaderBytes + kMaxPayloadBytes + kCrcBytes;
static_assert(7 + 4 * 4 * kMaxCirTaps <= kMaxPayloadBytes, "the largest cir_reply fits a frame");

/// Appends one whole frame carrying `message`.
void encodeFrame(const Message &message, std::uint16_t seq, std::uint64_t deviceTimeUs, std::vector<std::uint8_t> &out);
std::vector<std::uint8_t> encodeFrame(const Message &message, std::uint16_t seq, std::uint64_t deviceTimeUs);

/// Appends a frame with a raw type and payload (tests, and unknown types).
void encodeRawFrame(std::uint8_t type, std::span<const std::uint8_t> payload, std::uint16_t seq,
                    std::uint64_t deviceTimeUs, std::vector<std::uint8_t> &out);

} // namespace reloki::proto
