// `reloki swarm` as a user runs it: the simulated paper scenario placed in
// one board's frame and compared with the truth (the CSV's columns, the
// JSON's keys, the status names), a recording replayed into poses, and
// what it must refuse.
#include "LastLineJson.h"
#include "RelokiRun.h"

#include <QFile>
#include <QJsonObject>
#include <QTemporaryDir>

#include <gtest/gtest.h>

using namespace reloki::test;

namespace {

constexpr int kTimeoutMs = 170'000;

const QString kHeader =
    QStringLiteral("host_time_s,board_id,x_m,y_m,z_m,yaw_deg,pitch_deg,roll_deg,sigma_pos_m,status");
const QString kTruthHeader = QStringLiteral("true_x_m,true_y_m,true_z_m,true_yaw_deg,true_pitch_deg,true_roll_deg");

QStringList linesOf(const QString &path)
{
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly))
        return {};
    return QString::fromUtf8(file.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
}

CliRun swarm(const QStringList &arguments)
{
    return runReloki(QStringList{QStringLiteral("swarm")} + arguments, kTimeoutMs);
}

} // namespace

TEST(SwarmCli, SimulatedRunWritesPosesWithTheTruthAndEndsWithJson)
{
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString csv = dir.filePath(QStringLiteral("swarm.csv"));
    const CliRun run = swarm({QStringLiteral("--simulate"), QStringLiteral("--duration"), QStringLiteral("20"),
                              QStringLiteral("--csv"), csv, QStringLiteral("--json")});
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    const QJsonObject json = lastLineJson(run.out);
    for (const char *key : {"boards", "reference_board", "updates", "position_rms_m", "single_board_position_rms_m",
                            "ratio", "orientation_error_median_deg", "orientation_error_p90_deg"})
        EXPECT_TRUE(json.contains(QLatin1String(key))) << key << "\n" << describe(run);
    EXPECT_EQ(json.value(QStringLiteral("boards")).toInt(), 3);
    EXPECT_EQ(json.value(QStringLiteral("reference_board")).toInt(), 3); // the static receiver
    const double swarmRms = json.value(QStringLiteral("position_rms_m")).toDouble();
    const double singleRms = json.value(QStringLiteral("single_board_position_rms_m")).toDouble();
    EXPECT_GT(swarmRms, 0.0);
    EXPECT_GT(singleRms, 0.0);
    EXPECT_NEAR(json.value(QStringLiteral("ratio")).toDouble(), swarmRms / singleRms, 1e-9);

    const QStringList lines = linesOf(csv);
    ASSERT_GT(lines.size(), 1);
    EXPECT_EQ(lines.front(), kHeader + QLatin1Char(',') + kTruthHeader);
    const int updates = json.value(QStringLiteral("updates")).toInt();
    EXPECT_GT(updates, 50);
    EXPECT_EQ(lines.size() - 1, 3 * updates); // one row per board per update
    int underdetermined = 0;
    for (qsizetype i = 1; i < lines.size(); ++i) {
        const QStringList cells = lines[i].split(QLatin1Char(','));
        ASSERT_EQ(cells.size(), 16) << lines[i].toStdString();
        const QString &status = cells[9];
        EXPECT_TRUE(status == QLatin1String("ok") || status == QLatin1String("unplaced") ||
                    status == QLatin1String("underdetermined"))
            << lines[i].toStdString();
        underdetermined += status == QLatin1String("underdetermined");
    }
    // The paper scenario's receiver only listens: each agent sees the other
    // alone, so its rotation about that line is free without --upright.
    EXPECT_GT(underdetermined, (lines.size() - 1) / 2);
}

TEST(SwarmCli, UprightPlacesTheBoardsAndPrintsTheCsvToStdout)
{
    const CliRun run = swarm({QStringLiteral("--simulate"), QStringLiteral("--duration"), QStringLiteral("10"),
                              QStringLiteral("--upright"), QStringLiteral("--reference"), QStringLiteral("1"),
                              QStringLiteral("--csv"), QStringLiteral("-")});
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    const QStringList lines = run.out.split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    ASSERT_GT(lines.size(), 10);
    EXPECT_EQ(lines.front(), kHeader + QLatin1Char(',') + kTruthHeader);
    EXPECT_TRUE(run.err.contains(QStringLiteral("board 1's frame (upright)"))) << describe(run);
    // Upright: roll and pitch are zero, a constraint, and the agents are placed.
    int ok = 0;
    for (qsizetype i = 1; i < lines.size(); ++i) {
        const QStringList cells = lines[i].split(QLatin1Char(','));
        ASSERT_EQ(cells.size(), 16);
        if (cells[9] != QLatin1String("ok"))
            continue;
        ++ok;
        EXPECT_NEAR(cells[6].toDouble(), 0.0, 1e-9);
        EXPECT_NEAR(cells[7].toDouble(), 0.0, 1e-9);
    }
    EXPECT_GT(ok, (lines.size() - 1) / 2);
}

TEST(SwarmCli, ARecordingIsPlacedInItsFirstBoardsFrame)
{
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString db = dir.filePath(QStringLiteral("session.db"));
    const CliRun record = runReloki({QStringLiteral("record"), QStringLiteral("--simulate"),
                                     QStringLiteral("--duration"), QStringLiteral("4"), QStringLiteral("--output"), db},
                                    90'000);
    ASSERT_EQ(record.exitCode, 0) << describe(record);
    const QString csv = dir.filePath(QStringLiteral("swarm.csv"));
    const CliRun run = swarm({db, QStringLiteral("--csv"), csv, QStringLiteral("--json")});
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    const QJsonObject json = lastLineJson(run.out);
    EXPECT_EQ(json.value(QStringLiteral("boards")).toInt(), 3) << describe(run);
    EXPECT_GT(json.value(QStringLiteral("updates")).toInt(), 0);
    const QStringList lines = linesOf(csv);
    ASSERT_GT(lines.size(), 1);
    EXPECT_EQ(lines.front(), kHeader);

    const CliRun unknown = swarm({db, QStringLiteral("--reference"), QStringLiteral("9")});
    EXPECT_EQ(unknown.exitCode, 2) << describe(unknown);
    EXPECT_TRUE(unknown.err.contains(QStringLiteral("--reference 9"))) << describe(unknown);
}

TEST(SwarmCli, ARecordingWithNoEstimatesIsADataError)
{
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString db = dir.filePath(QStringLiteral("empty.db"));
    // Over before any board has booted: a session with no board and no estimate.
    runReloki({QStringLiteral("record"), QStringLiteral("--simulate"), QStringLiteral("--duration"),
               QStringLiteral("0.05"), QStringLiteral("--output"), db},
              60'000);
    ASSERT_TRUE(QFile::exists(db));
    const QString csv = dir.filePath(QStringLiteral("swarm.csv"));
    const CliRun run = swarm({db, QStringLiteral("--csv"), csv});
    EXPECT_EQ(run.exitCode, 1) << describe(run);
    EXPECT_TRUE(run.err.contains(QStringLiteral("nothing to place"))) << describe(run);
    EXPECT_FALSE(QFile::exists(csv));
}

TEST(SwarmCli, AnUnknownReferenceBoardIsRefused)
{
    const CliRun run = swarm({QStringLiteral("--simulate"), QStringLiteral("--reference"), QStringLiteral("7")});
    EXPECT_EQ(run.exitCode, 2) << describe(run);
    EXPECT_TRUE(run.err.contains(QStringLiteral("no such board"))) << describe(run);
    EXPECT_TRUE(run.out.isEmpty()) << describe(run);
}

TEST(SwarmCli, BadOptionsExitWithUsageError)
{
    const QStringList bad[] = {
        {},
        {QStringLiteral("--simulate"), QStringLiteral("--duration"), QStringLiteral("0")},
        {QStringLiteral("--simulate"), QStringLiteral("--duration"), QStringLiteral("nan")},
        {QStringLiteral("--simulate"), QStringLiteral("--seed"), QStringLiteral("x")},
        {QStringLiteral("--simulate"), QStringLiteral("--agents"), QStringLiteral("1")},
        {QStringLiteral("--simulate"), QStringLiteral("--reference"), QStringLiteral("x")},
        {QStringLiteral("--simulate"), QStringLiteral("--reference"), QStringLiteral("0")},
        {QStringLiteral("--simulate"), QStringLiteral("extra.db")},
        {QStringLiteral("--simulate"), QStringLiteral("--no-such-option")},
        {QStringLiteral("/no/such/file.db")},
        {QStringLiteral("/no/such/file.db"), QStringLiteral("--seed"), QStringLiteral("2")},
    };
    for (const QStringList &arguments : bad) {
        const CliRun run = swarm(arguments);
        EXPECT_EQ(run.exitCode, 2) << describe(run);
        EXPECT_TRUE(run.err.contains(QStringLiteral("reloki swarm"))) << describe(run);
        EXPECT_TRUE(run.out.isEmpty()) << describe(run);
    }
}
