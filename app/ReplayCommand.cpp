#include "ReplayCommand.h"

#include "CliCommon.h"
#include "CommandOptions.h"
#include "ExportCommand.h"
#include "Pipeline.h"
#include "ReplayLink.h"
#include "SessionReaderCsv.h"
#include "StationState.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QTimer>

#include <atomic>
#include <cstdio>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("replay");

struct ReplaySetup {
    QString recording;
    QString output;
    std::optional<double> speed; ///< nullopt: as fast as possible
    /// Parameters that win over the recorded boards' own (--config, --method).
    ParameterValues overrides;
    std::shared_ptr<const CorrectionTable> correction; ///< --correction; nullptr: none
    QStringList inputs;                                ///< every file read (the output may be none of them)
    bool verbose = false;                              ///< a damaged file's every problem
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
            setup.speed = 1.0;
            return std::nullopt;
        }
        setup.speed = parseFiniteNumber(parser.value(speed));
        if (!setup.speed || *setup.speed < ReplayClock::kMinSpeed || *setup.speed > ReplayClock::kMaxSpeed)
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
    const QCommandLineOption csv =
        makeOption("csv", QStringLiteral("Write the station's re-estimates to OUT.csv ('-' for stdout)."), "OUT.csv");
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
        setup.overrides = overrides->values;
        setup.correction = overrides->correction;
        if (OptionCheck refusal = readRecordingArgument(parser, setup.recording))
            return refusal;
        setup.inputs = {setup.recording, parser.value(config), parser.value(correction)};
        return std::nullopt;
    });
    return options;
}

// The recording's boards through one pipeline, each estimate to the CSV.
class HeadlessReplay : public QObject {
public:
    HeadlessReplay(std::unique_ptr<ReplayClock> clock, const ReplaySetup &setup, CsvOutput &output,
                   const std::atomic<bool> &stopRequested)
        : m_clock(std::move(clock)), m_setup(setup), m_output(output), m_stopRequested(stopRequested)
    {
        connect(&m_pipeline, &Pipeline::sampleAdded, this, [this](const NeighbourSample &sample) { onSample(sample); });
        connect(m_clock.get(), &ReplayClock::finished, this, [this] { finish(ExitOk, {}); });
        connect(m_clock.get(), &ReplayClock::errorOccurred, this,
                [this](const QString &message) { finish(ExitDataError, message); });
        m_stopPoll.setInterval(100);
        connect(&m_stopPoll, &QTimer::timeout, this, [this] {
            if (m_stopRequested.load())
                finish(ExitOk, {});
        });
    }

    /// Nullopt once playing, else why not.
    std::optional<QString> start()
    {
        for (const SessionBoard &board : m_clock->boards()) {
            const int slot = m_pipeline.addBoard(m_clock->createLink(board.slot));
            connect(&m_pipeline.session(slot), &BoardSession::errorOccurred, this,
                    [](const QString &message) { printError(kCommand, message); });
            if (!m_setup.overrides.empty() && !m_pipeline.setParameterOverrides(slot, m_setup.overrides))
                return QStringLiteral("--config: the station cannot re-estimate board slot %1 with it: %2")
                    .arg(slot)
                    .arg(QString::fromStdString(m_pipeline.estimator(slot).lastError()));
            m_pipeline.setCorrection(slot, m_setup.correction);
        }
        m_output.writeLine(kEstimateExportHeader);
        if (m_setup.speed)
            m_clock->setSpeed(*m_setup.speed);
        else
            m_clock->setAsFastAsPossible(true);
        m_wall.start();
        m_stopPoll.start();
        m_clock->play();
        return std::nullopt;
    }

private:
    void onSample(const NeighbourSample &sample)
    {
        if (m_finished)
            return;
        if (const std::optional<std::string> &problem = m_pipeline.estimator(sample.slot).correctionProblem()) {
            finish(ExitDataError, QStringLiteral("--correction does not fit board slot %1: %2")
                                      .arg(sample.slot)
                                      .arg(QString::fromStdString(*problem)));
            return;
        }
        const std::optional<proto::BoardInfo> &info = m_pipeline.session(sample.slot).boardInfo();
        m_output.writeLine(formatEstimateCsv(stationEstimateOf(sample, info ? info->boardId : 0)));
        ++m_estimates;
    }

    void finish(int code, const QString &error)
    {
        if (m_finished)
            return;
        m_finished = true;
        m_stopPoll.stop();
        m_clock->pause();
        m_pipeline.closeAll();
        if (code == ExitOk) {
            if (const std::optional<QString> problem = m_output.commit()) {
                printError(kCommand, *problem);
                code = ExitDataError;
            }
        } else {
            printError(kCommand, error + (m_output.toStdout() ? QString() : QStringLiteral("; nothing was written")));
        }
        if (code == ExitOk) {
            // In doubles: a damaged file's times may lie at the ends of their range.
            const double recordedS =
                (static_cast<double>(m_clock->positionUs()) - static_cast<double>(m_clock->startUs())) / 1e6;
            const double wallS = static_cast<double>(m_wall.nsecsElapsed()) / 1e9;
            const QString stopped = m_stopRequested.load()
                                        ? QStringLiteral("stopped at %1 of %2 s; ")
                                              .arg(recordedS, 0, 'f', 1)
                                              .arg(static_cast<double>(m_clock->durationUs()) / 1e6, 0, 'f', 1)
                                        : QString();
            const QString line = QStringLiteral("%1replayed %2 frames of %3 boards (%4 s of recording in %5 s, %6x "
                                                "real time): %7 station estimates")
                                     .arg(stopped)
                                     .arg(m_clock->framesDelivered())
                                     .arg(m_clock->boards().size())
                                     .arg(recordedS, 0, 'f', 1)
                                     .arg(wallS, 0, 'f', 2)
                                     .arg(wallS > 0 ? recordedS / wallS : 0.0, 0, 'f', 0)
                                     .arg(m_estimates);
            // Stdout carries the CSV when it goes there; the summary then goes to stderr.
            std::fprintf(m_output.toStdout() ? stderr : stdout, "%s%s\n", line.toLocal8Bit().constData(),
                         m_output.toStdout() ? ""
                                             : (QStringLiteral(" to ") + m_output.path()).toLocal8Bit().constData());
        }
        exitEventLoop(code);
    }

    std::unique_ptr<ReplayClock> m_clock;
    StationState m_state;
    Pipeline m_pipeline{m_state};
    const ReplaySetup &m_setup;
    CsvOutput &m_output;
    const std::atomic<bool> &m_stopRequested;
    QTimer m_stopPoll;
    QElapsedTimer m_wall;
    qint64 m_estimates = 0;
    bool m_finished = false;
};

int runReplay(const ReplaySetup &setup)
{
    Result<std::unique_ptr<SessionReader>> reader = openIntactRecording(setup.recording, kCommand, setup.verbose);
    if (!reader)
        return ExitDataError;
    Result<std::unique_ptr<ReplayClock>> clock = ReplayClock::create(std::move(reader).value());
    if (!clock) {
        printError(kCommand, QString::fromStdString(clock.error()));
        return ExitDataError;
    }
    CsvOutput output;
    if (const std::optional<int> code = output.open(kCommand, QStringLiteral("--csv"), setup.output, setup.inputs))
        return *code;
    HeadlessReplay replay(std::move(clock).value(), setup, output, installStopSignalHandlers());
    if (const std::optional<QString> problem = replay.start()) {
        printError(kCommand, *problem);
        return ExitUsageError;
    }
    return QCoreApplication::exec();
}

} // namespace

int runReplayCommand(const QStringList &arguments) { return replayOptions().run(arguments, runReplay); }

} // namespace reloki::cli
