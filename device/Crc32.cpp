#include "Crc32.h"

#include <array>

namespace reloki::proto {

namespace {

// Slicing-by-4 tables: the decoder's throughput budget (1M frames/s) needs
// more than a byte-at-a-time loop.
constexpr std::array<std::array<std::uint32_t, 256>, 4> makeTables()
{
    std::array<std::array<std::uint32_t, 256>, 4> tables{};
    for (std::uint32_t i = 0; i < 256; ++i) {
        std::uint32_t c = i;
        for (int k = 0; k < 8; ++k)
            c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        tables[0][i] = c;
    }
    for (std::uint32_t i = 0; i < 256; ++i) {
        for (std::size_t t = 1; t < 4; ++t)
            tables[t][i] = (tables[t - 1][i] >> 8) ^ tables[0][tables[t - 1][i] & 0xFFu];
    }
    return tables;
}

constexpr auto kTables = makeTables();

} // namespace

std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc)
{
    crc = ~crc;
    const std::uint8_t *p = data.data();
    std::size_t n = data.size();
    while (n >= 4) {
        crc ^= static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
               static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
        crc = kTables[3][crc & 0xFFu] ^ kTables[2][(crc >> 8) & 0xFFu] ^ kTables[1][(crc >> 16) & 0xFFu] ^
              kTables[0][crc >> 24];
        p += 4;
        n -= 4;
    }
    while (n--)
        crc = kTables[0][(crc ^ *p++) & 0xFFu] ^ (crc >> 8);
    return ~crc;
}

} // namespace reloki::proto
