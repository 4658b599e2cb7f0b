// SimulatedSweepRecording: the sweep scenario stepped as fast as the
// computer allows into a session file (`reloki sweep --simulate`): every
// cell swept, the rig board's readings counted, the file closed with the
// frames of a sweep that ran in real time; a stop ends it early, closed.
#include "SessionReader.h"
#include "SessionSweep.h"
#include "SimulatedSweepRecording.h"
#include "WaitFor.h"

#include <QSignalSpy>
#include <QTemporaryDir>

#include <gtest/gtest.h>

using namespace reloki;
using namespace reloki::sim;

namespace {

constexpr int kReadings = 4;

/// The sweep scenario on two cells at 2 m: pan 0 and 45 deg, tilt 0.
ScenarioConfig twoCellSweep()
{
    ScenarioConfig scenario;
    scenario.kind = ScenarioKind::Sweep;
    scenario.sweep.readingsPerCell = kReadings;
    // The coarse grid's 45 deg steps, on one range and one tilt.
    SweepGrid grid = *SweepGrid::named("coarse");
    grid.panMinDeg = 0.0;
    grid.panMaxDeg = 45.0;
    grid.tiltMinDeg = grid.tiltMaxDeg = 0.0;
    grid.rangeMinM = grid.rangeMaxM = 2.0;
    scenario.sweep.takeCellsOf(grid);
    return scenario;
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
