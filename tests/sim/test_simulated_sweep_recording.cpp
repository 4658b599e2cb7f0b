// SimulatedSweepRecording: the sweep scenario stepped as fast as the
// computer allows into a session file (`reloki sweep --simulate`): every
// cell swept, the rig board's readings counted, the file closed with the
// frames of a sweep that ran in real time; a stop ends it early, closed.
// SweepEstimates: such a file read back (forEachSweepSample), its
// readings estimated on every core and handed on in recording order.
#include "SessionReader.h"
#include "SessionSweep.h"
#include "SimulatedSweepRecording.h"
#include "WaitFor.h"

#include <QSignalSpy>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <map>
#include <utility>

using namespace reloki;
using namespace reloki::sim;

namespace {

constexpr int kReadings = 4;

/// The sweep scenario on two cells at 2 m: pan 0 and 45 deg, tilt 0.
ScenarioConfig twoCellSweep(int readingsPerCell = kReadings)
{
    ScenarioConfig scenario;
    scenario.kind = ScenarioKind::Sweep;
    scenario.sweep.readingsPerCell = readingsPerCell;
    // The coarse grid's 45 deg steps, on one range and one tilt.
    SweepGrid grid = *SweepGrid::named("coarse");
    grid.panMinDeg = 0.0;
    grid.panMaxDeg = 45.0;
    grid.tiltMinDeg = grid.tiltMaxDeg = 0.0;
    grid.rangeMinM = grid.rangeMaxM = 2.0;
    scenario.sweep.takeCellsOf(grid);
    return scenario;
}

/// Records the two-cell sweep at `path`; false (and a failed check) when
/// it did not finish complete.
bool recordSweep(const QString &path, int readingsPerCell)
{
    const std::atomic<bool> stop{false};
    SimulatedSweepRecording sweep(twoCellSweep(readingsPerCell), stop);
    std::optional<SimulatedSweepOutcome> outcome;
    QObject::connect(&sweep, &SimulatedSweepRecording::finished,
                     [&](const SimulatedSweepOutcome &ended) { outcome = ended; });
    EXPECT_FALSE(sweep.start(path, {}).has_value());
    EXPECT_TRUE(reloki::test::waitFor([&] { return outcome.has_value(); }, 120'000));
    return outcome && outcome->closed && outcome->complete;
}

} // namespace

TEST(SimulatedSweepRecording, SweepsEveryCellIntoAClosedFileWithEachCellsReadings)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("sweep.db"));
    const std::atomic<bool> stop{false};
    SimulatedSweepRecording sweep(twoCellSweep(), stop);
    QSignalSpy progressed(&sweep, &SimulatedSweepRecording::progressed);
    std::optional<SimulatedSweepOutcome> outcome;
    QObject::connect(&sweep, &SimulatedSweepRecording::finished,
                     [&](const SimulatedSweepOutcome &ended) { outcome = ended; });
    ASSERT_FALSE(sweep.start(path, {}).has_value());
    ASSERT_TRUE(reloki::test::waitFor([&] { return outcome.has_value(); }, 60'000));

    EXPECT_TRUE(outcome->closed);
    EXPECT_TRUE(outcome->complete);
    EXPECT_EQ(outcome->cellCount, 2u);
    EXPECT_EQ(outcome->cellsDone, 2u);
    EXPECT_GE(outcome->readings, 2u * kReadings);
    EXPECT_GT(outcome->framesWritten, 0u);
    // After the last cell the boards ran on for the run-out.
    EXPECT_GE(outcome->simTimeUs, SimulatedSweepRecording::kRunOutUs);
    ASSERT_GE(progressed.count(), 1); // the last report says every cell is done
    EXPECT_EQ(progressed.last().at(0).value<SimulatedSweepProgress>().cellsDone, 2u);

    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    ASSERT_TRUE(reader) << reader.error();
    const Result<SweepCellIndex> cells = SweepCellIndex::read(**reader);
    ASSERT_TRUE(cells) << cells.error();
    EXPECT_EQ(cells->cells().size(), 2u); // one visit a cell, found from the board's markers
}

TEST(SimulatedSweepRecording, AStopEndsTheSweepEarlyWithTheFileClosed)
{
    QTemporaryDir dir;
    std::atomic<bool> stop{true};
    SimulatedSweepRecording sweep(twoCellSweep(), stop);
    std::optional<SimulatedSweepOutcome> outcome;
    QObject::connect(&sweep, &SimulatedSweepRecording::finished,
                     [&](const SimulatedSweepOutcome &ended) { outcome = ended; });
    ASSERT_FALSE(sweep.start(dir.filePath(QStringLiteral("sweep.db")), {}).has_value());
    ASSERT_TRUE(reloki::test::waitFor([&] { return outcome.has_value(); }, 10'000));
    EXPECT_TRUE(outcome->closed);
    EXPECT_FALSE(outcome->complete);
    EXPECT_EQ(outcome->cellsDone, 0u);
}

TEST(SimulatedSweepProgress, TheTimeLeftIsAtThePaceSoFar)
{
    SimulatedSweepProgress progress;
    progress.cellCount = 10;
    progress.wallMs = 2000;
    EXPECT_FALSE(progress.secondsLeft()) << "no pace before the first cell";
    progress.cellsDone = 4;
    EXPECT_DOUBLE_EQ(*progress.secondsLeft(), 3.0);
    progress.cellsDone = 10;
    EXPECT_DOUBLE_EQ(*progress.secondsLeft(), 0.0);
}

TEST(SweepEstimates, EveryReadingComesInRecordingOrderAsTheLivePipelineEstimatedIt)
{
    // Enough readings for many batches of frames (2,048 a batch, three
    // batches at a time on the pool): each reading's estimate is the one
    // the live pipeline recorded for its RPP, and they come in the order
    // the file holds them.
    constexpr int kManyReadings = 3000;
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("sweep.db"));
    ASSERT_TRUE(recordSweep(path, kManyReadings));
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    ASSERT_TRUE(reader) << reader.error();
    const Result<SweepCellIndex> cells = SweepCellIndex::read(**reader);
    ASSERT_TRUE(cells) << cells.error();

    // The station's recorded estimates, by host time and neighbour (one
    // RPP of a neighbour per step).
    std::map<std::pair<qint64, int>, SessionEstimate> recorded;
    ASSERT_EQ((*reader)->forEachEstimate(
                  [&](const SessionEstimate &row) {
                      EXPECT_TRUE(recorded.try_emplace({row.hostUs, row.neighbourId}, row).second)
                          << "two RPPs of neighbour " << row.neighbourId << " at " << row.hostUs;
                      return true;
                  },
                  std::string("station")),
              std::nullopt);

    std::size_t visited = 0;
    std::size_t withBearing = 0;
    qint64 lastHostUs = std::numeric_limits<qint64>::min();
    ASSERT_EQ(
        forEachSweepSample(**reader, *cells, {}, nullptr,
                           [&](const SweepSample &reading) {
                               ++visited;
                               EXPECT_GE(reading.sample.hostTimeUs, lastHostUs) << "reading " << visited;
                               lastHostUs = reading.sample.hostTimeUs;
                               const auto row = recorded.find({reading.sample.hostTimeUs, reading.sample.neighbourId});
                               EXPECT_NE(row, recorded.end()) << "reading " << visited;
                               if (row == recorded.end())
                                   return true;
                               const SessionEstimate estimate = stationEstimateOf(reading.sample);
                               EXPECT_EQ(estimate.azDeg, row->second.azDeg) << "reading " << visited;
                               EXPECT_EQ(estimate.elDeg, row->second.elDeg) << "reading " << visited;
                               EXPECT_EQ(estimate.status, row->second.status) << "reading " << visited;
                               withBearing += estimate.azDeg ? 1 : 0;
                               return true;
                           }),
        std::nullopt);
    EXPECT_GE(visited, 2u * kManyReadings);
    EXPECT_GT(withBearing, visited / 2);

    // A visit that stops: no reading after it, and the walk ends cleanly
    // with estimates of later batches still on the pool.
    std::size_t untilStop = 0;
    EXPECT_EQ(
        forEachSweepSample(**reader, *cells, {}, nullptr, [&](const SweepSample &) { return ++untilStop < 2500; }),
        std::nullopt);
    EXPECT_EQ(untilStop, 2500u);
}
