#pragma once

#include "NeighbourSelection.h"
#include "StationState.h"

#include <QString>

namespace reloki {

/// How the window names a board to its user: by its board id, never by the
/// slot the station keeps it in. "board 3", or "board not yet identified on
/// /dev/ttyACM0" before its board info has come.
QString boardName(const BoardView &board);
/// The same with a capital, to start a sentence or a header: "Board 3".
QString boardTitle(const BoardView &board);
/// Short, for a log line or a table header: "board 3", else the port.
QString boardShortName(const BoardView &board);
/// boardName() of the board in `slot`, or "board not yet identified".
QString boardName(const StationSnapshot &snapshot, int slot);
/// "Neighbour 1 \u00b7 board 3": a neighbour as the views title it.
QString neighbourTitle(const NeighbourKey &key, const StationSnapshot &snapshot);
/// A neighbour's title as wide as a usual one (two-digit ids): what a
/// view's header is sized for.
QString typicalNeighbourTitle();

} // namespace reloki
