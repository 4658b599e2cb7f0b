// PipelineReplay: a recording through a pipeline of its own with no window
// (`reloki replay`): every station estimate delivered with its board's id,
// one end (at the end of the file or on a stop request), and the refusal
// of overrides a board's estimator cannot take, and the swarm poses of a
// live recording recomputed as they were.
#include "LiveSwarm.h"
#include "PipelineReplay.h"
#include "SessionFixture.h"
#include "SessionReaderCsv.h"

#include <QRegularExpression>
#include <QSignalSpy>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cmath>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr int kTimeoutMs = 120'000;

std::unique_ptr<ReplayClock> openClock(const QString &path)
{
    Result<std::unique_ptr<ReplayClock>> opened = ReplayClock::open(path);
    EXPECT_TRUE(opened) << opened.error();
    return opened ? std::move(opened).value() : nullptr;
}

// A recording of `durationS` seconds of the paper scenario in `dir`.
QString recordFixture(const QTemporaryDir &dir, double durationS)
{
    const QString path = dir.filePath(QStringLiteral("session.db"));
    SessionFixtureOptions options;
    options.durationS = durationS;
    EXPECT_EQ(writeSessionFixture(path, options), "");
    return path;
}

} // namespace

TEST(PipelineReplay, DeliversTheRecordedStationEstimatesAndEndsOnceAtTheEnd)
{
    QTemporaryDir dir;
    const QString path = recordFixture(dir, 6.0);
    std::vector<std::string> recorded;
    {
        Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
        ASSERT_TRUE(reader) << reader.error();
        ASSERT_FALSE((*reader)->forEachEstimate(
            [&](const SessionEstimate &row) {
                recorded.push_back(formatEstimateCsv(row));
                return true;
            },
            "station"));
    }
    ASSERT_GT(recorded.size(), 100u);

    const std::atomic<bool> stop = false;
    PipelineReplay replay(openClock(path), stop);
    std::vector<std::string> rows;
    QObject::connect(&replay, &PipelineReplay::estimate, &replay, [&rows](const NeighbourSample &sample, int boardId) {
        rows.push_back(formatEstimateCsv(stationEstimateOf(sample, boardId)));
    });
    QSignalSpy finished(&replay, &PipelineReplay::finished);
    QSignalSpy failed(&replay, &PipelineReplay::failed);
    ASSERT_FALSE(replay.addBoards({}).has_value());
    replay.play();
    ASSERT_TRUE(finished.wait(kTimeoutMs));
    EXPECT_EQ(finished.count(), 1);
    EXPECT_EQ(failed.count(), 0);
    EXPECT_EQ(rows, recorded);
    EXPECT_NEAR(replay.replayedS(), static_cast<double>(replay.clock().durationUs()) / 1e6, 1e-9);
    EXPECT_GT(replay.clock().framesDelivered(), 0u);
    EXPECT_GT(replay.wallS(), 0.0);
}

TEST(PipelineReplay, AStopRequestEndsItWhereItStands)
{
    QTemporaryDir dir;
    const QString path = recordFixture(dir, 20.0);
    std::atomic<bool> stop = false;
    PipelineReplay replay(openClock(path), stop);
    QSignalSpy finished(&replay, &PipelineReplay::finished);
    ASSERT_FALSE(replay.addBoards({1.0, {}, nullptr, std::nullopt}).has_value()); // real time: far from the end
    replay.play();
    stop = true;
    ASSERT_TRUE(finished.wait(kTimeoutMs));
    EXPECT_EQ(finished.count(), 1);
    EXPECT_LT(replay.replayedS(), 10.0);
    EXPECT_FALSE(replay.clock().isPlaying());
}

TEST(PipelineReplay, RefusesOverridesABoardsEstimatorCannotTake)
{
    QTemporaryDir dir;
    const QString path = recordFixture(dir, 2.0);
    const std::atomic<bool> stop = false;
    PipelineReplay replay(openClock(path), stop);
    PipelineReplayOptions flat;
    flat.overrides = {{"array.kind", std::int32_t{2}}};
    for (const char *name : {"array.a1_z_mm", "array.a2_z_mm", "array.a3_z_mm", "array.a4_z_mm"})
        flat.overrides[name] = 0.0;
    const std::optional<BoardRefusal> refusal = replay.addBoards(flat);
    ASSERT_TRUE(refusal.has_value());
    EXPECT_EQ(refusal->slot, 0);
    // Named by its board id, the one a user knows.
    EXPECT_TRUE(QRegularExpression(QStringLiteral("^board \\d+$")).match(refusal->board).hasMatch())
        << refusal->board.toStdString();
    EXPECT_FALSE(refusal->problem.isEmpty());
}

TEST(PipelineReplay, RecomputesTheSwarmPosesALiveRunRecorded)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("swarm.db"));
    const SwarmFeedSettings settings{.estimator = {.referenceBoardId = 1, .upright = true}};
    const std::vector<SwarmPose> live = recordLiveSwarm(path, 12.0, settings);
    ASSERT_GT(live.size(), 120u); // three boards, an update every 0.2 s

    std::vector<SessionSwarmPose> recorded;
    {
        Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
        ASSERT_TRUE(reader) << reader.error();
        ASSERT_FALSE((*reader)->forEachSwarmPose([&](const SessionSwarmPose &row) {
            recorded.push_back(row);
            return true;
        }));
    }
    ASSERT_EQ(recorded.size(), live.size()); // the tap wrote every update

    const std::atomic<bool> stop = false;
    PipelineReplay replay(openClock(path), stop);
    std::vector<SwarmPose> replayed;
    QObject::connect(&replay, &PipelineReplay::swarmUpdated, &replay, [&](const std::vector<SwarmPose> &poses) {
        replayed.insert(replayed.end(), poses.begin(), poses.end());
    });
    QSignalSpy finished(&replay, &PipelineReplay::finished);
    PipelineReplayOptions options;
    options.swarm = settings;
    ASSERT_FALSE(replay.addBoards(options).has_value());
    replay.play();
    ASSERT_TRUE(finished.wait(kTimeoutMs));
    // Every recorded update again, then one of the estimates after the
    // live run's last update, solved as the recording ends.
    ASSERT_GE(replayed.size(), recorded.size());
    ASSERT_LE(replayed.size(), recorded.size() + 3);
    std::size_t placed = 0;
    for (std::size_t i = 0; i < recorded.size(); ++i) {
        const SwarmPose &want = recorded[i].pose;
        const SwarmPose &got = replayed[i];
        SCOPED_TRACE(i);
        ASSERT_EQ(std::llround(got.hostTimeS * 1e6), recorded[i].hostUs);
        ASSERT_EQ(got.boardId, want.boardId);
        ASSERT_EQ(got.referenceBoardId, want.referenceBoardId);
        ASSERT_EQ(got.status, want.status);
        if (want.status == SwarmStatus::Unplaced)
            continue;
        ++placed;
        EXPECT_LE((got.positionM - want.positionM).norm(), 1e-9);
        EXPECT_LE(orientationErrorDeg(got.orientation, want.orientation), 1e-7);
        EXPECT_NEAR(got.sigmaPositionM, want.sigmaPositionM, 1e-9);
    }
    EXPECT_GT(placed, recorded.size() / 2);
}
