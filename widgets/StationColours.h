#pragma once

#include "BoardSession.h"

#include <QColor>

#include <cstdint>

namespace reloki {

/// The colours the window gives boards and neighbours, stable for a given
/// slot or id so a neighbour keeps its colour across views and sessions.
struct StationColours {
    static QColor neighbour(std::uint16_t neighbourId);
    static QColor board(int slot);
    /// Green connected, amber connecting or stale, red reconnecting or
    /// incompatible, grey closed.
    static QColor boardState(BoardState state);
};

} // namespace reloki
