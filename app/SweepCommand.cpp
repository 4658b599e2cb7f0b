#include "Commands.h"

#include "CliCommon.h"
#include "CliRecording.h"
#include "SimOptions.h"
#include "SimulatedSweepRecording.h"

#include <QCommandLineParser>

#include <atomic>
#include <cstdio>
#include <optional>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("sweep");

struct SweepSettings {
    sim::ScenarioConfig scenario;
    QString gridName;
    QString output;
    bool force = false;
};

CommandOptions<SweepSettings> sweepOptions()
{
    const QCommandLineOption simulate =
        simulateOption(QStringLiteral("Sweep the in-process simulated boards (required)."));
    const QCommandLineOption array = SimOptions::arrayOption();
    const QCommandLineOption readings =
        makeOption("readings", QStringLiteral("Readings per cell (default 50)."), "N", QStringLiteral("50"));
    const QCommandLineOption grid = makeOption(
        "grid",
        QStringLiteral("paper (pan -180..180 and tilt -90..90 in 15 deg steps, range 1.5..7.5 m in 1 m steps; "
                       "default), coarse (45 deg steps, ranges 1.5 and 2.5 m) or between (the paper grid moved half a "
                       "step: pan -172.5..172.5, tilt -82.5..82.5)."),
        "paper|coarse|between", QStringLiteral("paper"));
    const QCommandLineOption seed = SimOptions::seedOption();
    const QCommandLineOption boardSeed = makeOption(
        "board-seed",
        QStringLiteral("Seed of the boards themselves, their distortion and cable delays (default: the --seed): "
                       "sweeps with another --seed and the same --board-seed sweep the same boards."),
        "N");
    const QCommandLineOption rigBoard = makeOption(
        "rig-board",
        QStringLiteral("Put board N's hardware on the rig (1 to 16): its distortion field and delays as the paper "
                       "scenario with the same board seed gives board N (`reloki track --simulate --seed S` runs board "
                       "seed S), so that the sweep learns that board's correction. The rig still answers as board 1 "
                       "(default: the rig's own hardware)."),
        "N");

    CommandOptions<SweepSettings> options(
        kCommand,
        QStringLiteral("Run the simulator's pan/tilt sweep (a receiver on a rig, one source) as fast as the computer "
                       "allows and record it to a session file: every frame, the measurements, the board's and the "
                       "station's estimates and a sweep_cell marker per cell. Progress on stderr, a summary line at "
                       "the end."));
    options.add(simulate, [simulate](const QCommandLineParser &parser, SweepSettings &) -> OptionCheck {
        if (!parser.isSet(simulate))
            return refuse(
                QStringLiteral("--simulate is required (a sweep on a real rig runs from the station window)"));
        return std::nullopt;
    });
    options.add({array, readings});
    options.add(grid, [grid](const QCommandLineParser &parser, SweepSettings &settings) -> OptionCheck {
        settings.gridName = parser.value(grid).trimmed();
        if (!SweepGrid::named(settings.gridName.toStdString()))
            return refuse(QStringLiteral("--grid must be paper, coarse or between, got '%1'").arg(settings.gridName));
        return std::nullopt;
    });
    // The simulator's own option parser reads the scenario, so --array,
    // --seed, --board-seed, --rig-board and --readings mean (and are checked) exactly as for `reloki sim`.
    options.add({seed, boardSeed, rigBoard},
                [=](const QCommandLineParser &parser, SweepSettings &settings) -> OptionCheck {
                    QStringList simArguments{QStringLiteral("--scenario=sweep"),
                                             QStringLiteral("--array=") + parser.value(array),
                                             QStringLiteral("--seed=") + parser.value(seed),
                                             QStringLiteral("--readings=") + parser.value(readings)};
                    if (parser.isSet(boardSeed))
                        simArguments.append(QStringLiteral("--board-seed=") + parser.value(boardSeed));
                    if (parser.isSet(rigBoard))
                        simArguments.append(QStringLiteral("--rig-board=") + parser.value(rigBoard));
                    Result<sim::ScenarioConfig> scenario = SimOptions::scenarioOf(simArguments);
                    if (!scenario)
                        return refuse(scenario.error());
                    settings.scenario = std::move(scenario).value();
                    settings.scenario.sweep.takeCellsOf(*SweepGrid::named(settings.gridName.toStdString()));
                    return std::nullopt;
                });
    addRecordingFile(options);
    return options;
}

/// The simulated sweep's progress on stderr and its summary on stdout.
class SweepPrinter : public QObject {
public:
    SweepPrinter(const SweepSettings &settings, const std::atomic<bool> &stopRequested)
        : m_settings(settings), m_sweep(settings.scenario, stopRequested)
    {
        connect(&m_sweep, &sim::SimulatedSweepRecording::boardProblem, this,
                [](const QString &message) { printError(kCommand, message); });
        connect(&m_sweep, &sim::SimulatedSweepRecording::recordingFailed, this,
                [](const QString &message) { printError(kCommand, message); });
        connect(&m_sweep, &sim::SimulatedSweepRecording::progressed, this, &SweepPrinter::printProgress);
        connect(&m_sweep, &sim::SimulatedSweepRecording::finished, this, &SweepPrinter::printOutcome);
    }

    /// False when the file could not be created (reported).
    bool start()
    {
        RecorderOptions options;
        options.overwrite = m_settings.force;
        if (const std::optional<RecordingRefusal> refusal = m_sweep.start(m_settings.output, options)) {
            printRefusal(kCommand, *refusal);
            return false;
        }
        std::fprintf(stderr, "sweep: %zu cells x %d readings (%s grid, %s array, seed %llu) to %s\n",
                     m_settings.scenario.sweep.cellCount(), m_settings.scenario.sweep.readingsPerCell,
                     m_settings.gridName.toLocal8Bit().constData(),
                     m_settings.scenario.array == ArrayKind::Orthogonal ? "orthogonal" : "rta",
                     static_cast<unsigned long long>(m_settings.scenario.seed),
                     m_settings.output.toLocal8Bit().constData());
        return true;
    }

    int exitCode() const { return m_exitCode; }

private:
    static void printProgress(const sim::SimulatedSweepProgress &progress)
    {
        const std::optional<double> leftS = progress.secondsLeft();
        const QString left = leftS ? QStringLiteral("%1 s").arg(*leftS, 0, 'f', 0) : QStringLiteral("?");
        std::fprintf(stderr,
                     "sweep: %zu/%zu cells, %llu readings (%llu without a bearing), %.0f s simulated, %s left\n",
                     progress.cellsDone, progress.cellCount, static_cast<unsigned long long>(progress.readings),
                     static_cast<unsigned long long>(progress.withoutBearing),
                     static_cast<double>(progress.simTimeUs) / 1e6, left.toLocal8Bit().constData());
        std::fflush(stderr);
    }

    void printOutcome(const sim::SimulatedSweepOutcome &outcome)
    {
        std::printf("%s %zu cells, %llu readings (%llu without the board's bearing), %llu frames, %.0f s simulated in "
                    "%.1f s, to %s%s\n",
                    outcome.complete ? "swept" : "stopped after", outcome.cellsDone,
                    static_cast<unsigned long long>(outcome.readings),
                    static_cast<unsigned long long>(outcome.withoutBearing),
                    static_cast<unsigned long long>(outcome.framesWritten),
                    static_cast<double>(outcome.simTimeUs) / 1e6, static_cast<double>(outcome.wallMs) / 1000.0,
                    m_settings.output.toLocal8Bit().constData(), outcome.closed ? "" : " (not closed cleanly)");
        std::fflush(stdout);
        m_exitCode = outcome.closed ? ExitOk : ExitDataError;
        exitEventLoop(m_exitCode);
    }

    const SweepSettings &m_settings;
    sim::SimulatedSweepRecording m_sweep;
    int m_exitCode = ExitDataError;
};

} // namespace

int runSweepCommand(const QStringList &arguments)
{
    return sweepOptions().run(arguments, [](const SweepSettings &settings) {
        SweepPrinter sweep(settings, installStopSignalHandlers());
        return execRecording(sweep);
    });
}

} // namespace reloki::cli
