#include "HotPathBench.h"

#include "Angles.h"
#include "ArrayGeometry.h"
#include "BearingEstimator.h"
#include "BenchFigures.h"
#include "CovarianceMap.h"
#include "FrameDecoder.h"
#include "Link.h"
#include "MinMaxDecimator.h"
#include "MlBearingEstimator.h"
#include "Pipeline.h"
#include "Recorder.h"
#include "ReplayLink.h"
#include "ScenarioConfig.h"
#include "SimulatedReadings.h"
#include "SimulatedSession.h"
#include "StationState.h"

#include <QCoreApplication>
#include <QElapsedTimer>

#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <string>

namespace reloki::bench {

HotPathWorkload HotPathWorkload::quick() { return {300.0, 200'000, 2'000, 0.3, 3.0, 1.0, 1, 20, 1, 50}; }

HotPathWorkload HotPathWorkload::full() { return {3600.0, 2'000'000, 20'000, 2.0, 185.0, 125.0, 2, 200, 5, 500}; }

HotPathFigure::HotPathFigure() : value(nan()), budget(nan()), wallS(nan()), cpuS(nan()) {}

HotPathFigure::HotPathFigure(QString pathName, QString jsonKey) : HotPathFigure()
{
    path = std::move(pathName);
    key = std::move(jsonKey);
}

QString HotPathFigure::verdict() const
{
    if (!std::isfinite(budget) || !std::isfinite(value))
        return QStringLiteral("-");
    const bool met = higherIsBetter ? value >= budget : value <= budget;
    return met ? QStringLiteral("met") : QStringLiteral("MISSED");
}

QString HotPathFigure::budgetText() const
{
    if (!std::isfinite(budget))
        return QStringLiteral("-");
    return (higherIsBetter ? QStringLiteral(">= ") : QStringLiteral("< ")) + compact(budget);
}

QString HotPathFigure::compact(double value)
{
    if (!std::isfinite(value))
        return QStringLiteral("-");
    if (std::abs(value) >= 1e6)
        return QString::number(value, 'g', 4);
    return QString::number(value, 'f', std::abs(value) >= 100.0 ? 0 : (std::abs(value) >= 1.0 ? 2 : 4));
}

namespace {

using Progress = std::function<void(const char *stage)>;

/// 921600 baud, 8N1: ten bits on the wire per byte.
constexpr double kLineBytesPerS = 921600.0 / 10.0;
constexpr qint64 kSessionStartUs = 1'750'000'000'000'000;

/// Wall clock and the process's CPU time (every thread) over one run.
class Stopwatch {
public:
    Stopwatch() { restart(); }
    void restart()
    {
        m_wall = clockSeconds(CLOCK_MONOTONIC);
        m_cpu = clockSeconds(CLOCK_PROCESS_CPUTIME_ID);
    }
    double wallS() const { return clockSeconds(CLOCK_MONOTONIC) - m_wall; }
    double cpuS() const { return clockSeconds(CLOCK_PROCESS_CPUTIME_ID) - m_cpu; }

private:
    double m_wall = 0.0;
    double m_cpu = 0.0;
};

/// The wall-clock and CPU seconds `watch` has run, into `figure`.
void stopAt(HotPathFigure &figure, const Stopwatch &watch)
{
    figure.wallS = watch.wallS();
    figure.cpuS = watch.cpuS();
}

HotPathFigure decodeFigure(const sim::SimulatedSession &session, const Progress &progress)
{
    progress("frame decoding");
    // Each board's stream whole, read in 4 KiB chunks as a busy port returns them.
    std::vector<QByteArray> streams(session.boardNames.size());
    for (const sim::SimulatedRead &read : session.reads)
        streams[static_cast<std::size_t>(read.slot)] += read.bytes;
    std::uint64_t frames = 0;
    Stopwatch watch;
    int passes = 0;
    do {
        for (const QByteArray &stream : streams) {
            proto::FrameDecoder decoder;
            const auto bytes = std::span(reinterpret_cast<const std::uint8_t *>(stream.constData()),
                                         static_cast<std::size_t>(stream.size()));
            for (std::size_t pos = 0; pos < bytes.size(); pos += 4096)
                decoder.feed(bytes.subspan(pos, std::min<std::size_t>(4096, bytes.size() - pos)),
                             [&frames](proto::DecodedFrame &&) { ++frames; });
        }
        ++passes;
    } while (watch.wallS() < 0.2 || passes < 3);
    HotPathFigure figure{QStringLiteral("frame decoding, 4 KiB reads"), QStringLiteral("decode_frames_per_s")};
    stopAt(figure, watch);
    figure.value = static_cast<double>(frames) / figure.cpuS;
    figure.unit = QStringLiteral("frames/s");
    figure.budget = 1e6;
    figure.how = QStringLiteral("%1 passes over the session's %2 frames").arg(passes).arg(session.frames);
    return figure;
}

template <typename Estimator>
HotPathFigure estimateFigure(const Estimator &estimator, const std::vector<PhaseReading> &readings, int count,
                             double scale)
{
    Stopwatch watch;
    std::size_t withBearing = 0;
    for (int i = 0; i < count; ++i)
        withBearing += estimator.estimate(readings[static_cast<std::size_t>(i) % readings.size()].phases).hasBearing();
    HotPathFigure figure;
    stopAt(figure, watch);
    figure.value = figure.cpuS / count * scale;
    figure.higherIsBetter = false;
    figure.how = QStringLiteral("%1 estimates of 4096 RTA readings (4 deg noise), %2 % with a bearing")
                     .arg(count)
                     .arg(100.0 * static_cast<double>(withBearing) / count, 0, 'f', 1);
    return figure;
}

std::vector<HotPathFigure> estimateFigures(const HotPathWorkload &work, const Progress &progress)
{
    progress("bearing estimates");
    const ArrayGeometry geometry = *ArrayGeometry::rta(*Carrier::forChannel(5));
    PortableRandom random(42);
    const std::vector<PhaseReading> readings = simulatePhaseReadings(geometry, 4096, degToRad(4.0), random);
    EstimatorConfig config;
    config.incidence = IncidenceModel::Exact;
    HotPathFigure exact = estimateFigure(BearingEstimator(geometry, config), readings, work.exactEstimates, 1e9);
    exact.path = QStringLiteral("one exact bearing estimate");
    exact.key = QStringLiteral("estimate_exact_ns");
    exact.unit = QStringLiteral("ns");
    exact.budget = 300.0;
    HotPathFigure ml = estimateFigure(MlBearingEstimator(geometry, EstimatorConfig{}), readings, work.mlEstimates, 1e6);
    ml.path = QStringLiteral("one maximum-likelihood estimate");
    ml.key = QStringLiteral("estimate_ml_us");
    ml.unit = QStringLiteral("us");
    ml.budget = 50.0;
    return {exact, ml};
}

/// The pipeline's work on a session once every neighbour's history has
/// filled its retention (the station then reuses what it frees): the reads
/// before `warmUpUs` go in untimed, in a fresh station each pass (the
/// boards' clocks start again), until `minS` of wall time and `minPasses`
/// passes have passed.
struct PipelineTiming {
    std::uint64_t samples = 0;
    double wallS = 0.0;
    double cpuS = 0.0;
    int passes = 0;
};

PipelineTiming timePipeline(const sim::SimulatedSession &session, qint64 warmUpUs, double minS, int minPasses)
{
    const qint64 warmEndUs = session.reads.empty() ? 0 : session.reads.front().hostUs + warmUpUs;
    const auto warm = static_cast<std::size_t>(
        std::find_if(session.reads.begin(), session.reads.end(),
                     [warmEndUs](const sim::SimulatedRead &read) { return read.hostUs >= warmEndUs; }) -
        session.reads.begin());
    PipelineTiming timing;
    do {
        sim::SimulatedSessionPipeline run(session);
        run.feed(session, 0, warm);
        const std::uint64_t before = run.samples;
        Stopwatch watch;
        run.feed(session, warm, session.reads.size());
        timing.wallS += watch.wallS();
        timing.cpuS += watch.cpuS();
        timing.samples += run.samples - before;
        ++timing.passes;
    } while (timing.wallS < minS || timing.passes < minPasses);
    return timing;
}

HotPathFigure pipelineFigure(const HotPathWorkload &work, const sim::SimulatedSession &session,
                             const Progress &progress)
{
    progress("pipeline");
    // The neighbours' retention is 120 s.
    constexpr qint64 kWarmUpUs = 150'000'000;
    const PipelineTiming timing = timePipeline(session, kWarmUpUs, work.minPipelineS, 2);
    HotPathFigure figure{QStringLiteral("pipeline, bytes to tracked positions"), QStringLiteral("pipeline_rpp_per_s")};
    figure.wallS = timing.wallS;
    figure.cpuS = timing.cpuS;
    figure.value = static_cast<double>(timing.samples) / figure.cpuS;
    figure.unit = QStringLiteral("RPP/s");
    figure.budget = 500e3;
    figure.how = QStringLiteral("%1 passes after a %2 s warm-up: decode, board session, station estimate, track, "
                                "station state")
                     .arg(timing.passes)
                     .arg(kWarmUpUs / 1'000'000);
    return figure;
}

HotPathFigure busyBoardFigure(const HotPathWorkload &work, const Progress &progress)
{
    progress("pipeline, 32 neighbours");
    constexpr int kNeighbours = 32;
    constexpr double kRateHz = 50.0;
    sim::ScenarioConfig scenario;
    scenario.kind = sim::ScenarioKind::BenchLoad;
    scenario.bench.agents = kNeighbours;
    scenario.bench.rateHz = kRateHz;
    const sim::SimulatedSession session = sim::simulateSession(scenario, work.busySessionS, kSessionStartUs);
    const auto warmUpUs = static_cast<qint64>(work.busyWarmUpS * 1e6);
    // A count of passes, not a time: each warm-up is most of the work.
    const PipelineTiming timing = timePipeline(session, warmUpUs, 0.0, work.busyPasses);
    // How many times over one core keeps up with what the board hears.
    const double offered = kNeighbours * kRateHz;
    HotPathFigure figure{QStringLiteral("pipeline, one board hearing 32 x 50 RPP/s"),
                         QStringLiteral("pipeline_32_neighbours_ratio")};
    figure.wallS = timing.wallS;
    figure.cpuS = timing.cpuS;
    figure.value = static_cast<double>(timing.samples) / figure.cpuS / offered;
    figure.unit = QStringLiteral("x its rate");
    figure.budget = 1.0;
    figure.how = QStringLiteral("%1 RPP/s offered; %2 x %3 s timed after a %4 s warm-up, %5 RPP reports each")
                     .arg(offered, 0, 'f', 0)
                     .arg(timing.passes)
                     .arg(work.busySessionS - work.busyWarmUpS, 0, 'f', 0)
                     .arg(work.busyWarmUpS, 0, 'f', 0)
                     .arg(timing.samples / static_cast<std::uint64_t>(std::max(1, timing.passes)));
    return figure;
}

/// Records the session through the pipeline into `path`; the figure, or
/// the error.
Result<HotPathFigure> recordFigure(const sim::SimulatedSession &session, const QString &path, const Progress &progress)
{
    progress("recording");
    Recorder recorder;
    Stopwatch watch;
    if (const std::optional<QString> problem = recorder.start(path))
        return Error{problem->toStdString()};
    {
        sim::SimulatedSessionPipeline run(session);
        run.pipeline.setRecorder(&recorder);
        run.feed(session);
        run.pipeline.setRecorder(nullptr);
    }
    // Everything queued is written before stop() returns; a slow disk or a
    // sanitizer build may take a while.
    if (!recorder.stop(QStringLiteral("user"), 10 * 60 * 1000))
        return Error{"the recording did not close cleanly"};
    HotPathFigure figure{QStringLiteral("recording, through the pipeline to a file"),
                         QStringLiteral("record_frames_per_s")};
    stopAt(figure, watch);
    const RecorderStats stats = recorder.stats();
    figure.value = static_cast<double>(stats.framesWritten) / figure.wallS;
    figure.unit = QStringLiteral("frames/s");
    figure.budget = 100e3;
    figure.how = QStringLiteral("%1 frames, %2 MB on disk, timed to the file closed")
                     .arg(stats.framesWritten)
                     .arg(static_cast<double>(stats.bytesOnDisk) / 1e6, 0, 'f', 1);
    return figure;
}

/// A recorded session replayed through the live pipeline.
struct PipelineReplay {
    explicit PipelineReplay(std::unique_ptr<ReplayClock> opened) : clock(std::move(opened))
    {
        for (const SessionBoard &board : clock->boards()) {
            std::unique_ptr<ReplayLink> link = clock->createLink(board.slot);
            links.push_back(link.get());
            pipeline.addBoard(std::move(link));
        }
        QObject::connect(&pipeline, &Pipeline::sampleAdded, [this](const NeighbourSample &) { ++samples; });
    }
    ~PipelineReplay() { pipeline.closeAll(); }
    /// Turns the event loop until `done` or `timeoutMs` passed.
    static bool waitFor(const std::function<bool()> &done, int timeoutMs)
    {
        QElapsedTimer timer;
        timer.start();
        while (!done() && timer.elapsed() < timeoutMs)
            QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
        return done();
    }
    bool linksOpen() const
    {
        return std::all_of(links.begin(), links.end(), [](const ReplayLink *link) { return link->isOpen(); });
    }

    std::unique_ptr<ReplayClock> clock;
    std::vector<ReplayLink *> links;
    StationState state;
    Pipeline pipeline{state};
    std::uint64_t samples = 0;
};

constexpr int kWaitMs = 10 * 60 * 1000;

Result<std::vector<HotPathFigure>> replayFigures(const HotPathWorkload &work, const QString &path,
                                                 const Progress &progress)
{
    progress("replay");
    Result<std::unique_ptr<ReplayClock>> opened = ReplayClock::open(path);
    if (!opened)
        return Error{opened.error()};
    Stopwatch watch;
    HotPathFigure speedup{QStringLiteral("replay as fast as possible"), QStringLiteral("replay_speedup")};
    {
        PipelineReplay replay(std::move(opened).value());
        bool finished = false;
        QObject::connect(replay.clock.get(), &ReplayClock::finished, [&finished] { finished = true; });
        if (!PipelineReplay::waitFor([&replay] { return replay.linksOpen(); }, kWaitMs))
            return Error{"the replayed boards did not open"};
        replay.clock->setAsFastAsPossible(true);
        replay.clock->play();
        if (!PipelineReplay::waitFor([&finished] { return finished; }, kWaitMs))
            return Error{"the replay did not finish"};
        stopAt(speedup, watch);
        speedup.value = static_cast<double>(replay.clock->durationUs()) / 1e6 / speedup.wallS;
        speedup.how = QStringLiteral("%1 s recorded, %2 frames, %3 estimates, opening the file included")
                          .arg(static_cast<double>(replay.clock->durationUs()) / 1e6, 0, 'f', 0)
                          .arg(replay.clock->framesDelivered())
                          .arg(replay.samples);
    }
    speedup.unit = QStringLiteral("x real time");
    speedup.budget = 500.0;

    progress("seek");
    opened = ReplayClock::open(path);
    if (!opened)
        return Error{opened.error()};
    PipelineReplay replay(std::move(opened).value());
    if (!PipelineReplay::waitFor([&replay] { return replay.linksOpen(); }, kWaitMs))
        return Error{"the replayed boards did not open"};
    std::mt19937_64 rng(11);
    std::uniform_int_distribution<qint64> when(replay.clock->startUs(), replay.clock->endUs());
    std::vector<double> seeksMs;
    Stopwatch all;
    for (int i = 0; i < work.seeks; ++i) {
        // A seek and the step to the next RPP report: the frames read from
        // the new position, each board's state restored, the report estimated.
        const std::uint64_t before = replay.samples;
        Stopwatch one;
        replay.clock->seek(when(rng));
        replay.clock->stepRpp();
        PipelineReplay::waitFor(
            [&] { return replay.samples > before || replay.clock->positionUs() >= replay.clock->endUs(); }, kWaitMs);
        seeksMs.push_back(one.wallS() * 1000.0);
    }
    HotPathFigure seek{QStringLiteral("seek anywhere, then step one RPP"), QStringLiteral("seek_ms")};
    seek.value = percentile(seeksMs, 0.5);
    stopAt(seek, all);
    seek.unit = QStringLiteral("ms (median)");
    seek.budget = 100.0;
    seek.higherIsBetter = false;
    seek.how = QStringLiteral("%1 random seeks, the slowest %2 ms")
                   .arg(work.seeks)
                   .arg(*std::max_element(seeksMs.begin(), seeksMs.end()), 0, 'f', 1);
    return std::vector<HotPathFigure>{speedup, seek};
}

HotPathFigure covmapFigure(const HotPathWorkload &work, const Progress &progress)
{
    progress("covariance map");
    const sim::SweepGrid grid; // the paper's
    std::vector<SweepCellTruth> cells;
    for (std::size_t i = 0; i < grid.cellCount(); ++i) {
        const sim::SweepCell cell = grid.cell(i);
        cells.push_back({cell.rangeM, radToDeg(cell.panRad), radToDeg(cell.tiltRad)});
    }
    PortableRandom random(7);
    const std::vector<SweepReading> readings = simulateSweepReadings(cells, grid.readingsPerCell, 5.0, 0.05, random);
    Stopwatch watch;
    std::size_t figures = 0;
    for (int run = 0; run < work.covmapRuns; ++run) {
        CovarianceMap map;
        for (const SweepReading &reading : readings)
            map.addReading(reading.cell, reading.position);
        figures += map.figures().size();
    }
    HotPathFigure figure{QStringLiteral("covariance map of the paper's sweep"), QStringLiteral("covmap_paper_s")};
    stopAt(figure, watch);
    figure.value = figure.cpuS / work.covmapRuns;
    figure.unit = QStringLiteral("s");
    figure.budget = 0.5;
    figure.higherIsBetter = false;
    figure.how =
        QStringLiteral("%1 readings in %2 cells").arg(readings.size()).arg(figures / std::size_t(work.covmapRuns));
    return figure;
}

HotPathFigure decimationFigure(const HotPathWorkload &work, const Progress &progress)
{
    progress("chart decimation");
    // Six pair phases of one neighbour over a 60 s window at 333 Hz
    // (20,000 points each), wrapping at +-180, drawn into 1000 columns.
    constexpr int kPoints = 20'000;
    constexpr int kColumns = 1000;
    std::vector<std::vector<MinMaxDecimator::Point>> series(6);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, 8.0);
    for (std::size_t pair = 0; pair < series.size(); ++pair)
        for (int i = 0; i < kPoints; ++i) {
            const double t = 60.0 * i / kPoints;
            const double phase = std::remainder(40.0 * static_cast<double>(pair) + 90.0 * t + noise(rng), 360.0);
            series[pair].push_back({t, phase, false});
        }
    Stopwatch watch;
    std::size_t runs = 0;
    for (int frame = 0; frame < work.decimationFrames; ++frame)
        for (const auto &points : series)
            runs += MinMaxDecimator::decimateWrapped(points, 0.0, 60.0, kColumns, 360.0).size();
    HotPathFigure figure{QStringLiteral("chart decimation, one frame of the phase chart"),
                         QStringLiteral("decimate_ms")};
    stopAt(figure, watch);
    figure.value = figure.cpuS * 1000.0 / work.decimationFrames;
    figure.unit = QStringLiteral("ms");
    figure.higherIsBetter = false;
    figure.how = QStringLiteral("6 series of %1 points into %2 columns, %3 frames")
                     .arg(kPoints)
                     .arg(kColumns)
                     .arg(work.decimationFrames);
    if (runs == 0) // also keeps the work from being optimised away
        figure.how += QStringLiteral(": nothing drawn");
    return figure;
}

/// What the line could carry, in RPP reports: the pipeline's headroom.
HotPathFigure headroomFigure(const HotPathFigure &pipeline, const sim::SimulatedSession &session)
{
    const double rppFrameBytes =
        static_cast<double>(session.bytes) / static_cast<double>(std::max<std::uint64_t>(1, session.frames));
    HotPathFigure headroom{QStringLiteral("pipeline over a 921600-baud line's frames"),
                           QStringLiteral("headroom_vs_line_rate")};
    headroom.value = pipeline.value / (kLineBytesPerS / rppFrameBytes);
    headroom.unit = QStringLiteral("x");
    headroom.how = QStringLiteral("the line carries %1 frames/s of the session's mean %2 bytes")
                       .arg(kLineBytesPerS / rppFrameBytes, 0, 'f', 0)
                       .arg(rppFrameBytes, 0, 'f', 1);
    return headroom;
}

/// The simulation's stage, in the words of the run's length.
std::string sessionStage(double sessionS)
{
    if (sessionS == 3600.0)
        return "simulating a one-hour three-board session";
    if (sessionS == 300.0)
        return "simulating a five-minute three-board session";
    return "simulating a " + std::to_string(static_cast<int>(sessionS)) + " s three-board session";
}

} // namespace

Result<HotPathRun> measureHotPaths(const HotPathWorkload &work, const QString &recordingPath, const Progress &progress)
{
    HotPathRun run;
    progress(sessionStage(work.sessionS).c_str());
    Stopwatch simulation;
    const sim::SimulatedSession session = sim::simulateSession(sim::ScenarioConfig{}, work.sessionS, kSessionStartUs);
    run.simulationS = simulation.wallS();
    run.boards = session.boardNames.size();
    run.frames = session.frames;
    run.rppReports = session.rppReports;

    std::vector<HotPathFigure> &figures = run.figures;
    figures.push_back(decodeFigure(session, progress));
    for (HotPathFigure &figure : estimateFigures(work, progress))
        figures.push_back(figure);
    figures.push_back(pipelineFigure(work, session, progress));
    figures.push_back(headroomFigure(figures.back(), session));
    figures.push_back(busyBoardFigure(work, progress));

    Result<HotPathFigure> record = recordFigure(session, recordingPath, progress);
    if (!record)
        return Error{"recording: " + record.error()};
    figures.push_back(*record);
    Result<std::vector<HotPathFigure>> replay = replayFigures(work, recordingPath, progress);
    if (!replay)
        return Error{"replay: " + replay.error()};
    for (const HotPathFigure &figure : *replay)
        figures.push_back(figure);
    figures.push_back(covmapFigure(work, progress));
    figures.push_back(decimationFigure(work, progress));
    return run;
}

} // namespace reloki::bench
