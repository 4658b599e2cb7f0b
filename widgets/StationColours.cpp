#include "StationColours.h"

#include <array>
#include <map>

namespace reloki {

namespace {

// Distinct on the dark 3D background and on a light table, and none of
// them the axes' pure red, green or blue.
constexpr std::array<QRgb, 10> kNeighbourPalette{
    0xff4fc3f7, // sky
    0xffff8a65, // coral
    0xffaed581, // lime
    0xffba68c8, // orchid
    0xffffd54f, // amber
    0xff4db6ac, // teal
    0xfff06292, // pink
    0xff9fa8da, // periwinkle
    0xffdce775, // pear
    0xffa1887f, // taupe
};

constexpr std::array<QRgb, 6> kBoardPalette{
    0xff26a69a, 0xff7e57c2, 0xffef6c00, 0xff5c6bc0, 0xff8d6e63, 0xffc0ca33,
};

} // namespace

QColor StationColours::neighbour(const NeighbourKey &key)
{
    static std::map<std::pair<int, std::uint16_t>, std::size_t> given;
    const std::size_t index = given.try_emplace({key.slot, key.neighbourId}, given.size()).first->second;
    if (index < kNeighbourPalette.size())
        return QColor::fromRgb(kNeighbourPalette[index]);
    // Beyond the palette (a bench load of 16 neighbours and more): the
    // golden angle spreads the hues, two brightnesses double them.
    const std::size_t beyond = index - kNeighbourPalette.size();
    const int hue = static_cast<int>((17 + beyond * 137) % 360);
    return QColor::fromHsv(hue, 150, beyond % 2 == 0 ? 245 : 200);
}

QColor StationColours::board(int slot)
{
    const std::size_t index = static_cast<std::size_t>(slot < 0 ? -slot : slot) % kBoardPalette.size();
    return QColor::fromRgb(kBoardPalette[index]);
}

QColor StationColours::boardState(BoardState state)
{
    switch (state) {
    case BoardState::Connected:
        return QColor(0x43, 0xa0, 0x47);
    case BoardState::Replaying:
        return QColor(0x1e, 0x88, 0xe5);
    case BoardState::Connecting:
    case BoardState::Handshaking:
        return QColor(0xf9, 0xa8, 0x25);
    case BoardState::Stale:
        return QColor(0xef, 0x6c, 0x00);
    case BoardState::Reconnecting:
    case BoardState::Incompatible:
        return QColor(0xe5, 0x39, 0x35);
    case BoardState::Closed:
        break;
    }
    return QColor(0x9e, 0x9e, 0x9e);
}

} // namespace reloki
