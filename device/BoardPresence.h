#pragma once

#include "BoardSession.h"
#include "Messages.h"

#include <QString>

#include <optional>

namespace reloki {

/// Follows one board's connection and says in plain words when it goes away
/// and when it comes back ("board 3 lost at 12:28:00: its port went away
/// ...", "board 3 back at 12:28:07 after 7 s"), with the system's own text
/// (the port's error) as the detail. The pipeline logs what it says.
class BoardPresence {
public:
    struct Line {
        proto::Severity severity = proto::Severity::Info;
        QString text;
    };

    /// An error from the board's link while it is in `current`: when it
    /// ends the connection of a board that has been live, it is kept as the
    /// detail of the line that says so, and true is returned (the caller
    /// does not log it on its own).
    bool takeError(BoardState current, const QString &message);
    /// The board entered `state` at `nowUs`; `name` names it ("board 3"),
    /// its last valid frame came at `lastFrameUs` (0: none). The line to
    /// log, if this is a loss or a return.
    std::optional<Line> follow(BoardState state, const QString &name, qint64 nowUs, qint64 lastFrameUs);

private:
    bool m_everLive = false;
    bool m_replayed = false;
    /// Since when the board has been away (host time), while it is.
    std::optional<qint64> m_awaySinceUs;
    QString m_detail;
};

} // namespace reloki
