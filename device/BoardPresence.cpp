#include "BoardPresence.h"

#include "TimeText.h"

#include <QCoreApplication>

#include <utility>

namespace reloki {

namespace {

QString tr(const char *text) { return QCoreApplication::translate("BoardPresence", text); }

QString withDetail(const QString &text, const QString &detail)
{
    return detail.isEmpty() ? text : tr("%1 (detail: %2)").arg(text, detail);
}

} // namespace

bool BoardPresence::takeError(BoardState current, const QString &message)
{
    // Only an open port's error ends a connection; a port that cannot be
    // opened again while the board is away is reported as it is.
    const bool open =
        current == BoardState::Connected || current == BoardState::Stale || current == BoardState::Handshaking;
    if (!m_everLive || m_replayed || !open)
        return false;
    m_detail = message;
    return true;
}

std::optional<BoardPresence::Line> BoardPresence::follow(BoardState state, const QString &name, qint64 nowUs,
                                                         qint64 lastFrameUs)
{
    // A recording's board is not lost when the replay pauses or ends.
    m_replayed = m_replayed || state == BoardState::Replaying;
    if (m_replayed)
        return std::nullopt;
    if (state == BoardState::Connected) {
        m_everLive = true;
        m_detail.clear();
        if (!m_awaySinceUs)
            return std::nullopt;
        const qint64 since = *std::exchange(m_awaySinceUs, std::nullopt);
        return Line{
            proto::Severity::Info,
            tr("%1 back at %2 after %3").arg(name, clockTimeText(nowUs), durationText(double(nowUs - since) / 1e6))};
    }
    if (!m_everLive)
        return std::nullopt;
    const QString detail = std::exchange(m_detail, QString());
    if (m_awaySinceUs) {
        // Silent first, and now its port went away as well.
        if (state != BoardState::Reconnecting || detail.isEmpty())
            return std::nullopt;
        return Line{proto::Severity::Warning,
                    withDetail(tr("%1 (away since %2): its port went away too; the station reconnects by itself")
                                   .arg(name, clockTimeText(*m_awaySinceUs)),
                               detail)};
    }
    switch (state) {
    case BoardState::Stale: {
        const qint64 since = lastFrameUs > 0 ? lastFrameUs : nowUs;
        m_awaySinceUs = since;
        return Line{proto::Severity::Warning,
                    tr("%1 lost at %2: no frames from it for %3, although its port is open; is it powered and "
                       "running?")
                        .arg(name, clockTimeText(since), durationText(double(nowUs - since) / 1e6))};
    }
    case BoardState::Reconnecting:
        m_awaySinceUs = nowUs;
        return Line{proto::Severity::Warning,
                    withDetail(tr("%1 lost at %2: its port went away (unplugged?); the station reconnects by itself")
                                   .arg(name, clockTimeText(nowUs)),
                               detail)};
    case BoardState::Closed:
    case BoardState::Incompatible:
        // Closed by the user, or said by the version check: nothing to add,
        // but a return says how long it was away.
        m_awaySinceUs = nowUs;
        return std::nullopt;
    case BoardState::Connecting:
    case BoardState::Handshaking:
    case BoardState::Connected:
    case BoardState::Replaying:
        break;
    }
    // Handshaking: a reboot, which the pipeline says itself; the board is
    // back within a second, or goes stale.
    return std::nullopt;
}

} // namespace reloki
