#include "ReplayMarkers.h"

#include "SessionSchema.h"

#include <QStringList>

#include <algorithm>
#include <map>

namespace reloki {

namespace {

QString boardName(const SessionMarker &marker)
{
    return marker.boardId ? QStringLiteral("board %1").arg(*marker.boardId) : QStringLiteral("a board");
}

/// "cell 12: pan 15°, tilt -30°, 2.50 m", with what the row holds.
QString cellText(const SessionMarker &marker)
{
    QStringList parts;
    if (marker.panDeg)
        parts << QStringLiteral("pan %1\u00b0").arg(*marker.panDeg, 0, 'f', 0);
    if (marker.tiltDeg)
        parts << QStringLiteral("tilt %1\u00b0").arg(*marker.tiltDeg, 0, 'f', 0);
    if (marker.trueRangeM)
        parts << QStringLiteral("%1 m").arg(*marker.trueRangeM, 0, 'f', 2);
    const QString cell = marker.cellIndex ? QStringLiteral("cell %1").arg(*marker.cellIndex) : QStringLiteral("a cell");
    return parts.isEmpty() ? cell : cell + QStringLiteral(": ") + parts.join(QStringLiteral(", "));
}

} // namespace

QString markerTitle(const SessionMarker &marker)
{
    const QString note = QString::fromStdString(marker.note);
    const std::string &kind = marker.kind;
    if (kind == session::kMarkerUser) {
        const QString text = note.isEmpty() ? QStringLiteral("a marker without a note") : note;
        return marker.boardId ? QStringLiteral("%1 (%2)").arg(text, boardName(marker)) : text;
    }
    if (kind == session::kMarkerSweepCell)
        return QStringLiteral("%1 at sweep %2").arg(boardName(marker), cellText(marker));
    if (kind == session::kMarkerRigCell)
        return QStringLiteral("rig set for %1, %2").arg(boardName(marker), cellText(marker));
    if (kind == session::kMarkerSweepCellEnd)
        return QStringLiteral("%1 done with %2").arg(boardName(marker), cellText(marker));
    if (kind == session::kMarkerSweepPlan)
        return QStringLiteral("sweep plan of %1").arg(boardName(marker));
    const QString link = note.isEmpty() ? QString() : QStringLiteral(" (%1)").arg(note);
    if (kind == session::kMarkerLinkLost)
        return QStringLiteral("%1's link lost%2").arg(boardName(marker), link);
    if (kind == session::kMarkerLinkBack)
        return QStringLiteral("%1's link back%2").arg(boardName(marker), link);
    return QStringLiteral("%1 marker%2")
        .arg(QString::fromStdString(kind), note.isEmpty() ? QString() : QStringLiteral(": ") + note);
}

QString recordingSecondsText(qint64 us) { return QString::number(static_cast<double>(us) / 1e6, 'f', 1); }

QString markerKindCounts(const std::vector<SessionMarker> &markers)
{
    static const std::map<std::string, std::pair<const char *, const char *>> names{
        {session::kMarkerUser, {"note", "notes"}},
        {session::kMarkerSweepCell, {"sweep cell", "sweep cells"}},
        {session::kMarkerRigCell, {"rig cell", "rig cells"}},
        {session::kMarkerSweepCellEnd, {"cell end", "cell ends"}},
        {session::kMarkerSweepPlan, {"sweep plan", "sweep plans"}},
        {session::kMarkerLinkLost, {"link lost", "links lost"}},
        {session::kMarkerLinkBack, {"link back", "links back"}},
    };
    std::map<std::string, int> counts;
    for (const SessionMarker &marker : markers)
        ++counts[marker.kind];
    QStringList parts;
    for (const auto &[kind, count] : counts) {
        const auto name = names.find(kind);
        const QString word = name == names.end()
                                 ? QString::fromStdString(kind)
                                 : QString::fromLatin1(count == 1 ? name->second.first : name->second.second);
        parts << QStringLiteral("%1 %2").arg(count).arg(word);
    }
    return parts.join(QStringLiteral(", "));
}

MarkerCursor::MarkerCursor(std::vector<SessionMarker> markers) : m_markers(std::move(markers)) {}

std::vector<const SessionMarker *> MarkerCursor::advanceTo(qint64 positionUs)
{
    std::vector<const SessionMarker *> passed;
    for (; m_next < m_markers.size() && m_markers[m_next].hostUs <= positionUs; ++m_next)
        passed.push_back(&m_markers[m_next]);
    return passed;
}

void MarkerCursor::jumpTo(qint64 positionUs)
{
    m_next = static_cast<std::size_t>(
        std::lower_bound(m_markers.begin(), m_markers.end(), positionUs,
                         [](const SessionMarker &marker, qint64 us) { return marker.hostUs < us; }) -
        m_markers.begin());
}

} // namespace reloki
