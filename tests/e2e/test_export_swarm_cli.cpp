// `reloki export FILE.db --csv OUT.csv --what swarm` as a user runs it: the
// recorded swarm poses, one row per board per update, and the header alone
// for a recording without any (a version-2 file too).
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
