#include "Commands.h"

#include "CliCommon.h"
#include "CliRecording.h"
#include "PipelineRecording.h"
#include "RunLimit.h"
#include "SerialLink.h"
#include "SimLink.h"
#include "SimOptions.h"

#include <QCommandLineParser>

#include <atomic>
#include <cstdio>
#include <memory>
#include <optional>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("record");

struct RecordSettings {
    QStringList ports;
    bool simulate = false;
    std::optional<sim::SimLinkSettings> simulation; ///< set with --simulate
    double durationS = 0.0;                         ///< 0: until SIGINT/SIGTERM
    QString output;
    bool force = false;
};

CommandOptions<RecordSettings> recordOptions()
{
    const QCommandLineOption port =
        makeOption("port", QStringLiteral("Serial port of a board (repeat the option for several boards)."), "PORT");
    const QCommandLineOption simulate = simulateOption(
        QStringLiteral("Record the in-process simulated boards of the scenario (every board, the receiver first)."));
    const QCommandLineOption duration =
        makeOption("duration", QStringLiteral("Stop after S seconds (default: until SIGINT/SIGTERM)."), "S");

    CommandOptions<RecordSettings> options(
        kCommand,
        QStringLiteral("Record every frame, measurement and estimate of the boards to one session file "
                       "(docs/file-formats.md), until --duration or SIGINT/SIGTERM. Prints a summary line at the "
                       "end."));
    options.add({port, simulate}, [port, simulate](const QCommandLineParser &parser, RecordSettings &settings) {
        settings.ports = parser.values(port);
        settings.simulate = parser.isSet(simulate);
        if (settings.simulate == !settings.ports.isEmpty())
            return refuse(QStringLiteral("give either --port PORT (one or more) or --simulate"));
        for (const QString &name : settings.ports) {
            if (name.trimmed().isEmpty())
                return refuse(QStringLiteral("--port needs a port name"));
        }
        return OptionCheck();
    });
    options.add(duration, [duration](const QCommandLineParser &parser, RecordSettings &settings) -> OptionCheck {
        if (!parser.isSet(duration))
            return std::nullopt;
        return readNumber<RecordSettings>(duration, true,
                                          [](RecordSettings &s) -> double & { return s.durationS; })(parser, settings);
    });
    addRecordingFile(options);
    addSimOptions(
        options,
        [](const SimOptions &simOptions, const QCommandLineParser &parser, RecordSettings &settings) -> OptionCheck {
            if (!settings.simulate) {
                if (const std::optional<std::string> given = simOptions.firstGiven(parser))
                    return refuse(QString::fromStdString(*given) + QStringLiteral(" applies to --simulate only"));
                return std::nullopt;
            }
            Result<sim::ScenarioConfig> scenario = simOptions.scenario(parser);
            if (!scenario)
                return refuse(scenario.error());
            Result<sim::FaultConfig> faults = simOptions.faults(parser);
            if (!faults)
                return refuse(faults.error());
            settings.simulation = sim::SimLinkSettings{};
            settings.simulation->scenario = std::move(scenario).value();
            settings.simulation->faults = std::move(faults).value();
            return std::nullopt;
        });
    return options;
}

/// Runs the pipeline with the recording tap until the duration, a stop
/// signal or a recording error, then closes the file and says what it holds.
class RecordRun : public QObject {
public:
    RecordRun(const RecordSettings &settings, const std::atomic<bool> &stopRequested)
        : m_settings(settings),
          m_limit(stopRequested, settings.durationS, [this](const QString &reason) { finish(reason); })
    {
        connect(&m_recording, &PipelineRecording::boardProblem, this,
                [](const QString &message) { printError(kCommand, message); });
        connect(&m_recording, &PipelineRecording::failed, this, [this](const QString &message) {
            printError(kCommand, message);
            finish(QString());
        });
    }

    /// False when the file could not be created (reported).
    bool start()
    {
        RecorderOptions options;
        options.overwrite = m_settings.force;
        if (const std::optional<RecordingRefusal> refusal = m_recording.start(m_settings.output, options)) {
            printRefusal(kCommand, *refusal);
            return false;
        }
        if (m_settings.simulation) {
            // The boards of the scenario as the station shows them.
            sim::SimLinkSettings board = *m_settings.simulation;
            for (const std::uint16_t id : board.scenario.stationBoards()) {
                board.boardId = id;
                m_recording.addBoard(std::make_unique<sim::SimLink>(board));
            }
        } else {
            for (const QString &port : m_settings.ports) {
                SerialLinkSettings link;
                link.portName = port;
                m_recording.addBoard(std::make_unique<SerialLink>(link));
            }
        }
        m_limit.start();
        return true;
    }

    int exitCode() const { return m_exitCode; }

private:
    /// `reason` empty: the recording failed (already reported).
    void finish(const QString &reason)
    {
        if (m_finished)
            return;
        m_finished = true;
        m_limit.stop();
        const bool closed = m_recording.finish(reason);
        const RecorderStats stats = m_recording.stats();
        const int boards = m_recording.pipeline().boardCount();
        std::printf("%s %llu frames, %llu estimates from %d board%s in %.1f s to %s%s\n", closed ? "recorded" : "kept",
                    static_cast<unsigned long long>(stats.framesWritten),
                    static_cast<unsigned long long>(stats.estimatesWritten), boards, boards == 1 ? "" : "s",
                    stats.durationS, m_settings.output.toLocal8Bit().constData(),
                    closed ? "" : " (not closed cleanly)");
        std::fflush(stdout);
        if (closed && stats.framesWritten == 0)
            printError(kCommand, QStringLiteral("no frames were recorded: no board answered"));
        m_exitCode = closed && stats.framesWritten > 0 ? ExitOk : ExitDataError;
        exitEventLoop(m_exitCode);
    }

    const RecordSettings &m_settings;
    PipelineRecording m_recording;
    RunLimit m_limit;
    int m_exitCode = ExitDataError;
    bool m_finished = false;
};

} // namespace

int runRecordCommand(const QStringList &arguments)
{
    return recordOptions().run(arguments, [](const RecordSettings &settings) {
        RecordRun run(settings, installStopSignalHandlers());
        return execRecording(run);
    });
}

} // namespace reloki::cli
