// `reloki export FILE.db --csv OUT.csv --what swarm` as a user runs it: the
// recorded swarm poses, one row per board per update, and the header alone
// for a recording without any (a version-2 file too); and a live run's
// recording, whose poses `reloki swarm FILE.db` computes again.
#include "LiveSwarm.h"
#include "Recorder.h"
#include "RelokiRun.h"
#include "SessionFixture.h"
#include "SessionReaderCsv.h"
#include "SwarmCsv.h"

#include <QFile>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cmath>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr int kTimeoutMs = 120'000;

CliRun exportSwarm(const QString &recording, const QString &output)
{
    return runReloki({QStringLiteral("export"), recording, QStringLiteral("--csv"), output, QStringLiteral("--what"),
                      QStringLiteral("swarm")},
                     kTimeoutMs);
}

SwarmPose pose(std::uint16_t boardId, double hostTimeS, SwarmStatus status)
{
    SwarmPose p;
    p.hostTimeS = hostTimeS;
    p.boardId = boardId;
    p.referenceBoardId = 3;
    p.status = status;
    if (status == SwarmStatus::Unplaced) {
        p.positionM = Eigen::Vector3d::Constant(std::nan(""));
        p.orientation = Eigen::Quaterniond(std::nan(""), std::nan(""), std::nan(""), std::nan(""));
        p.sigmaPositionM = std::nan("");
        return p;
    }
    p.positionM = Eigen::Vector3d(2.5, 0.5 * boardId, 0.0);
    p.orientation = quaternionFromYawPitchRoll({90.0, 0.0, 0.0});
    p.sigmaPositionM = 0.25;
    return p;
}

} // namespace

TEST(ExportSwarmCli, WritesEveryRecordedPoseWithTheSwarmColumns)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("swarm.db"));
    {
        Recorder recorder;
        ASSERT_EQ(recorder.start(path), std::nullopt);
        recorder.recordSwarmPoses({pose(3, 1718000001.0, SwarmStatus::Ok), pose(1, 1718000001.0, SwarmStatus::Ok),
                                   pose(2, 1718000001.0, SwarmStatus::Unplaced)});
        recorder.recordSwarmPoses({pose(1, 1718000001.5, SwarmStatus::Underdetermined)});
        ASSERT_TRUE(recorder.stop(QStringLiteral("duration")));
    }
    const QString out = dir.filePath(QStringLiteral("swarm.csv"));
    const CliRun run = exportSwarm(path, out);
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("exported 4 swarm poses to "))) << describe(run);

    const QStringList lines = readLines(out);
    ASSERT_EQ(lines.size(), 5);
    EXPECT_EQ(lines[0],
              QStringLiteral("host_time_s,board_id,x_m,y_m,z_m,yaw_deg,pitch_deg,roll_deg,sigma_pos_m,status"));
    EXPECT_TRUE(lines[1].startsWith(QStringLiteral("1718000001,3,2.5,1.5,0,"))) << lines[1].toStdString();
    const QStringList fields = lines[2].split(QLatin1Char(','));
    ASSERT_EQ(fields.size(), 10);
    EXPECT_NEAR(fields[5].toDouble(), 90.0, 1e-9);
    EXPECT_NEAR(fields[6].toDouble(), 0.0, 1e-9);
    EXPECT_NEAR(fields[7].toDouble(), 0.0, 1e-9);
    EXPECT_EQ(fields[8], QStringLiteral("0.25"));
    EXPECT_EQ(fields[9], QStringLiteral("ok"));
    EXPECT_EQ(lines[3], QStringLiteral("1718000001,2,,,,,,,,unplaced"));
    EXPECT_TRUE(lines[4].startsWith(QStringLiteral("1718000001.5,1,"))) << lines[4].toStdString();
    EXPECT_TRUE(lines[4].endsWith(QStringLiteral(",underdetermined"))) << lines[4].toStdString();
}

TEST(ExportSwarmCli, ARecordingWithoutSwarmPosesGivesTheHeaderAlone)
{
    for (const int version : {session::kSchemaVersion, 2}) {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("session.db"));
        SessionFixtureOptions options;
        options.durationS = 3.0;
        options.schemaVersion = version;
        ASSERT_EQ(writeSessionFixture(path, options), "");
        const QString out = dir.filePath(QStringLiteral("swarm.csv"));
        const CliRun run = exportSwarm(path, out);
        ASSERT_EQ(run.exitCode, 0) << "version " << version << "\n" << describe(run);
        EXPECT_TRUE(run.out.contains(QStringLiteral("exported 0 swarm poses to "))) << describe(run);
        EXPECT_EQ(readLines(out), QStringList{QString::fromLatin1(kSwarmCsvHeader.data(),
                                                                  static_cast<qsizetype>(kSwarmCsvHeader.size()))})
            << "version " << version;
    }
}

TEST(ExportSwarmCli, ReplayingALiveRecordingGivesTheRecordedPosesAgain)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("live.db"));
    ASSERT_FALSE(
        recordLiveSwarm(path, 8.0, SwarmFeedSettings{.estimator = {.referenceBoardId = 1, .upright = true}}).empty());
    const QString exported = dir.filePath(QStringLiteral("recorded.csv"));
    const CliRun exportRun = exportSwarm(path, exported);
    ASSERT_EQ(exportRun.exitCode, 0) << describe(exportRun);
    const QString replayed = dir.filePath(QStringLiteral("replayed.csv"));
    const CliRun swarmRun =
        runReloki({QStringLiteral("swarm"), path, QStringLiteral("--reference"), QStringLiteral("1"),
                   QStringLiteral("--upright"), QStringLiteral("--csv"), replayed},
                  kTimeoutMs);
    ASSERT_EQ(swarmRun.exitCode, 0) << describe(swarmRun);

    const QStringList recordedLines = readLines(exported);
    const QStringList replayedLines = readLines(replayed);
    ASSERT_GT(recordedLines.size(), 90);
    EXPECT_EQ(replayedLines.front(), recordedLines.front());
    // Every recorded row again, then the update of the estimates after the
    // live run's last one, solved as the recording ends.
    ASSERT_GE(replayedLines.size(), recordedLines.size());
    ASSERT_LE(replayedLines.size(), recordedLines.size() + 3);
    for (qsizetype i = 1; i < recordedLines.size(); ++i) {
        const QStringList want = recordedLines[i].split(QLatin1Char(','));
        const QStringList got = replayedLines[i].split(QLatin1Char(','));
        ASSERT_EQ(got.size(), 10) << replayedLines[i].toStdString();
        ASSERT_EQ(want.size(), 10) << recordedLines[i].toStdString();
        // The recording keeps host time in microseconds.
        EXPECT_NEAR(got[0].toDouble(), want[0].toDouble(), 1e-6) << i;
        EXPECT_EQ(got[1], want[1]) << i;
        EXPECT_EQ(got[9], want[9]) << i;
        for (int cell = 2; cell < 9; ++cell) {
            EXPECT_EQ(got[cell].isEmpty(), want[cell].isEmpty()) << i << " " << cell;
            EXPECT_NEAR(got[cell].toDouble(), want[cell].toDouble(), cell <= 4 ? 1e-9 : 1e-7) << i << " " << cell;
        }
    }
}
