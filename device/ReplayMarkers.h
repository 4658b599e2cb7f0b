#pragma once

// A recording's markers as a user meets them in a replay: named in plain
// words, and passed as the replay plays through their times.

#include "SessionReader.h"

#include <QString>

#include <cstddef>
#include <vector>

namespace reloki {

/// What a marker says, naming its board by board id (never by slot): the
/// user's note, "board 3 at sweep cell 12: pan 15°, tilt -30°, 2.50 m",
/// "board 3's link lost (ttyACM0)", ...
QString markerTitle(const SessionMarker &marker);

/// A time into a recording, or its length, in seconds as the replay bar
/// shows them: "8.0".
QString recordingSecondsText(qint64 us);

/// How many markers of which kind, in words: "2 notes, 4 sweep cells".
QString markerKindCounts(const std::vector<SessionMarker> &markers);

/// The markers a replay passes. Playing on passes every marker up to the
/// position; a seek passes none on its way and goes on from the first
/// marker at or after where it lands (so a marker sought to is passed
/// there).
class MarkerCursor {
public:
    /// `markers` in host-time order, as SessionReader::forEachMarker gives them.
    explicit MarkerCursor(std::vector<SessionMarker> markers);

    const std::vector<SessionMarker> &markers() const { return m_markers; }
    /// The markers at or before `positionUs` not passed yet, in order.
    std::vector<const SessionMarker *> advanceTo(qint64 positionUs);
    /// A seek to `positionUs`.
    void jumpTo(qint64 positionUs);

private:
    std::vector<SessionMarker> m_markers;
    std::size_t m_next = 0;
};

} // namespace reloki
