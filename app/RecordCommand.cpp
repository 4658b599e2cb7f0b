#include "RecordCommand.h"

#include "CliCommon.h"
#include "Pipeline.h"
#include "Recorder.h"
#include "SerialLink.h"
#include "SimLink.h"
#include "SimOptions.h"
#include "StationState.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QTimer>

#include <atomic>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("record");

struct RecordSettings {
    QStringList ports;
    std::optional<sim::SimLinkSettings> simulation; ///< set with --simulate
    double durationS = 0.0;                         ///< 0: until SIGINT/SIGTERM
    QString output;
    bool force = false;
};

/// Nullopt to go on; else the exit code, the problem already reported.
std::optional<int> parseOptions(const QStringList &arguments, RecordSettings &settings)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Record every frame, measurement and estimate of the boards to one session file (docs/file-formats.md), "
        "until --duration or SIGINT/SIGTERM. Prints a summary line at the end."));
    const QCommandLineOption portOption(
        QStringLiteral("port"), QStringLiteral("Serial port of a board (repeat the option for several boards)."),
        QStringLiteral("PORT"));
    const QCommandLineOption simulateOption(
        QStringLiteral("simulate"),
        QStringLiteral("Record the in-process simulated boards of the scenario (every board, the receiver first)."));
    const QCommandLineOption durationOption(QStringLiteral("duration"),
                                            QStringLiteral("Stop after S seconds (default: until SIGINT/SIGTERM)."),
                                            QStringLiteral("S"));
    const QCommandLineOption outputOption(
        QStringLiteral("output"), QStringLiteral("The session file to create (required)."), QStringLiteral("FILE.db"));
    const QCommandLineOption forceOption(QStringLiteral("force"),
                                         QStringLiteral("Replace FILE.db when it exists (default: refuse)."));
    parser.addOptions({portOption, simulateOption, durationOption, outputOption, forceOption});
    const SimOptions simOptions;
    simOptions.addTo(parser);
    if (const std::optional<int> code = parseOptionsOnly(parser, arguments, kCommand))
        return *code;

    settings.ports = parser.values(portOption);
    const bool simulate = parser.isSet(simulateOption);
    if (simulate == !settings.ports.isEmpty())
        return usageError(kCommand, QStringLiteral("give either --port PORT (one or more) or --simulate"));
    for (const QString &port : settings.ports) {
        if (port.trimmed().isEmpty())
            return usageError(kCommand, QStringLiteral("--port needs a port name"));
    }
    if (!parser.isSet(outputOption) || parser.value(outputOption).trimmed().isEmpty())
        return usageError(kCommand, QStringLiteral("--output FILE.db is required"));
    settings.output = parser.value(outputOption);
    settings.force = parser.isSet(forceOption);
    if (parser.isSet(durationOption)) {
        if (const std::optional<std::string> problem =
                readNumberOption(parser, durationOption, true, settings.durationS))
            return usageError(kCommand, QString::fromStdString(*problem));
    }

    if (!simulate) {
        if (const std::optional<std::string> given = simOptions.firstGiven(parser))
            return usageError(kCommand, QString::fromStdString(*given) + QStringLiteral(" applies to --simulate only"));
        return std::nullopt;
    }
    Result<sim::ScenarioConfig> scenario = simOptions.scenario(parser);
    if (!scenario)
        return usageError(kCommand, QString::fromStdString(scenario.error()));
    Result<sim::FaultConfig> faults = simOptions.faults(parser);
    if (!faults)
        return usageError(kCommand, QString::fromStdString(faults.error()));
    settings.simulation = sim::SimLinkSettings{};
    settings.simulation->scenario = std::move(scenario).value();
    settings.simulation->faults = std::move(faults).value();
    return std::nullopt;
}

/// Runs the pipeline with the recording tap until the duration, a stop
/// signal or a recording error, then closes the file and says what it holds.
class RecordRun : public QObject {
public:
    RecordRun(const RecordSettings &settings, const std::atomic<bool> &stopRequested)
        : m_settings(settings), m_stopRequested(stopRequested)
    {
        connect(&m_recorder, &Recorder::failed, this, [this](const QString &message) {
            printError(kCommand, message);
            finish(QString());
        });
        m_pollTimer.setInterval(50);
        connect(&m_pollTimer, &QTimer::timeout, this, [this] {
            if (m_stopRequested.load())
                finish(QStringLiteral("user"));
            else if (m_settings.durationS > 0.0 &&
                     static_cast<double>(m_clock.elapsed()) / 1000.0 >= m_settings.durationS)
                finish(QStringLiteral("duration"));
        });
    }

    /// False when the file could not be created (reported).
    bool start()
    {
        RecorderOptions options;
        options.overwrite = m_settings.force;
        if (const std::optional<QString> problem = m_recorder.start(m_settings.output, options)) {
            const bool refusedToReplace = !m_settings.force && Recorder::canReplace(m_settings.output);
            printError(kCommand, refusedToReplace ? *problem + QStringLiteral(" (--force replaces it)") : *problem);
            return false;
        }
        m_pipeline.setRecorder(&m_recorder);
        if (m_settings.simulation) {
            // Every board of the scenario, the static receiver first, as
            // the station shows them.
            sim::SimLinkSettings board = *m_settings.simulation;
            const std::uint16_t receiver = board.scenario.defaultBoard();
            std::vector<std::uint16_t> ids{receiver};
            for (int id = 1; id <= board.scenario.boardCount(); ++id) {
                if (id != receiver)
                    ids.push_back(static_cast<std::uint16_t>(id));
            }
            for (const std::uint16_t id : ids) {
                board.boardId = id;
                addBoard(std::make_unique<sim::SimLink>(board));
            }
        } else {
            for (const QString &port : m_settings.ports) {
                SerialLinkSettings link;
                link.portName = port;
                addBoard(std::make_unique<SerialLink>(link));
            }
        }
        m_clock.start();
        m_pollTimer.start();
        return true;
    }

    int exitCode() const { return m_exitCode; }

private:
    void addBoard(std::unique_ptr<Link> link)
    {
        const int slot = m_pipeline.addBoard(std::move(link));
        BoardSession &session = m_pipeline.session(slot);
        connect(&session, &BoardSession::errorOccurred, this,
                [](const QString &message) { printError(kCommand, message); });
        connect(&session, &BoardSession::warning, this, [](const QString &message) { printError(kCommand, message); });
    }

    /// `reason` empty: the recording failed (already reported).
    void finish(const QString &reason)
    {
        if (m_finished)
            return;
        m_finished = true;
        m_pollTimer.stop();
        m_pipeline.setRecorder(nullptr);
        const bool closed = !reason.isEmpty() && m_recorder.stop(reason);
        m_pipeline.closeAll();
        const RecorderStats stats = m_recorder.stats();
        std::printf("%s %llu frames, %llu estimates from %d board%s in %.1f s to %s%s\n", closed ? "recorded" : "kept",
                    static_cast<unsigned long long>(stats.framesWritten),
                    static_cast<unsigned long long>(stats.estimatesWritten), m_pipeline.boardCount(),
                    m_pipeline.boardCount() == 1 ? "" : "s", stats.durationS,
                    m_settings.output.toLocal8Bit().constData(), closed ? "" : " (not closed cleanly)");
        std::fflush(stdout);
        if (closed && stats.framesWritten == 0)
            printError(kCommand, QStringLiteral("no frames were recorded: no board answered"));
        m_exitCode = closed && stats.framesWritten > 0 ? ExitOk : ExitDataError;
        exitEventLoop(m_exitCode);
    }

    const RecordSettings &m_settings;
    const std::atomic<bool> &m_stopRequested;
    StationState m_state;
    Pipeline m_pipeline{m_state};
    Recorder m_recorder;
    QTimer m_pollTimer;
    QElapsedTimer m_clock;
    int m_exitCode = ExitDataError;
    bool m_finished = false;
};

} // namespace

int runRecordCommand(const QStringList &arguments)
{
    RecordSettings settings;
    if (const std::optional<int> code = parseOptions(arguments, settings))
        return *code;
    RecordRun run(settings, installStopSignalHandlers());
    if (!run.start())
        return ExitDataError;
    QCoreApplication::exec();
    return run.exitCode();
}

} // namespace reloki::cli
