// The window's activities as services, without a window: a recording and
// a sweep exclude each other, a resumed sweep belongs to the board whose
// file it is, calibration and replay refuse what they cannot do, and the
// swarm frame is computed in the pipeline thread and shown in the snapshot.

#include "CalibrationService.h"
#include "EstimationService.h"
#include "RecordingService.h"
#include "ReplayService.h"
#include "StationFixture.h"
#include "SweepService.h"

#include <QSignalSpy>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <algorithm>

using namespace reloki;
using namespace reloki::test;

namespace {

SweepRunOptions sweepTo(const QString &path, bool resume = false)
{
    SweepRunOptions options;
    options.slot = 0;
    // Two cells at 2 m: pan 0 and 45 deg, tilt 0.
    options.grid = SweepGrid{.panMinDeg = 0.0,
                             .panMaxDeg = 45.0,
                             .panStepDeg = 45.0,
                             .tiltMinDeg = 0.0,
                             .tiltMaxDeg = 0.0,
                             .rangeMinM = 2.0,
                             .rangeMaxM = 2.0,
                             .readingsPerCell = 5};
    options.path = path;
    options.resume = resume;
    return options;
}

QString firstString(const QSignalSpy &spy) { return spy.isEmpty() ? QString() : spy.at(0).at(0).toString(); }

TEST(SweepService, DoesNotStartWhileARecordingRuns)
{
    QTemporaryDir folder;
    ServicesStation station;
    ASSERT_TRUE(station.waitConnected());
    RecordingService &recording = station.host.recording();
    SweepService &sweep = station.host.sweep();
    QSignalSpy started(&recording, &RecordingService::started);
    QSignalSpy stopped(&recording, &RecordingService::stopped);
    QSignalSpy failed(&sweep, &SweepService::failed);

    recording.start(folder.path());
    ASSERT_TRUE(waitFor([&] { return started.count() == 1; }, kBoardTimeoutMs));
    sweep.start(sweepTo(folder.filePath(QStringLiteral("sweep.db"))));
    ASSERT_TRUE(waitFor([&] { return failed.count() == 1; }, kBoardTimeoutMs));
    EXPECT_TRUE(firstString(failed).startsWith(QStringLiteral("a recording is running (%1)").arg(firstString(started))))
        << firstString(failed).toStdString();
    EXPECT_EQ(started.count(), 1);

    recording.stop();
    ASSERT_TRUE(waitFor([&] { return stopped.count() == 1; }, kBoardTimeoutMs));
    EXPECT_EQ(stopped.at(0).at(2).toString(), QString());
}

TEST(SweepService, RecordsItsOwnFileAndARecordingWaitsForItsEnd)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("sweep.db"));
    ServicesStation station;
    ASSERT_TRUE(station.waitConnected());
    RecordingService &recording = station.host.recording();
    SweepService &sweep = station.host.sweep();
    QSignalSpy started(&recording, &RecordingService::started);
    QSignalSpy recordingStopped(&recording, &RecordingService::stopped);
    QSignalSpy progressed(&sweep, &SweepService::progressed);
    QSignalSpy failed(&sweep, &SweepService::failed);
    QSignalSpy sweepStopped(&sweep, &SweepService::stopped);
    QSignalSpy hostSweepStopped(&station.host, &PipelineHost::sweepStopped);

    sweep.start(sweepTo(path));
    ASSERT_TRUE(waitFor([&] { return started.count() == 1 && progressed.count() > 0; }, kBoardTimeoutMs));
    EXPECT_EQ(firstString(started), path);

    // Neither a recording nor a second sweep starts beside it.
    recording.start(folder.filePath(QStringLiteral("recordings")));
    sweep.start(sweepTo(folder.filePath(QStringLiteral("second.db"))));
    ASSERT_TRUE(waitFor([&] { return failed.count() == 1; }, kBoardTimeoutMs));
    EXPECT_EQ(firstString(failed), QStringLiteral("a sweep is running already"));
    EXPECT_EQ(started.count(), 1);

    sweep.stop();
    ASSERT_TRUE(waitFor([&] { return sweepStopped.count() == 1 && recordingStopped.count() == 1; }, kBoardTimeoutMs));
    EXPECT_EQ(firstString(sweepStopped), path);
    EXPECT_EQ(firstString(recordingStopped), path);
    EXPECT_EQ(recordingStopped.at(0).at(2).toString(), QString());
    ASSERT_TRUE(waitFor([&] { return hostSweepStopped.count() == 1; }, kBoardTimeoutMs));
    EXPECT_EQ(failed.count(), 1); // stopped by the user: no failure

    // Once it has ended, a recording starts again.
    recording.start(folder.filePath(QStringLiteral("recordings")));
    ASSERT_TRUE(waitFor([&] { return started.count() == 2; }, kBoardTimeoutMs));
    recording.stop();
    ASSERT_TRUE(waitFor([&] { return recordingStopped.count() == 2; }, kBoardTimeoutMs));
}

TEST(SweepService, StoppingItsRecordingEndsTheSweep)
{
    QTemporaryDir folder;
    ServicesStation station;
    ASSERT_TRUE(station.waitConnected());
    SweepService &sweep = station.host.sweep();
    QSignalSpy started(&station.host.recording(), &RecordingService::started);
    QSignalSpy failed(&sweep, &SweepService::failed);
    sweep.start(sweepTo(folder.filePath(QStringLiteral("sweep.db"))));
    ASSERT_TRUE(waitFor([&] { return started.count() == 1; }, kBoardTimeoutMs));
    station.host.recording().stop();
    ASSERT_TRUE(waitFor([&] { return failed.count() == 1; }, kBoardTimeoutMs));
    EXPECT_EQ(firstString(failed), QStringLiteral("the sweep's recording was stopped"));
}

TEST(SweepService, AResumedSweepBelongsToTheBoardOfItsFile)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("sweep.db"));
    {
        ServicesStation station({3});
        ASSERT_TRUE(station.waitConnected());
        QSignalSpy progressed(&station.host.sweep(), &SweepService::progressed);
        QSignalSpy stopped(&station.host.sweep(), &SweepService::stopped);
        station.host.sweep().start(sweepTo(path));
        ASSERT_TRUE(waitFor([&] { return progressed.count() > 0; }, kBoardTimeoutMs));
        station.host.sweep().stop();
        ASSERT_TRUE(waitFor([&] { return stopped.count() == 1; }, kBoardTimeoutMs));
    }
    ServicesStation other({1});
    ASSERT_TRUE(other.waitConnected());
    QSignalSpy failed(&other.host.sweep(), &SweepService::failed);
    QSignalSpy started(&other.host.recording(), &RecordingService::started);
    other.host.sweep().start(sweepTo(path, true));
    ASSERT_TRUE(waitFor([&] { return failed.count() == 1; }, kBoardTimeoutMs));
    EXPECT_EQ(firstString(failed), QStringLiteral("%1 holds the sweep of board 3; the board chosen is 1").arg(path));
    EXPECT_EQ(started.count(), 0);
}

TEST(SweepService, ResumingAFileThatIsNoRecordingIsRefused)
{
    QTemporaryDir folder;
    ServicesStation station;
    ASSERT_TRUE(station.waitConnected());
    QSignalSpy failed(&station.host.sweep(), &SweepService::failed);
    station.host.sweep().start(sweepTo(folder.filePath(QStringLiteral("missing.db")), true));
    ASSERT_TRUE(waitFor([&] { return failed.count() == 1; }, kBoardTimeoutMs));
    EXPECT_FALSE(firstString(failed).isEmpty());
}

TEST(CalibrationService, ASlotWithoutABoardFails)
{
    ServicesStation station;
    QSignalSpy failed(&station.host.calibration(), &CalibrationService::failed);
    station.host.calibration().start(4, CalibrationCollectorOptions{});
    ASSERT_TRUE(waitFor([&] { return failed.count() == 1; }, kBoardTimeoutMs));
    EXPECT_EQ(failed.at(0).at(0).toInt(), 4);
    EXPECT_EQ(failed.at(0).at(1).toString(), QStringLiteral("no such board is connected"));
}

TEST(CalibrationService, CancelledEndsWithoutAWord)
{
    ServicesStation station;
    ASSERT_TRUE(station.waitConnected());
    CalibrationService &calibration = station.host.calibration();
    QSignalSpy finished(&calibration, &CalibrationService::finished);
    QSignalSpy failed(&calibration, &CalibrationService::failed);
    calibration.start(0, CalibrationCollectorOptions{});
    calibration.cancel();
    // Long enough for the parameters' read that came first to be answered.
    QSignalSpy read(&station.host, &PipelineHost::parametersRead);
    station.host.readParameters(0);
    ASSERT_TRUE(waitFor([&] { return read.count() == 1; }, kBoardTimeoutMs));
    EXPECT_EQ(finished.count(), 0);
    EXPECT_EQ(failed.count(), 0);
}

TEST(EstimationService, TheSwarmFrameIsSolvedInThePipelineThreadAndShownInTheSnapshot)
{
    ServicesStation station({3, 1, 2});
    ASSERT_TRUE(station.waitConnected(3));
    station.host.estimation().setSwarm(SwarmFeedSettings{.estimator = {.referenceBoardId = 1, .upright = true}});
    // Every board of the paper scenario in board 1's frame, board 2 placed.
    const auto placed = [&station] {
        const std::optional<SwarmView> swarm = station.state.snapshot(hostTimeUs(), 10'000'000).swarm;
        if (!swarm || swarm->referenceBoardId != 1 || !swarm->upright)
            return false;
        return std::any_of(swarm->poses.begin(), swarm->poses.end(),
                           [](const SwarmPose &pose) { return pose.boardId == 2 && pose.status == SwarmStatus::Ok; });
    };
    ASSERT_TRUE(waitFor(placed, kBoardTimeoutMs));
    station.host.estimation().setSwarm(std::nullopt);
    ASSERT_TRUE(waitFor([&station] { return !station.state.snapshot(hostTimeUs(), 0).swarm; }, kBoardTimeoutMs));
}

TEST(ReplayService, AMissingRecordingFails)
{
    QTemporaryDir folder;
    StationState state;
    PipelineHost host{state};
    QSignalSpy failed(&host.replay(), &ReplayService::failed);
    QSignalSpy opened(&host.replay(), &ReplayService::opened);
    host.replay().open(folder.filePath(QStringLiteral("missing.db")));
    ASSERT_TRUE(waitFor([&] { return failed.count() == 1; }, kBoardTimeoutMs));
    EXPECT_EQ(opened.count(), 0);
    EXPECT_TRUE(host.shutdown());
}

} // namespace
