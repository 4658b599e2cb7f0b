#include "MonitorCommand.h"

#include "BoardSession.h"
#include "CliCommon.h"
#include "SerialLink.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTimer>

#include <atomic>
#include <cstdio>
#include <map>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("monitor");

struct NeighbourStats {
    std::uint64_t rpp = 0;
    std::uint64_t rangeCount = 0;
    double rangeSum = 0.0;
    std::uint64_t bearingOk = 0;
    qint64 firstHostUs = 0;
    qint64 lastHostUs = 0;

    double rateHz() const
    {
        const double span = static_cast<double>(lastHostUs - firstHostUs) / 1e6;
        return rpp >= 2 && span > 0.0 ? static_cast<double>(rpp - 1) / span : 0.0;
    }
};

class Monitor : public QObject {
public:
    Monitor(const SerialLinkSettings &settings, double durationS, bool json, const std::atomic<bool> &stopRequested)
        : m_session(std::make_unique<SerialLink>(settings)), m_durationS(durationS), m_json(json),
          m_stopRequested(stopRequested)
    {
        connect(&m_session, &BoardSession::frameReceived, this, [this](const BoardFrame &frame) { onFrame(frame); });
        connect(&m_session, &BoardSession::errorOccurred, this, [this](const QString &message) {
            m_errors.append(message);
            std::fprintf(stderr, "reloki monitor: %s\n", message.toLocal8Bit().constData());
        });
        connect(&m_session, &BoardSession::warning, this, [](const QString &message) {
            std::fprintf(stderr, "reloki monitor: %s\n", message.toLocal8Bit().constData());
        });
        connect(&m_session, &BoardSession::stateChanged, this, [this](BoardState state) {
            if (state == BoardState::Incompatible)
                finish();
        });
        m_secondTimer.setInterval(1000);
        connect(&m_secondTimer, &QTimer::timeout, this, [this] { printSecond(); });
        m_pollTimer.setInterval(50);
        connect(&m_pollTimer, &QTimer::timeout, this, [this] {
            if (m_stopRequested.load() ||
                (m_durationS > 0 && static_cast<double>(m_clock.elapsed()) / 1000.0 >= m_durationS))
                finish();
        });
    }

    void start()
    {
        m_clock.start();
        m_session.start();
        m_secondTimer.start();
        m_pollTimer.start();
    }

    int exitCode() const { return m_session.counters().frames > 0 ? ExitOk : ExitDataError; }

private:
    void onFrame(const BoardFrame &frame)
    {
        const auto *rpp = std::get_if<proto::RppReport>(&frame.frame.message);
        if (!rpp)
            return;
        NeighbourStats &n = m_neighbours[rpp->sourceId];
        if (n.rpp == 0)
            n.firstHostUs = frame.hostTimeUs;
        n.lastHostUs = frame.hostTimeUs;
        ++n.rpp;
        if (rpp->twrOk) {
            n.rangeSum += rpp->rangeM;
            ++n.rangeCount;
        }
        if (rpp->boardStatus == proto::BoardBearingStatus::Ok)
            ++n.bearingOk;
    }

    void printSecond()
    {
        const proto::LinkCounters &c = m_session.counters();
        QString line = QStringLiteral("t=%1s %2 frames=%3 (+%4) crc=%5 resyncs=%6 gaps=%7 reboots=%8 reconnects=%9")
                           .arg((m_clock.elapsed() + 500) / 1000)
                           .arg(boardStateName(m_session.state()))
                           .arg(c.frames)
                           .arg(c.frames - m_framesAtLastLine)
                           .arg(c.crcErrors)
                           .arg(c.resyncs)
                           .arg(c.seqGaps)
                           .arg(c.reboots)
                           .arg(m_session.reconnects());
        for (const auto &[id, n] : m_neighbours)
            line += QStringLiteral(" | %1: %2 rpp %3 Hz").arg(id).arg(n.rpp).arg(n.rateHz(), 0, 'f', 1);
        m_framesAtLastLine = c.frames;
        std::printf("%s\n", line.toLocal8Bit().constData());
        std::fflush(stdout);
    }

    void finish()
    {
        if (m_finished)
            return;
        m_finished = true;
        m_secondTimer.stop();
        m_pollTimer.stop();
        const BoardState finalState = m_session.state();
        m_session.close();
        const proto::LinkCounters &c = m_session.counters();
        QJsonObject neighbours;
        for (const auto &[id, n] : m_neighbours) {
            neighbours.insert(QString::number(id),
                              QJsonObject{{QStringLiteral("rpp"), static_cast<qint64>(n.rpp)},
                                          {QStringLiteral("rate_hz"), n.rateHz()},
                                          {QStringLiteral("mean_range_m"),
                                           n.rangeCount ? n.rangeSum / static_cast<double>(n.rangeCount) : 0.0},
                                          {QStringLiteral("bearing_ok"), static_cast<qint64>(n.bearingOk)}});
        }
        QJsonObject byType;
        for (std::size_t type = 0; type < c.framesByType.size(); ++type) {
            if (c.framesByType[type])
                byType.insert(QString::fromUtf8(proto::messageTypeName(static_cast<std::uint8_t>(type)).data()),
                              static_cast<qint64>(c.framesByType[type]));
        }
        const auto &info = m_session.boardInfo();
        QJsonObject summary{
            {QStringLiteral("port"), m_session.linkDescription()},
            {QStringLiteral("state"), boardStateName(finalState)},
            {QStringLiteral("duration_s"), static_cast<double>(m_clock.elapsed()) / 1000.0},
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
            {QStringLiteral("reconnects"), m_session.reconnects()},
            {QStringLiteral("neighbours"), neighbours},
        };
        if (m_json) {
            std::printf("%s\n", QJsonDocument(summary).toJson(QJsonDocument::Compact).constData());
        } else {
            std::printf("summary: %s board %s: %lld frames, %lld crc errors, %lld resyncs, %lld missing, %lld reboots, "
                        "%d reconnects\n",
                        m_session.linkDescription().toLocal8Bit().constData(),
                        info ? QByteArray::number(info->boardId).constData() : "unknown",
                        static_cast<long long>(c.frames), static_cast<long long>(c.crcErrors),
                        static_cast<long long>(c.resyncs), static_cast<long long>(c.seqGaps),
                        static_cast<long long>(c.reboots), m_session.reconnects());
            for (const auto &[id, n] : m_neighbours)
                std::printf("  neighbour %u: %llu rpp, %.2f Hz, mean range %.3f m, %llu with bearing\n", id,
                            static_cast<unsigned long long>(n.rpp), n.rateHz(),
                            n.rangeCount ? n.rangeSum / static_cast<double>(n.rangeCount) : 0.0,
                            static_cast<unsigned long long>(n.bearingOk));
        }
        std::fflush(stdout);
        exitEventLoop(exitCode());
    }

    BoardSession m_session;
    double m_durationS;
    bool m_json;
    const std::atomic<bool> &m_stopRequested;
    QElapsedTimer m_clock;
    QTimer m_secondTimer;
    QTimer m_pollTimer;
    std::map<std::uint16_t, NeighbourStats> m_neighbours;
    QStringList m_errors;
    std::uint64_t m_framesAtLastLine = 0;
    bool m_finished = false;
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
    Monitor monitor(settings, duration, parser.isSet(jsonOption), installStopSignalHandlers());
    QTimer::singleShot(0, &monitor, [&monitor] { monitor.start(); });
    return QCoreApplication::exec();
}

} // namespace reloki::cli
