#include "Commands.h"

#include "CliCommon.h"
#include "CommandOptions.h"
#include "ExportCommand.h"
#include "SessionReader.h"

#include <QCommandLineParser>
#include <QDateTime>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cstdio>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("info");

QJsonObject countsObject(const std::map<std::string, qint64> &counts)
{
    QJsonObject object;
    for (const auto &[key, count] : counts)
        object.insert(QString::fromStdString(key), count);
    return object;
}

// "board_info 3, rpp_report 1075"
QString countsText(const std::map<std::string, qint64> &counts)
{
    QStringList parts;
    for (const auto &[key, count] : counts)
        parts.append(QStringLiteral("%1 %2").arg(QString::fromStdString(key)).arg(count));
    return parts.join(QStringLiteral(", "));
}

QJsonValue textOrNull(const QString &text) { return text.isEmpty() ? QJsonValue() : QJsonValue(text); }

QString utcText(qint64 hostUs)
{
    return QDateTime::fromMSecsSinceEpoch(hostUs / 1000, Qt::UTC).toString(Qt::ISODateWithMs);
}

QJsonValue timeOrNull(const std::optional<qint64> &hostUs) { return hostUs ? QJsonValue(*hostUs) : QJsonValue(); }

QJsonArray linkGapsJson(const std::vector<SessionLinkGap> &gaps)
{
    QJsonArray list;
    for (const SessionLinkGap &gap : gaps) {
        const std::optional<double> duration = gap.durationS();
        list.append(QJsonObject{{QStringLiteral("slot"), gap.slot},
                                {QStringLiteral("board_id"), gap.boardId ? QJsonValue(*gap.boardId) : QJsonValue()},
                                {QStringLiteral("lost_host_us"), timeOrNull(gap.lostUs)},
                                {QStringLiteral("back_host_us"), timeOrNull(gap.backUs)},
                                {QStringLiteral("duration_s"), duration ? QJsonValue(*duration) : QJsonValue()}});
    }
    return list;
}

// "2 (slot 0: 1.052 s at 2026-12-14T11:02:03.125Z; slot 0: lost at ..., not back when the recording stopped)"
QString linkGapsText(const std::vector<SessionLinkGap> &gaps)
{
    QStringList parts;
    for (const SessionLinkGap &gap : gaps) {
        QString part = QStringLiteral("slot %1: ").arg(gap.slot);
        if (const std::optional<double> duration = gap.durationS())
            part += QStringLiteral("%1 s from %2").arg(*duration, 0, 'f', 3).arg(utcText(*gap.lostUs));
        else if (gap.lostUs)
            part += QStringLiteral("lost at %1, not back when the recording stopped").arg(utcText(*gap.lostUs));
        else
            part += QStringLiteral("back at %1, lost before the recording started").arg(utcText(*gap.backUs));
        parts.append(part);
    }
    return parts.isEmpty() ? QStringLiteral("0")
                           : QStringLiteral("%1 (%2)").arg(gaps.size()).arg(parts.join(QStringLiteral("; ")));
}

QJsonObject summaryJson(const QString &path, const SessionSummary &summary, const std::vector<SessionLinkGap> &gaps)
{
    QJsonArray boardIds;
    QJsonArray slotList;
    for (const SessionBoard &board : summary.boards) {
        const QJsonValue id = board.boardId ? QJsonValue(*board.boardId) : QJsonValue();
        boardIds.append(id);
        slotList.append(QJsonObject{{QStringLiteral("slot"), board.slot},
                                    {QStringLiteral("board_id"), id},
                                    {QStringLiteral("usb_serial"), textOrNull(board.usbSerial)},
                                    {QStringLiteral("link"), board.link},
                                    {QStringLiteral("first_host_us"), board.firstHostUs}});
    }
    return QJsonObject{
        {QStringLiteral("file"), path},
        {QStringLiteral("schema_version"), summary.schemaVersion},
        {QStringLiteral("application"), textOrNull(summary.application)},
        {QStringLiteral("created_utc"), textOrNull(summary.createdUtc)},
        {QStringLiteral("closed_utc"), textOrNull(summary.closedUtc)},
        {QStringLiteral("stop_reason"), textOrNull(summary.stopReason)},
        {QStringLiteral("complete"), summary.complete()},
        {QStringLiteral("boards"), boardIds},
        {QStringLiteral("slots"), slotList},
        {QStringLiteral("first_host_us"), summary.firstHostUs},
        {QStringLiteral("last_host_us"), summary.lastHostUs},
        {QStringLiteral("duration_s"), summary.durationS},
        {QStringLiteral("frames"), summary.frames},
        {QStringLiteral("frames_by_type"), countsObject(summary.framesByType)},
        {QStringLiteral("estimates"), summary.estimates},
        {QStringLiteral("estimates_by_source"), countsObject(summary.estimatesBySource)},
        {QStringLiteral("measurements"), summary.measurements},
        {QStringLiteral("markers"), summary.markers},
        {QStringLiteral("markers_by_kind"), countsObject(summary.markersByKind)},
        {QStringLiteral("link_gaps"), linkGapsJson(gaps)},
        {QStringLiteral("board_info_snapshots"), summary.boardInfoSnapshots},
        {QStringLiteral("parameter_snapshots"), summary.parameterSnapshots},
    };
}

void printSummary(const QString &path, const SessionSummary &summary, const std::vector<SessionLinkGap> &gaps)
{
    QStringList lines;
    lines.append(QStringLiteral("%1: session recording, schema %2, %3")
                     .arg(path)
                     .arg(summary.schemaVersion)
                     .arg(summary.complete() ? QStringLiteral("complete") : QStringLiteral("incomplete")));
    const auto row = [&](const char *name, const QString &value) {
        lines.append(QStringLiteral("  %1 %2").arg(QString::fromLatin1(name), -13).arg(value));
    };
    if (!summary.application.isEmpty())
        row("application", summary.application);
    if (!summary.createdUtc.isEmpty())
        row("created", summary.createdUtc);
    if (summary.complete())
        row("closed", summary.closedUtc +
                          (summary.stopReason.isEmpty() ? QString() : QStringLiteral(" (%1)").arg(summary.stopReason)));
    else
        row("closed", QStringLiteral("not closed cleanly (killed, or stopped by an error%1): it holds everything "
                                     "up to its last committed batch")
                          .arg(summary.stopReason.isEmpty() ? QString() : QStringLiteral(": ") + summary.stopReason));
    row("duration", summary.frames > 0 ? QStringLiteral("%1 s, from %2 to %3")
                                             .arg(summary.durationS, 0, 'f', 3)
                                             .arg(utcText(summary.firstHostUs), utcText(summary.lastHostUs))
                                       : QStringLiteral("0 s (no frames)"));
    QStringList boards;
    for (const SessionBoard &board : summary.boards) {
        QString text = QStringLiteral("slot %1: board %2")
                           .arg(board.slot)
                           .arg(board.boardId ? QString::number(*board.boardId) : QStringLiteral("unknown"));
        QStringList details;
        if (!board.usbSerial.isEmpty())
            details.append(board.usbSerial);
        if (!board.link.isEmpty())
            details.append(board.link);
        if (!details.isEmpty())
            text += QStringLiteral(" (%1)").arg(details.join(QStringLiteral(", ")));
        boards.append(text);
    }
    row("boards", QStringLiteral("%1%2")
                      .arg(summary.boards.size())
                      .arg(boards.isEmpty() ? QString() : QStringLiteral(": ") + boards.join(QStringLiteral("; "))));
    const auto counted = [&](const char *name, qint64 total, const std::map<std::string, qint64> &counts) {
        row(name,
            counts.empty() ? QString::number(total) : QStringLiteral("%1 (%2)").arg(total).arg(countsText(counts)));
    };
    counted("frames", summary.frames, summary.framesByType);
    counted("estimates", summary.estimates, summary.estimatesBySource);
    row("measurements", QStringLiteral("%1 antenna rows").arg(summary.measurements));
    counted("markers", summary.markers, summary.markersByKind);
    row("link gaps", linkGapsText(gaps));
    row("snapshots",
        QStringLiteral("%1 board info, %2 parameter").arg(summary.boardInfoSnapshots).arg(summary.parameterSnapshots));
    std::printf("%s\n", lines.join(QLatin1Char('\n')).toLocal8Bit().constData());
}

struct InfoSettings {
    QString recording;
    bool json = false;
    bool verbose = false;
};

CommandOptions<InfoSettings> infoOptions()
{
    CommandOptions<InfoSettings> options(kCommand, QStringLiteral("What a session recording holds."));
    options.argument(QStringLiteral("FILE.db"), QStringLiteral("The session recording."));
    const QCommandLineOption json = jsonOption(QStringLiteral("Print one JSON object."));
    options.add(json, readFlag(json, &InfoSettings::json));
    options.add(verboseOption(), readFlag(verboseOption(), &InfoSettings::verbose));
    options.check([](const QCommandLineParser &parser, InfoSettings &settings) -> OptionCheck {
        return readRecordingArgument(parser, settings.recording);
    });
    return options;
}

int printInfo(const InfoSettings &settings)
{
    Result<std::unique_ptr<SessionReader>> opened = openIntactRecording(settings.recording, kCommand, settings.verbose);
    if (!opened)
        return ExitDataError;
    SessionReader &reader = **opened;
    const Result<SessionSummary> summary = reader.summary();
    if (!summary) {
        printError(kCommand, QString::fromStdString(summary.error()));
        return ExitDataError;
    }
    const Result<std::vector<SessionLinkGap>> gaps = reader.linkGaps();
    if (!gaps) {
        printError(kCommand, QString::fromStdString(gaps.error()));
        return ExitDataError;
    }
    if (settings.json)
        std::printf(
            "%s\n",
            QJsonDocument(summaryJson(reader.path(), *summary, *gaps)).toJson(QJsonDocument::Compact).constData());
    else
        printSummary(reader.path(), *summary, *gaps);
    return ExitOk;
}

} // namespace

int runInfoCommand(const QStringList &arguments) { return infoOptions().run(arguments, printInfo); }

} // namespace reloki::cli
