#pragma once

// How the views mark what a board reported before it went away (stale,
// reconnecting, closed): greyed, with how long ago it was last heard.

#include "StationState.h"

#include <QColor>
#include <QString>

namespace reloki {

/// The colour of values that are not live.
inline const QColor kStaleColour(130, 130, 130);

/// `slot`'s board when it is known and not live, else nullptr.
const BoardView *boardAway(const StationSnapshot &snapshot, int slot);
/// "board 3 away (reconnecting)"; a board that has not said its id is
/// named by its port.
QString awayText(const BoardView &board);
/// "last seen 12 s ago".
QString lastSeenText(qint64 lastSeenUs, qint64 nowUs);

} // namespace reloki
