// SweepRun: a pan/tilt sweep living in a session recording, on simulated
// boards behind fake ports and real SQLite files. What the run counts live
// is what the file says afterwards (SweepCellIndex, readSweepProgress,
// readCovarianceMap): a redo replaces the first visit, a pause ends one, a
// resumed file continues with new slots and the same board's cells, a
// cell holds only the readings of the plan's source (every neighbour's
// where the plan names none), and continuing a file that is not a session
// is refused with the reason.
#include "Recorder.h"
#include "RecordedFile.h"
#include "SessionReader.h"
#include "SessionSchema.h"
#include "SessionSweep.h"
#include "StationState.h"
#include "SweepRun.h"
#include "VirtualBoard.h"

#include <QFile>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <map>
#include <optional>

using namespace reloki;
using reloki::test::RecordedFile;
using reloki::test::VirtualBoard;

namespace {

constexpr int kReadings = 5;

/// Two cells at 2 m: pan 0 and 45 deg, tilt 0.
SweepGrid twoCells()
{
    SweepGrid grid;
    grid.panMinDeg = 0.0;
    grid.panMaxDeg = 45.0;
    grid.panStepDeg = 45.0;
    grid.tiltMinDeg = 0.0;
    grid.tiltMaxDeg = 0.0;
    grid.rangeMinM = 2.0;
    grid.rangeMaxM = 2.0;
    grid.readingsPerCell = kReadings;
    return grid;
}

/// One recording of a board (the paper scenario's static receiver, which
/// hears the agents' RPPs) with a manual-rig sweep run on it.
struct ManualSweep {
    explicit ManualSweep(const QString &path, bool resume = false, std::map<std::uint32_t, std::size_t> recorded = {},
                         std::optional<SweepSource> source = std::nullopt)
        : board(pipeline, sim::ScenarioConfig{}, sim::ScenarioConfig{}.defaultBoard(), VirtualBoard::HostTimes::Clock)
    {
        RecorderOptions options;
        options.append = resume;
        EXPECT_EQ(recorder.start(path, options), std::nullopt);
        pipeline.setRecorder(&recorder);
        board.runFor(1.0); // the handshake: the board's info is known
        SweepRunOptions sweep;
        sweep.slot = board.slot();
        sweep.grid = twoCells();
        sweep.path = path;
        sweep.resume = resume;
        sweep.source = source;
        run = std::make_unique<SweepRun>(sweep, pipeline.session(board.slot()), recorder, std::move(recorded));
        QObject::connect(&pipeline, &Pipeline::sampleAdded, run.get(), &SweepRun::addSample);
        run->start();
    }
    /// Runs the board until `done` (at most a simulated minute).
    bool runUntil(const std::function<bool(const SweepProgress &)> &done)
    {
        for (int step = 0; step < 600; ++step) {
            if (done(run->progress()))
                return true;
            board.runFor(0.1);
        }
        return done(run->progress());
    }
    void stop()
    {
        run->finish();
        pipeline.setRecorder(nullptr);
        EXPECT_TRUE(recorder.stop());
    }

    StationState state;
    Pipeline pipeline{state};
    Recorder recorder;
    VirtualBoard board;
    std::unique_ptr<SweepRun> run;
};

bool cellDone(const SweepProgress &progress, std::uint32_t cell)
{
    return progress.isComplete(cell) && !progress.capturing;
}

/// A manual visit's readings in the file by neighbour, wherever they
/// belong: the board's RPP reports after the rig_cell marker and before the
/// sweep_cell_end, with the first and last host time of each neighbour's.
struct VisitReadings {
    std::map<int, std::size_t> count;
    std::map<int, std::pair<qint64, qint64>> firstAndLastUs;
    double readingsPerSecond(int neighbour) const
    {
        const auto [first, last] = firstAndLastUs.at(neighbour);
        return double(count.at(neighbour) - 1) * 1e6 / double(last - first);
    }
};

VisitReadings readingsOfTheVisit(SessionReader &reader)
{
    qint64 afterUs = 0;
    qint64 beforeUs = std::numeric_limits<qint64>::max();
    EXPECT_EQ(reader.forEachMarker([&](const SessionMarker &marker) {
        if (marker.kind == session::kMarkerRigCell)
            afterUs = marker.hostUs;
        else if (marker.kind == session::kMarkerSweepCellEnd)
            beforeUs = marker.hostUs;
        return true;
    }),
              std::nullopt);
    VisitReadings visit;
    EXPECT_EQ(reader.forEachEstimate(
                  [&](const SessionEstimate &row) {
                      if (row.hostUs > afterUs && row.hostUs < beforeUs) {
                          ++visit.count[row.neighbourId];
                          auto [span, first] =
                              visit.firstAndLastUs.try_emplace(row.neighbourId, row.hostUs, row.hostUs);
                          span->second.second = row.hostUs;
                      }
                      return true;
                  },
                  std::string("board")),
              std::nullopt);
    return visit;
}

std::unique_ptr<SessionReader> openReader(const QString &path)
{
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    EXPECT_TRUE(reader) << (reader ? std::string() : reader.error());
    if (!reader)
        return nullptr;
    return std::move(reader).value();
}

} // namespace

TEST(SweepRun, AManualRigsCellsHoldWhatWasCountedAndARedoReplacesTheFirstVisit)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("sweep.db"));
    ManualSweep sweep(path);
    SweepRun &run = *sweep.run;

    run.captureCell(0);
    ASSERT_TRUE(sweep.runUntil([](const SweepProgress &p) { return cellDone(p, 0); }));
    run.captureCell(1);
    ASSERT_TRUE(sweep.runUntil([](const SweepProgress &p) { return cellDone(p, 1); }));
    // Between cells (the rig moving) nothing is counted.
    const SweepProgress between = run.progress();
    sweep.board.runFor(2.0);
    EXPECT_EQ(run.progress().readingsByCell, between.readingsByCell);
    // Redo cell 0 whole; start cell 1 again and pause it midway.
    run.captureCell(0);
    EXPECT_EQ(run.progress().readingsOf(0), 0u);
    ASSERT_TRUE(sweep.runUntil([](const SweepProgress &p) { return cellDone(p, 0); }));
    run.captureCell(1);
    ASSERT_TRUE(sweep.runUntil([](const SweepProgress &p) { return p.readingsOf(1) >= 2; }));
    run.pause();
    const SweepProgress live = run.progress();
    EXPECT_TRUE(live.paused);
    EXPECT_FALSE(live.capturing);
    EXPECT_TRUE(live.isComplete(0));
    EXPECT_FALSE(live.isComplete(1));
    EXPECT_EQ(live.completeCells(), 1u);
    EXPECT_EQ(live.nextIncomplete(), std::optional<std::uint32_t>(1));
    sweep.board.runFor(2.0); // paused: nothing counts
    EXPECT_EQ(run.progress().readingsByCell, live.readingsByCell);
    sweep.stop();

    // The file says the same, on its own.
    const std::unique_ptr<SessionReader> reader = openReader(path);
    ASSERT_TRUE(reader);
    Result<RecordedSweepProgress> recorded = readSweepProgress(*reader);
    ASSERT_TRUE(recorded) << recorded.error();
    EXPECT_EQ(recorded->grid, twoCells());
    EXPECT_EQ(recorded->readingsByCell, live.readingsByCell);
    EXPECT_EQ(recorded->completeCells(), 1u);
    Result<SweepCellIndex> index = SweepCellIndex::read(*reader);
    ASSERT_TRUE(index);
    ASSERT_EQ(index->cells().size(), 4u);
    EXPECT_TRUE(index->cells()[0].superseded);
    EXPECT_TRUE(index->cells()[1].superseded);
    EXPECT_FALSE(index->cells()[2].superseded);
    EXPECT_FALSE(index->cells()[3].superseded);
    for (const RecordedSweepCell &cell : index->cells())
        EXPECT_TRUE(cell.fromRig);
    // The covariance map takes each cell's last visit, at the plan's truth.
    Result<CovarianceMap> map = readCovarianceMap(*reader, SweepEstimateSource::Board);
    ASSERT_TRUE(map) << map.error();
    const std::vector<CellFigures> figures = map->figures();
    ASSERT_EQ(figures.size(), 2u);
    for (const CellFigures &cell : figures) {
        const bool first = cell.cell == sweepCellTruth(2.0, 0.0, 0.0);
        EXPECT_TRUE(first || cell.cell == sweepCellTruth(2.0, 45.0, 0.0));
        EXPECT_EQ(static_cast<std::size_t>(cell.readings), live.readingsOf(first ? 0 : 1));
    }
}

TEST(SweepRun, ACellHoldsOnlyTheSourcesReadingsCountedAndTimedLiveAsInTheFile)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("sweep.db"));
    // The static receiver hears neighbours 1 and 2; neighbour 2 is on the rig.
    const SweepSource source{sim::ScenarioConfig{}.defaultBoard(), 2};
    ManualSweep sweep(path, false, {}, source);
    sweep.run->captureCell(0);
    ASSERT_TRUE(sweep.runUntil([](const SweepProgress &p) { return cellDone(p, 0); }));
    const SweepProgress live = sweep.run->progress();
    EXPECT_EQ(live.source, source);
    EXPECT_EQ(live.readingsOf(0), std::size_t{kReadings});
    sweep.stop();

    // The plan names the source beside the grid's keys.
    {
        RecordedFile file(path);
        const QString plan =
            file.value(QStringLiteral("SELECT note FROM markers WHERE kind = 'sweep_plan'")).toString();
        Result<SweepPlan> read = SweepPlan::fromJson(plan.toStdString());
        ASSERT_TRUE(read) << read.error();
        EXPECT_EQ(read->source, source);
        EXPECT_EQ(read->grid, twoCells());
        EXPECT_TRUE(plan.contains(QStringLiteral("\"neighbour_id\":2"))) << plan.toStdString();
    }
    const std::unique_ptr<SessionReader> reader = openReader(path);
    ASSERT_TRUE(reader);
    // The visit holds both neighbours' RPPs; the cell neighbour 2's alone,
    // which the run counted and timed.
    const VisitReadings visit = readingsOfTheVisit(*reader);
    ASSERT_EQ(visit.count.size(), 2u);
    EXPECT_GT(visit.count.at(1), 0u);
    EXPECT_EQ(visit.count.at(2), live.readingsOf(0));
    EXPECT_NEAR(live.readingsPerSecond, visit.readingsPerSecond(2), 1e-6 * visit.readingsPerSecond(2));
    Result<SweepCellIndex> index = SweepCellIndex::read(*reader);
    ASSERT_TRUE(index) << index.error();
    EXPECT_EQ(index->source(), source);
    Result<RecordedSweepProgress> recorded = readSweepProgress(*reader);
    ASSERT_TRUE(recorded) << recorded.error();
    EXPECT_EQ(recorded->source, source);
    EXPECT_EQ(recorded->readingsByCell, live.readingsByCell);
    std::size_t samples = 0;
    EXPECT_EQ(forEachSweepSample(*reader, *index, {}, nullptr,
                                 [&](const SweepSample &reading) {
                                     EXPECT_EQ(reading.sample.neighbourId, 2);
                                     ++samples;
                                     return true;
                                 }),
              std::nullopt);
    EXPECT_EQ(samples, live.readingsOf(0));
    Result<CovarianceMap> map = readCovarianceMap(*reader, SweepEstimateSource::Board);
    ASSERT_TRUE(map) << map.error();
    std::size_t mapped = 0;
    for (const CellFigures &cell : map->figures())
        mapped += static_cast<std::size_t>(cell.readings);
    EXPECT_EQ(mapped, live.readingsOf(0));
}

TEST(SweepRun, APlanWithoutASourceCountsEveryNeighboursReadingsAsBefore)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("sweep.db"));
    ManualSweep sweep(path);
    sweep.run->captureCell(0);
    ASSERT_TRUE(sweep.runUntil([](const SweepProgress &p) { return cellDone(p, 0); }));
    const SweepProgress live = sweep.run->progress();
    EXPECT_FALSE(live.source);
    sweep.stop();

    const std::unique_ptr<SessionReader> reader = openReader(path);
    ASSERT_TRUE(reader);
    const VisitReadings visit = readingsOfTheVisit(*reader);
    std::size_t all = 0;
    for (const auto &[neighbour, readings] : visit.count)
        all += readings;
    EXPECT_EQ(all, live.readingsOf(0));
    Result<SweepCellIndex> index = SweepCellIndex::read(*reader);
    ASSERT_TRUE(index) << index.error();
    EXPECT_FALSE(index->source());
    Result<RecordedSweepProgress> recorded = readSweepProgress(*reader);
    ASSERT_TRUE(recorded) << recorded.error();
    EXPECT_FALSE(recorded->source);
    EXPECT_EQ(recorded->readingsByCell, live.readingsByCell);
}

TEST(SweepRun, AResumedFileGoesOnFromItsCellsWithTheBoardInANewSlot)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("sweep.db"));
    {
        ManualSweep sweep(path);
        sweep.run->captureCell(0);
        ASSERT_TRUE(sweep.runUntil([](const SweepProgress &p) { return cellDone(p, 0); }));
        sweep.stop();
    }
    std::map<std::uint32_t, std::size_t> earlier;
    {
        const std::unique_ptr<SessionReader> reader = openReader(path);
        ASSERT_TRUE(reader);
        Result<RecordedSweepProgress> recorded = readSweepProgress(*reader);
        ASSERT_TRUE(recorded) << recorded.error();
        EXPECT_EQ(recorded->completeCells(), 1u);
        EXPECT_TRUE(recorded->boardId.has_value());
        earlier = recorded->readingsByCell;
    }
    SweepProgress live;
    {
        ManualSweep sweep(path, true, earlier);
        EXPECT_EQ(sweep.recorder.fileSlot(sweep.board.slot()), sweep.board.slot() + 1);
        EXPECT_EQ(sweep.run->progress().nextIncomplete(), std::optional<std::uint32_t>(1));
        sweep.run->captureCell(1);
        ASSERT_TRUE(sweep.runUntil([](const SweepProgress &p) { return cellDone(p, 1); }));
        live = sweep.run->progress();
        EXPECT_EQ(live.completeCells(), 2u);
        sweep.stop();
    }
    RecordedFile file(path);
    EXPECT_EQ(file.count(QStringLiteral("meta WHERE key = 'resumed_utc'")), 1);
    EXPECT_EQ(file.count(QStringLiteral("meta WHERE key = 'closed_utc'")), 1);
    EXPECT_EQ(file.count(QStringLiteral("boards")), 2); // the board, once per run
    EXPECT_EQ(file.count(QStringLiteral("frames WHERE slot = 1")) > 0, true);
    const std::unique_ptr<SessionReader> reader = openReader(path);
    ASSERT_TRUE(reader);
    Result<RecordedSweepProgress> recorded = readSweepProgress(*reader);
    ASSERT_TRUE(recorded) << recorded.error();
    EXPECT_EQ(recorded->readingsByCell, live.readingsByCell);
    EXPECT_EQ(recorded->completeCells(), 2u);
}

TEST(SweepRun, ARedoAfterAResumeReplacesTheSameBoardsEarlierVisit)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("sweep.db"));
    {
        ManualSweep sweep(path);
        sweep.run->captureCell(0);
        ASSERT_TRUE(sweep.runUntil([](const SweepProgress &p) { return cellDone(p, 0); }));
        sweep.stop();
    }
    {
        ManualSweep sweep(path, true, {{0, kReadings}});
        sweep.run->captureCell(0);
        ASSERT_TRUE(sweep.runUntil([](const SweepProgress &p) { return p.readingsOf(0) >= 1; }));
        sweep.run->pause();
        sweep.stop();
    }
    const std::unique_ptr<SessionReader> reader = openReader(path);
    ASSERT_TRUE(reader);
    Result<SweepCellIndex> index = SweepCellIndex::read(*reader);
    ASSERT_TRUE(index);
    ASSERT_EQ(index->cells().size(), 2u);
    EXPECT_NE(index->cells()[0].slot, index->cells()[1].slot);
    EXPECT_TRUE(index->cells()[0].superseded);
    Result<RecordedSweepProgress> recorded = readSweepProgress(*reader);
    ASSERT_TRUE(recorded);
    EXPECT_FALSE(recorded->isComplete(0));
}

TEST(SweepRun, FollowingTheBoardCountsEveryReadingAfterEachOfItsMarkers)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("sweep.db"));
    sim::ScenarioConfig scenario;
    scenario.kind = sim::ScenarioKind::Sweep;
    static_cast<SweepGrid &>(scenario.sweep) = twoCells();
    StationState state;
    Pipeline pipeline{state};
    Recorder recorder;
    ASSERT_EQ(recorder.start(path), std::nullopt);
    pipeline.setRecorder(&recorder);
    VirtualBoard board(pipeline, scenario, scenario.defaultBoard(), VirtualBoard::HostTimes::Clock);
    SweepRunOptions options;
    options.slot = board.slot();
    options.grid = twoCells();
    options.followBoard = true;
    options.path = path;
    SweepRun run(options, pipeline.session(board.slot()), recorder, {});
    QObject::connect(&pipeline, &Pipeline::sampleAdded, &run, &SweepRun::addSample);
    run.start();
    run.pause(); // a board that moves its rig itself is not paused
    EXPECT_FALSE(run.progress().paused);
    for (int step = 0; step < 300 && run.progress().completeCells() < 2; ++step)
        board.runFor(0.1);
    board.runFor(3.0); // the board's sweep runs out
    const SweepProgress live = run.progress();
    EXPECT_EQ(live.completeCells(), 2u);
    run.finish();
    pipeline.setRecorder(nullptr);
    ASSERT_TRUE(recorder.stop());

    const std::unique_ptr<SessionReader> reader = openReader(path);
    ASSERT_TRUE(reader);
    Result<RecordedSweepProgress> recorded = readSweepProgress(*reader);
    ASSERT_TRUE(recorded) << recorded.error();
    EXPECT_EQ(recorded->readingsByCell, live.readingsByCell);
}

TEST(SweepRun, ABoardThatSweepsByItselfFailsAManualRigSweep)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("sweep.db"));
    sim::ScenarioConfig scenario;
    scenario.kind = sim::ScenarioKind::Sweep;
    StationState state;
    Pipeline pipeline{state};
    Recorder recorder;
    ASSERT_EQ(recorder.start(path), std::nullopt);
    VirtualBoard board(pipeline, scenario, scenario.defaultBoard(), VirtualBoard::HostTimes::Clock);
    SweepRunOptions options;
    options.slot = board.slot();
    options.grid = twoCells();
    options.path = path;
    SweepRun run(options, pipeline.session(board.slot()), recorder, {});
    QString failure;
    QObject::connect(&run, &SweepRun::failed, [&failure](const QString &reason) { failure = reason; });
    run.start();
    board.runFor(3.0);
    EXPECT_TRUE(failure.contains(QStringLiteral("cell markers"))) << failure.toStdString();
    ASSERT_TRUE(recorder.stop());
}

TEST(Recorder, ContinuingRefusesAMissingFileAndAFileThatIsNoSessionAndLeavesThemAlone)
{
    QTemporaryDir folder;
    Recorder recorder;
    RecorderOptions options;
    options.append = true;
    const QString missing = folder.filePath(QStringLiteral("missing.db"));
    const std::optional<QString> noFile = recorder.start(missing, options);
    ASSERT_TRUE(noFile);
    EXPECT_TRUE(noFile->contains(QStringLiteral("no such file"))) << noFile->toStdString();
    EXPECT_FALSE(QFile::exists(missing));

    const QString text = folder.filePath(QStringLiteral("notes.db"));
    {
        QFile file(text);
        ASSERT_TRUE(file.open(QIODevice::WriteOnly));
        file.write("not a session\n");
    }
    const std::optional<QString> notSession = recorder.start(text, options);
    ASSERT_TRUE(notSession);
    EXPECT_TRUE(notSession->contains(QStringLiteral("notes.db"))) << notSession->toStdString();
    QFile file(text);
    ASSERT_TRUE(file.open(QIODevice::ReadOnly));
    EXPECT_EQ(file.readAll(), QByteArray("not a session\n"));
}

TEST(SessionSweep, ASweepWithoutThePlanOfTheWizardCannotBeResumed)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("plain.db"));
    {
        Recorder recorder;
        ASSERT_EQ(recorder.start(path), std::nullopt);
        recorder.addMarker(QStringLiteral("just a note"));
        ASSERT_TRUE(recorder.stop());
    }
    const std::unique_ptr<SessionReader> reader = openReader(path);
    ASSERT_TRUE(reader);
    Result<RecordedSweepProgress> recorded = readSweepProgress(*reader);
    ASSERT_FALSE(recorded);
    EXPECT_NE(recorded.error().find("no sweep_plan marker"), std::string::npos) << recorded.error();
}
