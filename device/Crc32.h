#pragma once

#include <cstdint>
#include <span>

namespace reloki::proto {

/// CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, initial value and
/// final xor 0xFFFFFFFF), the check of every frame. crc32 of "123456789"
/// is 0xCBF43926.
std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0);

} // namespace reloki::proto
