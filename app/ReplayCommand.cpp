#include "Commands.h"

#include "CliCommon.h"
#include "CommandOptions.h"
#include "ExportCommand.h"
#include "PipelineReplay.h"
#include "SessionReaderCsv.h"

#include <QCommandLineParser>
#include <QCoreApplication>

#include <atomic>
#include <cstdio>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("replay");

struct ReplaySetup {
    QString recording;
    QString output;
    /// --speed or --max; --config, --method and --correction.
    PipelineReplayOptions replay;
    QStringList inputs;   ///< every file read (the output may be none of them)
    bool verbose = false; ///< a damaged file's every problem
};

CommandOptions<ReplaySetup> replayOptions()
{
    CommandOptions<ReplaySetup> options(
        kCommand,
        QStringLiteral("Run a session recording through the station's pipeline and write its re-estimates as CSV."));
    options.argument(QStringLiteral("FILE.db"), QStringLiteral("The session recording."));
    const QCommandLineOption speed =
        makeOption("speed", QStringLiteral("Replay at X times real time, 0.1 to 10 (default 1)."), "X");
    const QCommandLineOption max = makeOption("max", QStringLiteral("Replay as fast as possible."));
    options.add({speed, max}, [speed, max](const QCommandLineParser &parser, ReplaySetup &setup) -> OptionCheck {
        if (parser.isSet(speed) && parser.isSet(max))
            return refuse(QStringLiteral("--speed and --max exclude each other"));
        if (parser.isSet(max))
            return std::nullopt; // as fast as possible
        if (!parser.isSet(speed)) {
            setup.replay.speed = 1.0;
            return std::nullopt;
        }
        setup.replay.speed = parseFiniteNumber(parser.value(speed));
        if (!setup.replay.speed || *setup.replay.speed < ReplayClock::kMinSpeed ||
            *setup.replay.speed > ReplayClock::kMaxSpeed)
            return refuse(QStringLiteral("--speed must be a number from 0.1 to 10, got '%1'").arg(parser.value(speed)));
        return std::nullopt;
    });
    const QCommandLineOption config =
        makeOption("config",
                   QStringLiteral("Re-estimate with this board config file's parameters (threshold, biases, array, "
                                  "method) instead of the recorded ones."),
                   "FILE.json");
    const QCommandLineOption method = makeOption(
        "method", QStringLiteral("Re-estimate with this incidence model (pdoa.incidence_model)."), "exact|paper");
    const QCommandLineOption correction = makeOption(
        "correction",
        QStringLiteral("Correct every station estimate with this direction-dependent correction table (reloki "
                       "correction learn)."),
        "TABLE.json");
    const QCommandLineOption csv = csvOption(QStringLiteral("the station's re-estimates"));
    options.add({config, method, correction});
    options.add(csv, [csv](const QCommandLineParser &parser, ReplaySetup &setup) -> OptionCheck {
        if (!parser.isSet(csv) || parser.value(csv).isEmpty())
            return refuse(QStringLiteral("--csv OUT.csv is required"));
        setup.output = parser.value(csv);
        return std::nullopt;
    });
    options.add(verboseOption(), readFlag(verboseOption(), &ReplaySetup::verbose));
    options.check([config, method, correction](const QCommandLineParser &parser, ReplaySetup &setup) -> OptionCheck {
        const Result<ReestimationOverrides> overrides =
            reestimationOverrides(parser.isSet(config) ? parser.value(config) : QString(),
                                  parser.isSet(method) ? parser.value(method) : QString(),
                                  parser.isSet(correction) ? parser.value(correction) : QString());
        if (!overrides)
            return refuse(overrides.error());
        for (const QString &warning : overrides->warnings)
            printError(kCommand, warning);
        setup.replay.overrides = overrides->values;
        setup.replay.correction = overrides->correction;
        if (OptionCheck refusal = readRecordingArgument(parser, setup.recording))
            return refusal;
        setup.inputs = {setup.recording, parser.value(config), parser.value(correction)};
        return std::nullopt;
    });
    return options;
}

// Writes the replay's estimates to the CSV and says what was replayed.
class ReplayPrinter : public QObject {
public:
    ReplayPrinter(std::unique_ptr<ReplayClock> clock, CsvOutput &output, const std::atomic<bool> &stopRequested)
        : m_replay(std::move(clock), stopRequested), m_output(output), m_stopRequested(stopRequested)
    {
        connect(&m_replay, &PipelineReplay::estimate, this, [this](const NeighbourSample &sample, int boardId) {
            m_output.writeLine(formatEstimateCsv(stationEstimateOf(sample, boardId)));
            ++m_estimates;
        });
        connect(&m_replay, &PipelineReplay::boardProblem, this,
                [](const QString &message) { printError(kCommand, message); });
        connect(&m_replay, &PipelineReplay::finished, this, [this] { finish(); });
        connect(&m_replay, &PipelineReplay::failed, this, [this](const QString &message) { fail(message); });
        connect(&m_replay, &PipelineReplay::correctionDoesNotFit, this,
                [this](const QString &board, const QString &problem) {
                    fail(QStringLiteral("--correction does not fit %1: %2").arg(board, problem));
                });
    }

    /// Nullopt once playing, else why not.
    std::optional<QString> start(const ReplaySetup &setup)
    {
        if (const std::optional<BoardRefusal> refusal = m_replay.addBoards(setup.replay))
            return QStringLiteral("--config: the station cannot re-estimate %1 with it: %2")
                .arg(refusal->board, refusal->problem);
        m_output.writeLine(kEstimateExportHeader);
        m_replay.play();
        return std::nullopt;
    }

private:
    void fail(const QString &error)
    {
        printError(kCommand, error + (m_output.toStdout() ? QString() : QStringLiteral("; nothing was written")));
        exitEventLoop(ExitDataError);
    }

    void finish()
    {
        if (const std::optional<QString> problem = m_output.commit()) {
            printError(kCommand, *problem);
            exitEventLoop(ExitDataError);
            return;
        }
        const ReplayClock &clock = m_replay.clock();
        const double recordedS = m_replay.replayedS();
        const double wallS = m_replay.wallS();
        const QString stopped = m_stopRequested.load()
                                    ? QStringLiteral("stopped at %1 of %2 s; ")
                                          .arg(recordedS, 0, 'f', 1)
                                          .arg(static_cast<double>(clock.durationUs()) / 1e6, 0, 'f', 1)
                                    : QString();
        const QString line = QStringLiteral("%1replayed %2 frames of %3 boards (%4 s of recording in %5 s, %6x "
                                            "real time): %7 station estimates")
                                 .arg(stopped)
                                 .arg(clock.framesDelivered())
                                 .arg(clock.boards().size())
                                 .arg(recordedS, 0, 'f', 1)
                                 .arg(wallS, 0, 'f', 2)
                                 .arg(wallS > 0 ? recordedS / wallS : 0.0, 0, 'f', 0)
                                 .arg(m_estimates);
        // Stdout carries the CSV when it goes there; the summary then goes to stderr.
        std::fprintf(m_output.toStdout() ? stderr : stdout, "%s%s\n", line.toLocal8Bit().constData(),
                     m_output.toStdout() ? "" : (QStringLiteral(" to ") + m_output.path()).toLocal8Bit().constData());
        exitEventLoop(ExitOk);
    }

    PipelineReplay m_replay;
    CsvOutput &m_output;
    const std::atomic<bool> &m_stopRequested;
    qint64 m_estimates = 0;
};

int runReplay(const ReplaySetup &setup)
{
    std::unique_ptr<ReplayClock> clock = openReplayClock(setup.recording, kCommand, setup.verbose);
    if (!clock)
        return ExitDataError;
    CsvOutput output;
    if (const std::optional<int> code = output.open(kCommand, QStringLiteral("--csv"), setup.output, setup.inputs))
        return *code;
    ReplayPrinter replay(std::move(clock), output, installStopSignalHandlers());
    if (const std::optional<QString> problem = replay.start(setup)) {
        printError(kCommand, *problem);
        return ExitUsageError;
    }
    return QCoreApplication::exec();
}

} // namespace

int runReplayCommand(const QStringList &arguments) { return replayOptions().run(arguments, runReplay); }

} // namespace reloki::cli
