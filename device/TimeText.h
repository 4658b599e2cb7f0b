#pragma once

// How times read in what the station says to its users.

#include <QString>

namespace reloki {

/// "12 s", "3 min 20 s", "1 h 05 min": a span of time, to the second.
QString durationText(double seconds);
/// "12:28:00": a host time (microseconds since the epoch) on the local clock.
QString clockTimeText(qint64 hostUs);

} // namespace reloki
