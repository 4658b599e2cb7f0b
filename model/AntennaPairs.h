#pragma once

#include <array>
#include <cstddef>
#include <string>

namespace reloki {

inline constexpr std::size_t kAntennaCount = 4;
inline constexpr std::size_t kPairCount = 6;

/// One antenna pair (n, o), zero-based indices into the four antennas.
struct AntennaPair {
    std::size_t n;
    std::size_t o;
};

/// The six pairs in the paper's order: (2,1), (3,2), (1,3), (4,1), (4,2),
/// (4,3) in the one-based numbering users see.
inline constexpr std::array<AntennaPair, kPairCount> kAntennaPairs{{
    {1, 0},
    {2, 1},
    {0, 2},
    {3, 0},
    {3, 1},
    {3, 2},
}};

/// "(2,1)" etc.: the one-based label of pair `index` (0..5).
std::string pairLabel(std::size_t index);

} // namespace reloki
