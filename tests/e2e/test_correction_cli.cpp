// `reloki correction learn` and `--correction` on covmap, replay, estimate
// and track, as a user runs them: the real binary sweeping the same
// simulated board twice (same --board-seed, other --seed), a table learned
// on the first sweep applied to the second, the paper scenario's receiver
// swept on the rig and its table tracked with, and the files and options
// they must refuse.
#include "CorrectionTable.h"
#include "LastLineJson.h"
#include "RelokiRun.h"
#include "SessionFixture.h"

#include <QRegularExpression>
#include <QFile>
#include <QJsonObject>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cmath>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr int kTimeoutMs = 280'000;

/// A temporary folder with two coarse sweeps of one board (board seed 5,
/// seeds 1 and 2) and the table learned on the first, made once.
struct Fixture {
    QTemporaryDir dir;
    QString learning = file("learning.db");
    QString evaluation = file("evaluation.db");
    QString table = file("table.json");
    CliRun learningRun;
    CliRun evaluationRun;
    CliRun learnRun;
    QString file(const char *name) const { return dir.filePath(QString::fromLatin1(name)); }
};

CliRun sweep(const QString &seed, const QString &output)
{
    return runReloki({QStringLiteral("sweep"), QStringLiteral("--simulate"), QStringLiteral("--grid"),
                      QStringLiteral("coarse"), QStringLiteral("--readings"), QStringLiteral("10"),
                      QStringLiteral("--board-seed"), QStringLiteral("5"), QStringLiteral("--seed"), seed,
                      QStringLiteral("--output"), output},
                     kTimeoutMs);
}

const Fixture &fixture()
{
    static Fixture f;
    static const bool made = [] {
        f.learningRun = sweep(QStringLiteral("1"), f.learning);
        f.evaluationRun = sweep(QStringLiteral("2"), f.evaluation);
        f.learnRun = runReloki(
            {QStringLiteral("correction"), QStringLiteral("learn"), f.learning, QStringLiteral("--output"), f.table},
            kTimeoutMs);
        return true;
    }();
    (void)made;
    return f;
}

/// Mean great-circle error of a covmap CSV over the cells with tilt within
/// -45..45 deg (column 8: gc_err_deg), NaN for none.
double meanGcError(const QString &csv)
{
    const QList<QByteArray> lines = fileBytes(csv).split('\n');
    double sum = 0.0;
    int cells = 0;
    for (qsizetype i = 1; i < lines.size(); ++i) {
        const QList<QByteArray> fields = lines[i].split(',');
        if (fields.size() < 8 || fields[7].isEmpty())
            continue;
        if (std::abs(fields[2].toDouble()) > 45.0)
            continue;
        sum += fields[7].toDouble();
        ++cells;
    }
    return cells > 0 ? sum / cells : std::nan("");
}

QString wrongArrayTable(const Fixture &f)
{
    const QString path = f.file("orthogonal-table.json");
    QByteArray text = fileBytes(f.table);
    text.replace("\"kind\": \"rta\"", "\"kind\": \"orthogonal\"");
    EXPECT_TRUE(writeBytes(path, text));
    return path;
}

} // namespace

TEST(CorrectionCli, LearnsATableFromASweep)
{
    const Fixture &f = fixture();
    ASSERT_EQ(f.learningRun.exitCode, 0) << describe(f.learningRun);
    ASSERT_EQ(f.learnRun.exitCode, 0) << describe(f.learnRun);
    EXPECT_TRUE(f.learnRun.out.contains(QStringLiteral("on a 45 deg grid, for the rta array on channel 5 of board 1 "
                                                       "(USB serial RLKSIM-0001-00000005)")))
        << describe(f.learnRun);
    const Result<CorrectionTable> table = loadCorrectionFile(f.table.toStdString());
    ASSERT_TRUE(table) << table.error();
    EXPECT_EQ(table->stepDeg(), 45.0) << "the coarse sweep's own step";
    // The board it was learned on: the rig, whose serial names its board
    // seed (the same in both sweeps, whatever their --seed).
    ASSERT_TRUE(table->board());
    EXPECT_EQ(*table->board(), (CorrectionBoard{1, "RLKSIM-0001-00000005"}));
    // 9 x 5 x 2 cells of 10 readings: pan +-180 share a column, each pole is one cell.
    EXPECT_GT(table->readingCount(), 700);
    EXPECT_GE(table->cell(2, 4).readings, 20) << "the horizon at azimuth 0: both ranges pooled";
    // Every reading carried its powers: the cell learned the first-path gap
    // of a clear line of sight (about 2 dB), the pole below the board's
    // electronics a much larger one.
    EXPECT_EQ(table->cell(2, 4).gapReadings, table->cell(2, 4).readings);
    EXPECT_GT(table->cell(2, 4).gapMeanDb, 1.0);
    EXPECT_LT(table->cell(2, 4).gapMeanDb, 4.0);
    EXPECT_GT(table->cell(0, 0).gapMeanDb, table->cell(2, 4).gapMeanDb + 3.0);
}

TEST(CorrectionCli, TheTableOfOneSweepCorrectsAnotherOfTheSameBoard)
{
    const Fixture &f = fixture();
    ASSERT_EQ(f.evaluationRun.exitCode, 0) << describe(f.evaluationRun);
    ASSERT_EQ(f.learnRun.exitCode, 0) << describe(f.learnRun);
    const QString plain = f.file("plain.csv");
    const QString corrected = f.file("corrected.csv");
    const CliRun plainRun =
        runReloki({QStringLiteral("covmap"), f.evaluation, QStringLiteral("--csv"), plain}, kTimeoutMs);
    ASSERT_EQ(plainRun.exitCode, 0) << describe(plainRun);
    const CliRun correctedRun = runReloki({QStringLiteral("covmap"), f.evaluation, QStringLiteral("--csv"), corrected,
                                           QStringLiteral("--correction"), f.table},
                                          kTimeoutMs);
    ASSERT_EQ(correctedRun.exitCode, 0) << describe(correctedRun);
    EXPECT_TRUE(correctedRun.out.contains(QStringLiteral("corrected"))) << describe(correctedRun);
    const double before = meanGcError(plain);
    const double after = meanGcError(corrected);
    EXPECT_LT(after, 0.5 * before) << "uncorrected " << before << " deg, corrected " << after << " deg";
}

TEST(CorrectionCli, ReplayAndEstimateApplyTheTable)
{
    const Fixture &f = fixture();
    ASSERT_EQ(f.learnRun.exitCode, 0) << describe(f.learnRun);
    const CliRun replay =
        runReloki({QStringLiteral("replay"), f.evaluation, QStringLiteral("--max"), QStringLiteral("--correction"),
                   f.table, QStringLiteral("--csv"), f.file("replay.csv")},
                  kTimeoutMs);
    EXPECT_EQ(replay.exitCode, 0) << describe(replay);
    EXPECT_TRUE(replay.out.contains(QStringLiteral("station estimates"))) << describe(replay);

    const QString input = f.file("phases.csv");
    ASSERT_TRUE(writeBytes(input, "range_m,phi1_deg,phi2_deg,phi3_deg,phi4_deg\n3,10,20,30,40\n"));
    const CliRun estimate = runReloki(
        {QStringLiteral("estimate"), QStringLiteral("--correction"), f.table, QStringLiteral("--input"), input});
    EXPECT_EQ(estimate.exitCode, 0) << describe(estimate);
    EXPECT_TRUE(estimate.out.contains(QStringLiteral(",ok"))) << describe(estimate);
}

TEST(CorrectionCli, ATableForAnotherArrayIsRefused)
{
    const Fixture &f = fixture();
    ASSERT_EQ(f.learnRun.exitCode, 0) << describe(f.learnRun);
    const QString wrong = wrongArrayTable(f);
    const CliRun covmap = runReloki({QStringLiteral("covmap"), f.evaluation, QStringLiteral("--csv"), f.file("x.csv"),
                                     QStringLiteral("--correction"), wrong},
                                    kTimeoutMs);
    EXPECT_EQ(covmap.exitCode, 1) << describe(covmap);
    EXPECT_TRUE(covmap.err.contains(QStringLiteral("learned for the orthogonal array on channel 5, the board has the "
                                                   "rta array on channel 5")))
        << describe(covmap);
    // The board by its id, as a user knows it, not the recording's slot.
    EXPECT_TRUE(covmap.err.contains(QRegularExpression(QStringLiteral("--correction does not fit board \\d+ of "))))
        << describe(covmap);
    const CliRun replay = runReloki({QStringLiteral("replay"), f.evaluation, QStringLiteral("--max"),
                                     QStringLiteral("--correction"), wrong, QStringLiteral("--csv"), f.file("y.csv")},
                                    kTimeoutMs);
    EXPECT_EQ(replay.exitCode, 1) << describe(replay);
    EXPECT_TRUE(replay.err.contains(QRegularExpression(QStringLiteral("--correction does not fit board \\d+: "))))
        << describe(replay);
    const CliRun estimate = runReloki({QStringLiteral("estimate"), QStringLiteral("--correction"), f.table,
                                       QStringLiteral("--array"), QStringLiteral("orthogonal")});
    EXPECT_EQ(estimate.exitCode, 2) << describe(estimate);
    EXPECT_TRUE(estimate.err.contains(QStringLiteral("the board has the orthogonal array"))) << describe(estimate);
}

TEST(CorrectionCli, TrackAppliesATableLearnedForItsReceiver)
{
    // The paper scenario's receiver (board 3 of seed 1) on the rig, swept
    // with other noise; its table corrects what `reloki track` estimates.
    const Fixture &f = fixture();
    ASSERT_EQ(f.learnRun.exitCode, 0) << describe(f.learnRun);
    const QString rigSweep = f.file("rig.db");
    const QString rigTable = f.file("rig-table.json");
    const CliRun swept = runReloki({QStringLiteral("sweep"), QStringLiteral("--simulate"), QStringLiteral("--grid"),
                                    QStringLiteral("coarse"), QStringLiteral("--readings"), QStringLiteral("10"),
                                    QStringLiteral("--board-seed"), QStringLiteral("1"), QStringLiteral("--rig-board"),
                                    QStringLiteral("3"), QStringLiteral("--seed"), QStringLiteral("2"),
                                    QStringLiteral("--output"), rigSweep},
                                   kTimeoutMs);
    ASSERT_EQ(swept.exitCode, 0) << describe(swept);
    const CliRun learned = runReloki(
        {QStringLiteral("correction"), QStringLiteral("learn"), rigSweep, QStringLiteral("--output"), rigTable},
        kTimeoutMs);
    ASSERT_EQ(learned.exitCode, 0) << describe(learned);

    auto track = [&](const QStringList &extra) {
        return runReloki(QStringList{QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--seed"),
                                     QStringLiteral("1"), QStringLiteral("--duration"), QStringLiteral("20"),
                                     QStringLiteral("--json")} +
                             extra,
                         kTimeoutMs);
    };
    const CliRun plain = track({});
    const CliRun corrected = track({QStringLiteral("--correction"), rigTable});
    ASSERT_EQ(plain.exitCode, 0) << describe(plain);
    ASSERT_EQ(corrected.exitCode, 0) << describe(corrected);
    const QJsonObject plainJson = lastLineJson(plain.out);
    const QJsonObject correctedJson = lastLineJson(corrected.out);
    EXPECT_FALSE(plainJson.value(QStringLiteral("corrected")).toBool());
    EXPECT_TRUE(correctedJson.value(QStringLiteral("corrected")).toBool()) << describe(corrected);
    EXPECT_EQ(correctedJson.value(QStringLiteral("method")).toString(), QStringLiteral("board-setting"));
    EXPECT_TRUE(corrected.out.contains(QStringLiteral("method board-setting corrected"))) << describe(corrected);
    // The same RPPs, other estimates.
    EXPECT_EQ(correctedJson.value(QStringLiteral("points")).toInt(), plainJson.value(QStringLiteral("points")).toInt());
    EXPECT_NE(correctedJson.value(QStringLiteral("raw_rms_m")).toDouble(),
              plainJson.value(QStringLiteral("raw_rms_m")).toDouble());

    // ML, whose own bearing covariance the tracker takes, corrected too.
    const CliRun ml =
        track({QStringLiteral("--method"), QStringLiteral("ml"), QStringLiteral("--correction"), rigTable});
    ASSERT_EQ(ml.exitCode, 0) << describe(ml);
    EXPECT_EQ(lastLineJson(ml.out).value(QStringLiteral("method")).toString(), QStringLiteral("ml"));

    // A table for another array does not fit the receiver: said, exit 1.
    const CliRun wrong = track({QStringLiteral("--correction"), wrongArrayTable(f)});
    EXPECT_EQ(wrong.exitCode, 1) << describe(wrong);
    EXPECT_TRUE(wrong.err.contains(QStringLiteral("does not fit the receiver"))) << describe(wrong);
    EXPECT_TRUE(wrong.err.contains(QStringLiteral("orthogonal"))) << describe(wrong);

    // Nor does another board's table of the same array: its distortion is
    // that board's. The tracker's receiver and the fixture's rig, both ways.
    const CliRun otherBoard = track({QStringLiteral("--correction"), f.table});
    EXPECT_EQ(otherBoard.exitCode, 1) << describe(otherBoard);
    EXPECT_TRUE(otherBoard.err.contains(QStringLiteral("the table was learned on board 1 (USB serial "
                                                       "RLKSIM-0001-00000005), this is board 3 (USB serial "
                                                       "RLKSIM-0003-00000001)")))
        << describe(otherBoard);
    const CliRun covmap = runReloki({QStringLiteral("covmap"), f.evaluation, QStringLiteral("--csv"),
                                     f.file("other-board.csv"), QStringLiteral("--correction"), rigTable},
                                    kTimeoutMs);
    EXPECT_EQ(covmap.exitCode, 1) << describe(covmap);
    // The rig answered as board 1, with the serial of the hardware it carried.
    EXPECT_TRUE(
        covmap.err.contains(QStringLiteral("the table was learned on board 1 (USB serial RLKSIM-0003-00000001), "
                                           "this is board 1 (USB serial RLKSIM-0001-00000005)")))
        << describe(covmap);
}

TEST(CorrectionCli, BadOptionsAndFilesAreRefusedWithTheirReason)
{
    const Fixture &f = fixture();
    ASSERT_EQ(f.learnRun.exitCode, 0) << describe(f.learnRun);
    const QString broken = f.file("broken.json");
    ASSERT_TRUE(writeBytes(broken, "{\"format\": \"reloki-correction-table\", \"format_version\": 1,"));
    const QString foreign = f.file("songs.db");
    ASSERT_EQ(writeForeignDatabase(foreign), "");
    struct Case {
        QStringList arguments;
        int exitCode;
        QString message;
    };
    const QList<Case> cases{
        {{QStringLiteral("correction")}, 2, QStringLiteral("a subcommand is required")},
        {{QStringLiteral("correction"), QStringLiteral("unlearn")}, 2, QStringLiteral("unknown subcommand 'unlearn'")},
        {{QStringLiteral("correction"), QStringLiteral("learn"), f.learning},
         2,
         QStringLiteral("--output TABLE.json is required")},
        {{QStringLiteral("correction"), QStringLiteral("learn"), f.learning, QStringLiteral("--output"), f.table},
         2,
         QStringLiteral("exists (--force replaces it)")},
        {{QStringLiteral("correction"), QStringLiteral("learn"), f.learning, QStringLiteral("--output"),
          f.file("t.json"), QStringLiteral("--step"), QStringLiteral("7")},
         2,
         QStringLiteral("must divide 180")},
        {{QStringLiteral("correction"), QStringLiteral("learn"), f.learning, QStringLiteral("--output"),
          f.file("t.json"), QStringLiteral("--min-readings"), QStringLiteral("0")},
         2,
         QStringLiteral("--min-readings must be a whole number >= 1")},
        {{QStringLiteral("correction"), QStringLiteral("learn"), f.file("nowhere.db"), QStringLiteral("--output"),
          f.file("t.json")},
         2,
         QStringLiteral("nowhere.db")},
        {{QStringLiteral("correction"), QStringLiteral("learn"), foreign, QStringLiteral("--output"), f.file("t.json")},
         1,
         QStringLiteral("not a ReLoki session recording")},
        {{QStringLiteral("covmap"), f.evaluation, QStringLiteral("--csv"), f.file("z.csv"),
          QStringLiteral("--correction"), broken},
         2,
         QStringLiteral("--correction: ") + broken + QStringLiteral(": truncated JSON")},
        {{QStringLiteral("covmap"), f.evaluation, QStringLiteral("--csv"), f.file("z.csv"),
          QStringLiteral("--correction"), f.file("missing.json")},
         2,
         QStringLiteral("cannot open")},
        {{QStringLiteral("covmap"), f.evaluation, QStringLiteral("--csv"), f.file("z.csv"), QStringLiteral("--method"),
          QStringLiteral("board"), QStringLiteral("--correction"), f.table},
         2,
         QStringLiteral("not to the board's own")},
        {{QStringLiteral("replay"), f.evaluation, QStringLiteral("--max"), QStringLiteral("--csv"), f.file("z.csv"),
          QStringLiteral("--correction"), broken},
         2,
         QStringLiteral("--correction: ")},
        {{QStringLiteral("sweep"), QStringLiteral("--simulate"), QStringLiteral("--board-seed"), QStringLiteral("-3"),
          QStringLiteral("--output"), f.file("s.db")},
         2,
         QStringLiteral("--board-seed must be a whole number")},
        {{QStringLiteral("sweep"), QStringLiteral("--simulate"), QStringLiteral("--rig-board"), QStringLiteral("0"),
          QStringLiteral("--output"), f.file("s.db")},
         2,
         QStringLiteral("--rig-board must be a whole number within 1..16, got '0'")},
        {{QStringLiteral("sim"), QStringLiteral("--pty"), QStringLiteral("--rig-board"), QStringLiteral("3")},
         2,
         QStringLiteral("--rig-board applies to the sweep scenario only")},
        {{QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--method"), QStringLiteral("best")},
         2,
         QStringLiteral("--method must be board-setting, exact, paper, ml or board, got 'best'")},
        {{QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--correction"), broken},
         2,
         QStringLiteral("--correction: ") + broken},
        {{QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--method"), QStringLiteral("board"),
          QStringLiteral("--correction"), f.table},
         2,
         QStringLiteral("--correction applies to the station's estimates")},
    };
    for (const Case &c : cases) {
        const CliRun run = runReloki(c.arguments, kTimeoutMs);
        EXPECT_EQ(run.exitCode, c.exitCode) << c.arguments.join(QLatin1Char(' ')).toStdString() << "\n"
                                            << describe(run);
        EXPECT_TRUE(run.err.contains(c.message)) << c.message.toStdString() << "\n" << describe(run);
    }
    EXPECT_FALSE(QFile::exists(f.file("z.csv"))) << "a refused covmap writes nothing";
}
