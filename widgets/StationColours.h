#pragma once

#include "BoardSession.h"
#include "NeighbourSelection.h"

#include <QColor>

#include <cstdint>

namespace reloki {

/// The colours the window gives boards and neighbours: the one palette of
/// every view, so a neighbour has the same colour in the 3D view, the charts
/// and the tables.
struct StationColours {
    /// The colour of a neighbour (the board that hears it and its id): the
    /// next free one the first time any view asks, the same ever after, so
    /// no two neighbours share one (ten palette colours, then hues apart
    /// from them) and none changes when another appears. GUI thread only.
    static QColor neighbour(const NeighbourKey &key);
    static QColor board(int slot);
    /// Green connected, amber connecting or stale, red reconnecting or
    /// incompatible, grey closed.
    static QColor boardState(BoardState state);
};

} // namespace reloki
