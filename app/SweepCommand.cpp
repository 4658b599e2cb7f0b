#include "SweepCommand.h"

#include "CliCommon.h"
#include "Link.h"
#include "Pipeline.h"
#include "Recorder.h"
#include "SimOptions.h"
#include "SimulatedBoard.h"
#include "StationState.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QTimer>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("sweep");

/// The simulated world's clock advances this much per step; a step's frames
/// share one host time, as the bytes of one port read do.
constexpr std::uint64_t kStepUs = 20'000;
/// Steps per event-loop turn, so the recorder's and the sessions' events
/// keep being served.
constexpr int kStepsPerTurn = 200;
/// Frames handed to the recorder but not yet written beyond which the
/// simulation waits for the disk (the recorder's queue is bounded).
constexpr quint64 kMaxUnwrittenFrames = 40'000;
/// After the last cell the boards run this much longer, so the file holds
/// the board's "sweep finished" line and a last health report.
constexpr std::uint64_t kRunOutUs = 2'000'000;
constexpr qint64 kProgressIntervalMs = 500;

struct SweepSettings {
    sim::ScenarioConfig scenario;
    QString gridName;
    QString output;
    bool force = false;
};

/// Nullopt to go on; else the exit code, the problem already reported.
std::optional<int> parseOptions(const QStringList &arguments, SweepSettings &settings)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Run the simulator's pan/tilt sweep (a receiver on a rig, one source) as fast as the computer allows and "
        "record "
        "it to a session file: every frame, the measurements, the board's and the station's estimates and a sweep_cell "
        "marker per cell. Progress on stderr, a summary line at the end."));
    const QCommandLineOption simulateOption(QStringLiteral("simulate"),
                                            QStringLiteral("Sweep the in-process simulated boards (required)."));
    const QCommandLineOption arrayOption(QStringLiteral("array"),
                                         QStringLiteral("The boards' antenna array (default rta)."),
                                         QStringLiteral("rta|orthogonal"), QStringLiteral("rta"));
    const QCommandLineOption readingsOption(QStringLiteral("readings"),
                                            QStringLiteral("Readings per cell (default 50)."), QStringLiteral("N"),
                                            QStringLiteral("50"));
    const QCommandLineOption gridOption(
        QStringLiteral("grid"),
        QStringLiteral(
            "paper (pan -180..180 and tilt -90..90 in 15 deg steps, range 1.5..7.5 m in 1 m steps; default), "
            "coarse (45 deg steps, ranges 1.5 and 2.5 m) or between (the paper grid moved half a step: "
            "pan -172.5..172.5, tilt -82.5..82.5)."),
        QStringLiteral("paper|coarse|between"), QStringLiteral("paper"));
    const QCommandLineOption seedOption(QStringLiteral("seed"),
                                        QStringLiteral("Seed of the whole simulation (default 1)."),
                                        QStringLiteral("N"), QStringLiteral("1"));
    const QCommandLineOption boardSeedOption(
        QStringLiteral("board-seed"),
        QStringLiteral("Seed of the boards themselves, their distortion and cable delays (default: the --seed): "
                       "sweeps with another --seed and the same --board-seed sweep the same boards."),
        QStringLiteral("N"));
    const QCommandLineOption rigBoardOption(
        QStringLiteral("rig-board"),
        QStringLiteral("Put board N's hardware on the rig (1 to 16): its distortion field and delays as the paper "
                       "scenario with the same board seed gives board N (`reloki track --simulate --seed S` runs board "
                       "seed S), so that the sweep learns that board's correction. The rig still answers as board 1 "
                       "(default: the rig's own hardware)."),
        QStringLiteral("N"));
    const QCommandLineOption outputOption(
        QStringLiteral("output"), QStringLiteral("The session file to create (required)."), QStringLiteral("FILE.db"));
    const QCommandLineOption forceOption(QStringLiteral("force"),
                                         QStringLiteral("Replace FILE.db when it exists (default: refuse)."));
    parser.addOptions({simulateOption, arrayOption, readingsOption, gridOption, seedOption, boardSeedOption,
                       rigBoardOption, outputOption, forceOption});
    if (const std::optional<int> code = parseOptionsOnly(parser, arguments, kCommand))
        return *code;

    if (!parser.isSet(simulateOption))
        return usageError(
            kCommand, QStringLiteral("--simulate is required (a sweep on a real rig runs from the station window)"));
    if (!parser.isSet(outputOption) || parser.value(outputOption).trimmed().isEmpty())
        return usageError(kCommand, QStringLiteral("--output FILE.db is required"));
    settings.output = parser.value(outputOption);
    settings.force = parser.isSet(forceOption);

    settings.gridName = parser.value(gridOption).trimmed();
    const std::optional<SweepGrid> grid = SweepGrid::named(settings.gridName.toStdString());
    if (!grid)
        return usageError(kCommand,
                          QStringLiteral("--grid must be paper, coarse or between, got '%1'").arg(settings.gridName));

    // The simulator's own option parser reads the scenario, so --array,
    // --seed, --board-seed, --rig-board and --readings mean (and are checked) exactly as for `reloki sim`.
    QCommandLineParser simParser;
    const SimOptions simOptions;
    simOptions.addTo(simParser);
    QStringList simArguments{QStringLiteral("reloki"), QStringLiteral("--scenario=sweep"),
                             QStringLiteral("--array=") + parser.value(arrayOption),
                             QStringLiteral("--seed=") + parser.value(seedOption),
                             QStringLiteral("--readings=") + parser.value(readingsOption)};
    if (parser.isSet(boardSeedOption))
        simArguments.append(QStringLiteral("--board-seed=") + parser.value(boardSeedOption));
    if (parser.isSet(rigBoardOption))
        simArguments.append(QStringLiteral("--rig-board=") + parser.value(rigBoardOption));
    if (!simParser.parse(simArguments))
        return usageError(kCommand, simParser.errorText());
    Result<sim::ScenarioConfig> scenario = simOptions.scenario(simParser);
    if (!scenario)
        return usageError(kCommand, QString::fromStdString(scenario.error()));
    settings.scenario = std::move(scenario).value();
    settings.scenario.sweep.takeCellsOf(*grid);
    return std::nullopt;
}

qint64 wallClockUs()
{
    using namespace std::chrono;
    return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

/// A simulated board behind the Link interface, stepped by the sweep's
/// clock instead of the wall clock: its frames carry host times of a
/// recording that started at `hostStartUs` and ran in real time.
class SteppedSimLink : public Link {
public:
    SteppedSimLink(const sim::ScenarioConfig &scenario, std::uint16_t boardId, qint64 hostStartUs)
        : m_board(scenario, boardId), m_hostStartUs(hostStartUs), m_seed(scenario.seed)
    {}

    void open() override
    {
        // Asynchronous like a real port.
        QTimer::singleShot(0, this, [this] {
            m_open = true;
            emit opened();
        });
    }
    void close() override
    {
        if (!m_open)
            return;
        m_open = false;
        emit closed();
    }
    bool write(const QByteArray &bytes) override
    {
        if (!m_open)
            return false;
        m_board.receiveHostBytes(std::span(reinterpret_cast<const std::uint8_t *>(bytes.constData()),
                                           static_cast<std::size_t>(bytes.size())));
        return true;
    }
    QString description() const override
    {
        return QStringLiteral("simulated board %1 (sweep, seed %2)").arg(m_board.boardId()).arg(m_seed);
    }

    /// Runs the board to `simTimeUs` and hands on what it sent.
    void advanceTo(std::uint64_t simTimeUs)
    {
        m_bytes.clear();
        m_board.advanceTo(simTimeUs, m_bytes);
        if (m_open && !m_bytes.empty())
            emit bytesReceived(
                QByteArray(reinterpret_cast<const char *>(m_bytes.data()), static_cast<qsizetype>(m_bytes.size())),
                m_hostStartUs + static_cast<qint64>(simTimeUs));
    }
    const sim::SimulatedBoard &board() const { return m_board; }

private:
    sim::SimulatedBoard m_board;
    qint64 m_hostStartUs;
    std::uint64_t m_seed;
    std::vector<std::uint8_t> m_bytes;
    bool m_open = false;
};

/// Steps the simulated boards through the whole sweep, their frames going
/// through the pipeline into the recorder, then closes the file.
class SweepRun : public QObject {
public:
    SweepRun(const SweepSettings &settings, const std::atomic<bool> &stopRequested)
        : m_settings(settings), m_stopRequested(stopRequested), m_cellCount(settings.scenario.sweep.cellCount())
    {
        connect(&m_recorder, &Recorder::failed, this, [this](const QString &message) {
            printError(kCommand, message);
            finish(QString());
        });
        m_stepTimer.setInterval(0);
        connect(&m_stepTimer, &QTimer::timeout, this, &SweepRun::runSteps);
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
        // The rig's receiver first, then the source, as `record --simulate` orders them.
        const qint64 hostStartUs = wallClockUs();
        const std::uint16_t receiver = m_settings.scenario.listenerBoard();
        for (int id = receiver, added = 0; added < m_settings.scenario.boardCount();
             ++added, id = id % m_settings.scenario.boardCount() + 1) {
            auto link =
                std::make_unique<SteppedSimLink>(m_settings.scenario, static_cast<std::uint16_t>(id), hostStartUs);
            m_links.push_back(link.get());
            const int slot = m_pipeline.addBoard(std::move(link));
            BoardSession &session = m_pipeline.session(slot);
            connect(&session, &BoardSession::errorOccurred, this,
                    [](const QString &message) { printError(kCommand, message); });
            connect(&session, &BoardSession::warning, this,
                    [](const QString &message) { printError(kCommand, message); });
            connect(&session, &BoardSession::frameReceived, this,
                    [this, slot](const BoardFrame &frame) { countFrame(slot, frame); });
        }
        std::fprintf(stderr, "sweep: %zu cells x %d readings (%s grid, %s array, seed %llu) to %s\n", m_cellCount,
                     m_settings.scenario.sweep.readingsPerCell, m_settings.gridName.toLocal8Bit().constData(),
                     m_settings.scenario.array == ArrayKind::Orthogonal ? "orthogonal" : "rta",
                     static_cast<unsigned long long>(m_settings.scenario.seed),
                     m_settings.output.toLocal8Bit().constData());
        m_wall.start();
        m_stepTimer.start();
        return true;
    }

    int exitCode() const { return m_exitCode; }

private:
    void countFrame(int slot, const BoardFrame &frame)
    {
        ++m_framesSeen;
        if (slot != 0)
            return; // the source's own frames: health and log lines
        if (std::holds_alternative<proto::CellMarker>(frame.frame.message))
            ++m_cellsStarted;
        else if (const auto *rpp = std::get_if<proto::RppReport>(&frame.frame.message)) {
            ++m_readings;
            if (rpp->boardStatus != proto::BoardBearingStatus::Ok)
                ++m_noBearing;
        }
    }

    void runSteps()
    {
        if (m_stopRequested.load()) {
            finish(QStringLiteral("user"));
            return;
        }
        // Let the disk catch up rather than let the recorder's queue overflow.
        if (m_framesSeen - m_recorder.stats().framesWritten > kMaxUnwrittenFrames) {
            m_stepTimer.setInterval(10);
            return;
        }
        m_stepTimer.setInterval(0);
        const sim::SimulatedBoard &receiver = m_links.front()->board();
        for (int step = 0; step < kStepsPerTurn; ++step) {
            if (receiver.world().sweepFinished() && !m_finishedAtUs)
                m_finishedAtUs = m_simTimeUs;
            if (m_finishedAtUs && m_simTimeUs >= *m_finishedAtUs + kRunOutUs) {
                reportProgress(true);
                finish(QStringLiteral("sweep finished"));
                return;
            }
            m_simTimeUs += kStepUs;
            for (SteppedSimLink *link : m_links)
                link->advanceTo(m_simTimeUs);
        }
        reportProgress(false);
    }

    void reportProgress(bool last)
    {
        if (!last && m_wall.elapsed() - m_lastProgressMs < kProgressIntervalMs)
            return;
        m_lastProgressMs = m_wall.elapsed();
        // A cell is done once the next one has started.
        const std::size_t done = last ? m_cellCount : (m_cellsStarted > 0 ? m_cellsStarted - 1 : 0);
        const double elapsedS = static_cast<double>(m_wall.elapsed()) / 1000.0;
        QString left = QStringLiteral("?");
        if (done > 0)
            left = QStringLiteral("%1 s").arg(
                elapsedS / static_cast<double>(done) * static_cast<double>(m_cellCount - done), 0, 'f', 0);
        std::fprintf(
            stderr, "sweep: %zu/%zu cells, %llu readings (%llu without a bearing), %.0f s simulated, %s left\n", done,
            m_cellCount, static_cast<unsigned long long>(m_readings), static_cast<unsigned long long>(m_noBearing),
            static_cast<double>(m_simTimeUs) / 1e6, last ? "0 s" : left.toLocal8Bit().constData());
        std::fflush(stderr);
    }

    /// `reason` empty: the recording failed (already reported).
    void finish(const QString &reason)
    {
        if (m_finished)
            return;
        m_finished = true;
        m_stepTimer.stop();
        m_pipeline.setRecorder(nullptr);
        const bool closed = !reason.isEmpty() && m_recorder.stop(reason);
        m_pipeline.closeAll();
        const RecorderStats stats = m_recorder.stats();
        const bool complete = closed && m_finishedAtUs.has_value();
        std::printf("%s %zu cells, %llu readings (%llu without the board's bearing), %llu frames, %.0f s simulated in "
                    "%.1f s, to %s%s\n",
                    complete ? "swept" : "stopped after",
                    complete ? m_cellCount : (m_cellsStarted > 0 ? m_cellsStarted - 1 : 0),
                    static_cast<unsigned long long>(m_readings), static_cast<unsigned long long>(m_noBearing),
                    static_cast<unsigned long long>(stats.framesWritten), static_cast<double>(m_simTimeUs) / 1e6,
                    static_cast<double>(m_wall.elapsed()) / 1000.0, m_settings.output.toLocal8Bit().constData(),
                    closed ? "" : " (not closed cleanly)");
        std::fflush(stdout);
        m_exitCode = closed ? ExitOk : ExitDataError;
        exitEventLoop(m_exitCode);
    }

    const SweepSettings &m_settings;
    const std::atomic<bool> &m_stopRequested;
    const std::size_t m_cellCount;
    StationState m_state;
    Pipeline m_pipeline{m_state};
    Recorder m_recorder;
    std::vector<SteppedSimLink *> m_links; ///< owned by the pipeline's sessions
    QTimer m_stepTimer;
    QElapsedTimer m_wall;
    std::uint64_t m_simTimeUs = 0;
    std::optional<std::uint64_t> m_finishedAtUs;
    qint64 m_lastProgressMs = 0;
    quint64 m_framesSeen = 0;
    std::size_t m_cellsStarted = 0;
    quint64 m_readings = 0;
    quint64 m_noBearing = 0;
    int m_exitCode = ExitDataError;
    bool m_finished = false;
};

} // namespace

int runSweepCommand(const QStringList &arguments)
{
    SweepSettings settings;
    if (const std::optional<int> code = parseOptions(arguments, settings))
        return *code;
    SweepRun run(settings, installStopSignalHandlers());
    if (!run.start())
        return ExitDataError;
    QCoreApplication::exec();
    return run.exitCode();
}

} // namespace reloki::cli
