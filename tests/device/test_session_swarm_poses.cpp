// Swarm poses in the session recording: the recorder's swarm_poses rows
// read back as written, the CSV export's rows, and version-2 files (before
// the table) read with none and continued as version 3.
#include "Recorder.h"
#include "SessionFixture.h"
#include "SessionReader.h"
#include "SessionReaderCsv.h"
#include "SwarmCsv.h"
#include "SessionSchema.h"

#include <QSqlDatabase>
#include <QSqlQuery>
#include <QStringList>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace reloki;
using namespace reloki::test;

namespace {

SwarmPose placed(std::uint16_t boardId, double hostTimeS)
{
    SwarmPose pose;
    pose.hostTimeS = hostTimeS;
    pose.boardId = boardId;
    pose.referenceBoardId = 3;
    pose.positionM = Eigen::Vector3d(1.25, -0.5, 0.125 * boardId);
    pose.orientation = quaternionFromYawPitchRoll({30.0, 10.0, -5.0});
    pose.sigmaPositionM = 0.0625;
    pose.status = SwarmStatus::Ok;
    return pose;
}

SwarmPose unplaced(std::uint16_t boardId, double hostTimeS)
{
    SwarmPose pose;
    pose.hostTimeS = hostTimeS;
    pose.boardId = boardId;
    pose.referenceBoardId = 3;
    pose.positionM = Eigen::Vector3d::Constant(std::nan(""));
    pose.orientation = Eigen::Quaterniond(std::nan(""), std::nan(""), std::nan(""), std::nan(""));
    pose.sigmaPositionM = std::nan("");
    pose.status = SwarmStatus::Unplaced;
    return pose;
}

/// A short recording as a station before swarm poses wrote it.
std::string writeVersionTwoFile(const QString &path)
{
    SessionFixtureOptions options;
    options.durationS = 3.0;
    options.schemaVersion = 2;
    return writeSessionFixture(path, options);
}

std::vector<SessionSwarmPose> readPoses(const QString &path)
{
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    EXPECT_TRUE(reader) << (reader ? "" : reader.error());
    std::vector<SessionSwarmPose> rows;
    if (!reader)
        return rows;
    EXPECT_EQ((*reader)->forEachSwarmPose([&](const SessionSwarmPose &row) {
        rows.push_back(row);
        return true;
    }),
              std::nullopt);
    return rows;
}

std::vector<std::string> exportedSwarm(const QString &path)
{
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    EXPECT_TRUE(reader);
    std::vector<std::string> lines;
    if (!reader)
        return lines;
    const Result<qint64> rows = exportSessionCsv(**reader, SessionCsvExport::SwarmPoses,
                                                 [&](const std::string &line) { lines.push_back(line); });
    EXPECT_TRUE(rows);
    EXPECT_EQ(rows ? *rows + 1 : -1, static_cast<qint64>(lines.size()));
    return lines;
}

} // namespace

TEST(SessionSwarmPoses, RecordedPosesReadBackAsWritten)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("swarm.db"));
    Recorder recorder;
    ASSERT_EQ(recorder.start(path), std::nullopt);
    recorder.recordSwarmPoses({placed(1, 1718000000.25), unplaced(2, 1718000000.25)});
    recorder.recordSwarmPoses({placed(2, 1718000000.5)});
    ASSERT_TRUE(recorder.stop(QStringLiteral("duration")));

    const std::vector<SessionSwarmPose> rows = readPoses(path);
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].hostUs, 1718000000250000);
    const SwarmPose expected = placed(1, 1718000000.25);
    const SwarmPose &first = rows[0].pose;
    EXPECT_EQ(first.boardId, 1);
    EXPECT_EQ(first.referenceBoardId, 3);
    EXPECT_EQ(first.positionM, expected.positionM);
    EXPECT_EQ(first.orientation.coeffs(), expected.orientation.coeffs());
    EXPECT_EQ(first.sigmaPositionM, expected.sigmaPositionM);
    EXPECT_EQ(first.status, SwarmStatus::Ok);
    EXPECT_DOUBLE_EQ(first.hostTimeS, 1718000000.25);

    const SwarmPose &second = rows[1].pose;
    EXPECT_EQ(second.boardId, 2);
    EXPECT_EQ(second.status, SwarmStatus::Unplaced);
    EXPECT_TRUE(std::isnan(second.positionM.x()));
    EXPECT_TRUE(std::isnan(second.sigmaPositionM));
    EXPECT_EQ(rows[2].hostUs, 1718000000500000);
}

TEST(SessionSwarmPoses, TheCsvExportHasOneRowPerBoardPerUpdate)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("swarm.db"));
    Recorder recorder;
    ASSERT_EQ(recorder.start(path), std::nullopt);
    recorder.recordSwarmPoses({placed(1, 1718000000.25), unplaced(2, 1718000000.25)});
    ASSERT_TRUE(recorder.stop(QStringLiteral("duration")));

    const std::vector<std::string> lines = exportedSwarm(path);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[0], "host_time_s,board_id,x_m,y_m,z_m,yaw_deg,pitch_deg,roll_deg,sigma_pos_m,status");
    const QStringList fields = QString::fromStdString(lines[1]).split(QLatin1Char(','));
    ASSERT_EQ(fields.size(), 10);
    EXPECT_EQ(fields[0], QStringLiteral("1718000000.25"));
    EXPECT_EQ(fields[1], QStringLiteral("1"));
    EXPECT_EQ(fields[2], QStringLiteral("1.25"));
    EXPECT_EQ(fields[3], QStringLiteral("-0.5"));
    EXPECT_EQ(fields[4], QStringLiteral("0.125"));
    EXPECT_NEAR(fields[5].toDouble(), 30.0, 1e-9);
    EXPECT_NEAR(fields[6].toDouble(), 10.0, 1e-9);
    EXPECT_NEAR(fields[7].toDouble(), -5.0, 1e-9);
    EXPECT_EQ(fields[8], QStringLiteral("0.0625"));
    EXPECT_EQ(fields[9], QStringLiteral("ok"));
    // An unplaced board says so, with nothing where it has no value.
    EXPECT_EQ(lines[2], "1718000000.25,2,,,,,,,,unplaced");

    EXPECT_EQ(sessionCsvExportFromName("swarm"), SessionCsvExport::SwarmPoses);
    EXPECT_EQ(sessionCsvRowsName(SessionCsvExport::SwarmPoses), "swarm poses");
}

TEST(SessionSwarmPoses, AVersionTwoFileReadsWithNoSwarmPoses)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("version2.db"));
    ASSERT_EQ(writeVersionTwoFile(path), "");
    {
        Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
        ASSERT_TRUE(reader) << reader.error();
        EXPECT_EQ((*reader)->schemaVersion(), 2);
        Result<SessionSummary> summary = (*reader)->summary();
        ASSERT_TRUE(summary);
        EXPECT_GT(summary->frames, 0);
    }
    EXPECT_TRUE(readPoses(path).empty());
    EXPECT_EQ(exportedSwarm(path), std::vector<std::string>{std::string(kSwarmCsvHeader)});
}

TEST(SessionSwarmPoses, AVersionTwoFileContinuedBecomesVersionThree)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("resumed.db"));
    ASSERT_EQ(writeVersionTwoFile(path), "");

    Recorder recorder;
    RecorderOptions appending;
    appending.append = true;
    ASSERT_EQ(recorder.start(path, appending), std::nullopt);
    recorder.recordSwarmPoses({placed(1, 1718000010.0)});
    ASSERT_TRUE(recorder.stop(QStringLiteral("user")));

    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    ASSERT_TRUE(reader) << reader.error();
    EXPECT_EQ((*reader)->schemaVersion(), session::kSchemaVersion);
    EXPECT_EQ(readPoses(path).size(), 1u);
}

TEST(SessionSwarmPoses, AnUnknownStatusIsAnErrorNamingTheRow)
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("damaged.db"));
    {
        Recorder recorder;
        ASSERT_EQ(recorder.start(path), std::nullopt);
        recorder.recordSwarmPoses({placed(1, 1718000000.0)});
        ASSERT_TRUE(recorder.stop(QStringLiteral("user")));
    }
    {
        const QString connection = QStringLiteral("swarm-damage");
        {
            QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection);
            db.setDatabaseName(path);
            ASSERT_TRUE(db.open());
            QSqlQuery query(db);
            ASSERT_TRUE(query.exec(QStringLiteral("UPDATE swarm_poses SET status = 'lost'")));
        }
        QSqlDatabase::removeDatabase(connection);
    }
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    ASSERT_TRUE(reader) << reader.error();
    const std::optional<Error> error = (*reader)->forEachSwarmPose([](const SessionSwarmPose &) { return true; });
    ASSERT_TRUE(error);
    EXPECT_NE(error->message.find("unknown status 'lost'"), std::string::npos) << error->message;
}
