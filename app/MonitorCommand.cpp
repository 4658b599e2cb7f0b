#include "Commands.h"

#include "CliCommon.h"
#include "LinkMonitor.h"
#include "SerialLink.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTimer>

#include <atomic>
#include <cstdio>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("monitor");

// Prints what the link monitor counts: a line a second, then the summary.
class MonitorPrinter : public QObject {
public:
    MonitorPrinter(const SerialLinkSettings &settings, double durationS, bool json,
                   const std::atomic<bool> &stopRequested)
        : m_monitor(std::make_unique<SerialLink>(settings), durationS, stopRequested), m_json(json)
    {
        const BoardSession &session = m_monitor.session();
        const auto printProblem = [](const QString &message) {
            std::fprintf(stderr, "reloki monitor: %s\n", message.toLocal8Bit().constData());
        };
        connect(&session, &BoardSession::errorOccurred, this, printProblem);
        connect(&session, &BoardSession::warning, this, printProblem);
        connect(&m_monitor, &LinkMonitor::second, this, [this](qint64 elapsedMs) { printSecond(elapsedMs); });
        connect(&m_monitor, &LinkMonitor::finished, this, [this](BoardState finalState) { printSummary(finalState); });
    }

    void start() { m_monitor.start(); }

private:
    void printSecond(qint64 elapsedMs)
    {
        const BoardSession &session = m_monitor.session();
        const proto::LinkCounters &c = session.counters();
        QString line = QStringLiteral("t=%1s %2 frames=%3 (+%4) crc=%5 resyncs=%6 gaps=%7 reboots=%8 reconnects=%9")
                           .arg((elapsedMs + 500) / 1000)
                           .arg(boardStateName(session.state()))
                           .arg(c.frames)
                           .arg(c.frames - m_framesAtLastLine)
                           .arg(c.crcErrors)
                           .arg(c.resyncs)
                           .arg(c.seqGaps)
                           .arg(c.reboots)
                           .arg(session.reconnects());
        for (const auto &[id, n] : m_monitor.neighbours())
            line += QStringLiteral(" | %1: %2 rpp %3 Hz").arg(id).arg(n.rpp).arg(n.rateHz(), 0, 'f', 1);
        m_framesAtLastLine = c.frames;
        std::printf("%s\n", line.toLocal8Bit().constData());
        std::fflush(stdout);
    }

    void printSummary(BoardState finalState)
    {
        const BoardSession &session = m_monitor.session();
        const proto::LinkCounters &c = session.counters();
        QJsonObject neighbours;
        for (const auto &[id, n] : m_monitor.neighbours()) {
            neighbours.insert(QString::number(id),
                              QJsonObject{{QStringLiteral("rpp"), static_cast<qint64>(n.rpp)},
                                          {QStringLiteral("rate_hz"), n.rateHz()},
                                          {QStringLiteral("mean_range_m"), n.meanRangeM()},
                                          {QStringLiteral("bearing_ok"), static_cast<qint64>(n.bearingOk)}});
        }
        QJsonObject byType;
        for (std::size_t type = 0; type < c.framesByType.size(); ++type) {
            if (c.framesByType[type])
                byType.insert(QString::fromUtf8(proto::messageTypeName(static_cast<std::uint8_t>(type)).data()),
                              static_cast<qint64>(c.framesByType[type]));
        }
        const auto &info = session.boardInfo();
        QJsonObject summary{
            {QStringLiteral("port"), session.linkDescription()},
            {QStringLiteral("state"), boardStateName(finalState)},
            {QStringLiteral("duration_s"), static_cast<double>(m_monitor.elapsedMs()) / 1000.0},
            {QStringLiteral("board_id"), info ? QJsonValue(info->boardId) : QJsonValue()},
            {QStringLiteral("usb_serial"), info ? QJsonValue(QString::fromStdString(info->usbSerial)) : QJsonValue()},
            {QStringLiteral("bytes"), static_cast<qint64>(c.bytes)},
            {QStringLiteral("frames"), static_cast<qint64>(c.frames)},
            {QStringLiteral("frames_by_type"), byType},
            {QStringLiteral("crc_errors"), static_cast<qint64>(c.crcErrors)},
            {QStringLiteral("resyncs"), static_cast<qint64>(c.resyncs)},
            {QStringLiteral("dropped_bytes"), static_cast<qint64>(c.droppedBytes)},
            {QStringLiteral("oversize_frames"), static_cast<qint64>(c.oversizeFrames)},
            {QStringLiteral("unknown_types"), static_cast<qint64>(c.unknownTypes)},
            {QStringLiteral("malformed"), static_cast<qint64>(c.malformed)},
            {QStringLiteral("seq_gaps"), static_cast<qint64>(c.seqGaps)},
            {QStringLiteral("reboots"), static_cast<qint64>(c.reboots)},
            {QStringLiteral("reconnects"), session.reconnects()},
            {QStringLiteral("neighbours"), neighbours},
        };
        if (m_json) {
            std::printf("%s\n", QJsonDocument(summary).toJson(QJsonDocument::Compact).constData());
        } else {
            std::printf("summary: %s board %s: %lld frames, %lld crc errors, %lld resyncs, %lld missing, %lld reboots, "
                        "%d reconnects\n",
                        session.linkDescription().toLocal8Bit().constData(),
                        info ? QByteArray::number(info->boardId).constData() : "unknown",
                        static_cast<long long>(c.frames), static_cast<long long>(c.crcErrors),
                        static_cast<long long>(c.resyncs), static_cast<long long>(c.seqGaps),
                        static_cast<long long>(c.reboots), session.reconnects());
            for (const auto &[id, n] : m_monitor.neighbours())
                std::printf("  neighbour %u: %llu rpp, %.2f Hz, mean range %.3f m, %llu with bearing\n", id,
                            static_cast<unsigned long long>(n.rpp), n.rateHz(), n.meanRangeM(),
                            static_cast<unsigned long long>(n.bearingOk));
        }
        std::fflush(stdout);
        exitEventLoop(m_monitor.heardBoard() ? ExitOk : ExitDataError);
    }

    LinkMonitor m_monitor;
    bool m_json;
    std::uint64_t m_framesAtLastLine = 0;
};

} // namespace

int runMonitorCommand(const QStringList &arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral("Connect to a board and print its link statistics."));
    const QCommandLineOption portOption(QStringLiteral("port"), QStringLiteral("Serial port or path of the board."),
                                        QStringLiteral("PORT"));
    const QCommandLineOption durationOption(QStringLiteral("duration"),
                                            QStringLiteral("Stop after S seconds (default: until interrupted)."),
                                            QStringLiteral("S"));
    const QCommandLineOption jsonOption(QStringLiteral("json"),
                                        QStringLiteral("Print the summary as one JSON object."));
    parser.addOptions({portOption, durationOption, jsonOption});
    if (const std::optional<int> code = parseOptionsOnly(parser, arguments, kCommand))
        return *code;
    if (!parser.isSet(portOption) || parser.value(portOption).isEmpty()) {
        printError(kCommand, QStringLiteral("--port PORT is required"));
        return ExitUsageError;
    }
    double duration = 0.0;
    if (parser.isSet(durationOption)) {
        const std::optional<double> value = parseFiniteNumber(parser.value(durationOption));
        duration = value.value_or(0.0);
        if (!(duration > 0.0) || duration > 1e9) {
            printError(kCommand, QStringLiteral("--duration must be a positive number of seconds, got '%1'")
                                     .arg(parser.value(durationOption)));
            return ExitUsageError;
        }
    }

    SerialLinkSettings settings;
    settings.portName = parser.value(portOption);
    MonitorPrinter monitor(settings, duration, parser.isSet(jsonOption), installStopSignalHandlers());
    QTimer::singleShot(0, &monitor, [&monitor] { monitor.start(); });
    return QCoreApplication::exec();
}

} // namespace reloki::cli
