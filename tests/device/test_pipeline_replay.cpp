// PipelineReplay: a recording through a pipeline of its own with no window
// (`reloki replay`): every station estimate delivered with its board's id,
// one end (at the end of the file or on a stop request), and the refusal
// of overrides a board's estimator cannot take.
#include "PipelineReplay.h"
#include "SessionFixture.h"
#include "SessionReaderCsv.h"

#include <QSignalSpy>
#include <QTemporaryDir>

#include <gtest/gtest.h>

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
    ASSERT_FALSE(replay.addBoards({1.0, {}, nullptr}).has_value()); // real time: far from the end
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
    EXPECT_FALSE(refusal->problem.isEmpty());
}
