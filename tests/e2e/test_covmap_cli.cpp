// `reloki sweep --simulate`, `reloki covmap` and `reloki covmap-compare`
// as a user runs them: the real binary sweeping the simulator into session
// files, the maps of both arrays, their comparison, the map recomputed
// from `reloki export --what sweep`, the files they must refuse, and the
// paper's findings on the paper's grid.
#include "CovarianceMap.h"
#include "PapersFindings.h"
#include "RelokiRun.h"
#include "SessionFixture.h"

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr int kTimeoutMs = 280'000;
constexpr int kCoarseCells = 9 * 5 * 2; // pan -180..180 and tilt -90..90 in 45 deg steps, ranges 1.5 and 2.5 m

/// A temporary folder with coarse sweeps of both arrays, made once.
struct Sweeps {
    QTemporaryDir dir;
    QString rta = dir.filePath(QStringLiteral("rta.db"));
    QString orthogonal = dir.filePath(QStringLiteral("orthogonal.db"));
    CliRun rtaRun;
    CliRun orthogonalRun;
    QString file(const char *name) const { return dir.filePath(QString::fromLatin1(name)); }
};

CliRun sweep(const QString &array, const QString &grid, int readings, const QString &output)
{
    return runReloki({QStringLiteral("sweep"), QStringLiteral("--simulate"), QStringLiteral("--array"), array,
                      QStringLiteral("--grid"), grid, QStringLiteral("--readings"), QString::number(readings),
                      QStringLiteral("--seed"), QStringLiteral("3"), QStringLiteral("--output"), output},
                     kTimeoutMs);
}

const Sweeps &coarseSweeps()
{
    static Sweeps sweeps;
    static const bool made = [] {
        sweeps.rtaRun = sweep(QStringLiteral("rta"), QStringLiteral("coarse"), 6, sweeps.rta);
        sweeps.orthogonalRun = sweep(QStringLiteral("orthogonal"), QStringLiteral("coarse"), 6, sweeps.orthogonal);
        return true;
    }();
    (void)made;
    return sweeps;
}

QStringList covmapLines(const QString &recording, const QString &output,
                        const QString &method = QStringLiteral("exact"))
{
    const CliRun run = runReloki(
        {QStringLiteral("covmap"), recording, QStringLiteral("--csv"), output, QStringLiteral("--method"), method},
        kTimeoutMs);
    EXPECT_EQ(run.exitCode, 0) << describe(run);
    return readLines(output);
}

std::optional<double> optionalNumber(const QString &field)
{
    if (field.isEmpty())
        return std::nullopt;
    bool ok = false;
    const double value = field.toDouble(&ok);
    EXPECT_TRUE(ok) << field.toStdString();
    return value;
}

/// A covmap row by column name.
struct MapRow {
    double rangeM = 0, panDeg = 0, tiltDeg = 0;
    int n = 0, noBearing = 0;
    std::optional<double> azErr, elErr, gcErr, detCov, log10Det, azAbsErr, elAbsErr;
};

std::vector<MapRow> parseMap(const QStringList &lines)
{
    std::vector<MapRow> rows;
    for (qsizetype i = 1; i < lines.size(); ++i) {
        const QStringList f = lines[i].split(QLatin1Char(','));
        EXPECT_EQ(f.size(), 12) << lines[i].toStdString();
        if (f.size() != 12)
            continue;
        rows.push_back({f[0].toDouble(), f[1].toDouble(), f[2].toDouble(), f[3].toInt(), f[4].toInt(),
                        optionalNumber(f[5]), optionalNumber(f[6]), optionalNumber(f[7]), optionalNumber(f[8]),
                        optionalNumber(f[9]), optionalNumber(f[10]), optionalNumber(f[11])});
    }
    return rows;
}

} // namespace

TEST(CovmapCli, SweepsBothArraysAsFastAsPossibleIntoSessionFiles)
{
    const Sweeps &sweeps = coarseSweeps();
    for (const CliRun *run : {&sweeps.rtaRun, &sweeps.orthogonalRun}) {
        ASSERT_EQ(run->exitCode, 0) << describe(*run);
        EXPECT_TRUE(run->out.startsWith(QStringLiteral("swept %1 cells, ").arg(kCoarseCells))) << describe(*run);
        // Progress on stderr, the last line at every cell done.
        EXPECT_TRUE(run->err.contains(QStringLiteral("sweep: %1/%1 cells, ").arg(kCoarseCells))) << describe(*run);
        EXPECT_TRUE(run->err.contains(QStringLiteral(" left"))) << describe(*run);
    }
    for (const QString &path : {sweeps.rta, sweeps.orthogonal}) {
        const CliRun info = runReloki({QStringLiteral("info"), path, QStringLiteral("--json")}, kTimeoutMs);
        ASSERT_EQ(info.exitCode, 0) << describe(info);
        const QJsonObject json = QJsonDocument::fromJson(info.out.toUtf8()).object();
        EXPECT_TRUE(json.value(QStringLiteral("complete")).toBool());
        EXPECT_EQ(
            json.value(QStringLiteral("markers_by_kind")).toObject().value(QStringLiteral("sweep_cell")).toInteger(),
            kCoarseCells);
        // Frames, measurements, the board's and the station's estimates.
        const QJsonObject bySource = json.value(QStringLiteral("estimates_by_source")).toObject();
        EXPECT_GE(bySource.value(QStringLiteral("station")).toInteger(), kCoarseCells * 6);
        EXPECT_EQ(bySource.value(QStringLiteral("board")).toInteger(),
                  bySource.value(QStringLiteral("station")).toInteger());
    }
    // The sweep refuses to replace a file unless told to.
    const CliRun again = sweep(QStringLiteral("rta"), QStringLiteral("coarse"), 1, sweeps.rta);
    EXPECT_EQ(again.exitCode, 1) << describe(again);
    EXPECT_TRUE(again.err.contains(QStringLiteral("--force"))) << describe(again);
}

TEST(CovmapCli, MapsEveryCellWithTheContractColumns)
{
    const Sweeps &sweeps = coarseSweeps();
    for (const QString &method : {QStringLiteral("exact"), QStringLiteral("paper"), QStringLiteral("board")}) {
        const QStringList lines = covmapLines(sweeps.rta, sweeps.file("map.csv"), method);
        ASSERT_EQ(lines.size(), kCoarseCells + 1) << method.toStdString();
        EXPECT_TRUE(lines.first().startsWith(QStringLiteral(
            "range_m,pan_deg,tilt_deg,n,n_no_bearing,az_err_deg,el_err_deg,gc_err_deg,det_cov,log10_det_cov")));
        const std::vector<MapRow> rows = parseMap(lines);
        ASSERT_EQ(rows.size(), static_cast<std::size_t>(kCoarseCells));
        EXPECT_EQ(rows.front().rangeM, 1.5);
        EXPECT_EQ(rows.front().panDeg, -180.0);
        EXPECT_EQ(rows.front().tiltDeg, -90.0);
        EXPECT_EQ(rows.back().rangeM, 2.5);
        EXPECT_EQ(rows.back().panDeg, 180.0);
        EXPECT_EQ(rows.back().tiltDeg, 90.0);
        int cellsWithFigures = 0;
        for (const MapRow &row : rows) {
            EXPECT_GE(row.n, row.noBearing);
            if (row.n - row.noBearing >= 2) {
                ++cellsWithFigures;
                EXPECT_TRUE(row.azErr && row.elErr && row.gcErr && row.detCov);
                EXPECT_GE(*row.detCov, 0.0);
                EXPECT_LE(std::abs(*row.azErr), 180.0);
                EXPECT_LE(*row.gcErr, 180.0);
            }
        }
        EXPECT_GE(cellsWithFigures, kCoarseCells / 2) << method.toStdString();
    }
}

TEST(CovmapCli, CompareClassifiesEveryCellAndTheCountsAddUp)
{
    const Sweeps &sweeps = coarseSweeps();
    const QString output = sweeps.file("compare.csv");
    const CliRun run = runReloki(
        {QStringLiteral("covmap-compare"), sweeps.rta, sweeps.orthogonal, QStringLiteral("--csv"), output}, kTimeoutMs);
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    const QRegularExpressionMatch counts =
        QRegularExpression(QStringLiteral("^(\\d+) cells: green (\\d+) \\(A better\\), yellow (\\d+) \\(comparable\\), "
                                          "red (\\d+) \\(B better\\), none (\\d+)"))
            .match(run.out);
    ASSERT_TRUE(counts.hasMatch()) << describe(run);
    const int cells = counts.captured(1).toInt();
    const int green = counts.captured(2).toInt();
    const int yellow = counts.captured(3).toInt();
    const int red = counts.captured(4).toInt();
    const int none = counts.captured(5).toInt();
    EXPECT_EQ(cells, kCoarseCells);
    EXPECT_EQ(green + yellow + red + none, cells);

    const QStringList lines = readLines(output);
    ASSERT_EQ(lines.size(), cells + 1);
    EXPECT_EQ(lines.first().toStdString(), kMapComparisonHeader);
    std::map<QString, int> byClass;
    for (qsizetype i = 1; i < lines.size(); ++i)
        ++byClass[lines[i].section(QLatin1Char(','), -1)];
    EXPECT_EQ(byClass[QStringLiteral("green")], green);
    EXPECT_EQ(byClass[QStringLiteral("yellow")], yellow);
    EXPECT_EQ(byClass[QStringLiteral("red")], red);
    EXPECT_EQ(byClass[QStringLiteral("none")], none);

    // A sweep against itself: every comparable cell is yellow.
    const CliRun self = runReloki(
        {QStringLiteral("covmap-compare"), sweeps.rta, sweeps.rta, QStringLiteral("--csv"), output}, kTimeoutMs);
    ASSERT_EQ(self.exitCode, 0) << describe(self);
    EXPECT_TRUE(self.out.contains(QStringLiteral("green 0 (A better)"))) << describe(self);
    EXPECT_TRUE(self.out.contains(QStringLiteral("red 0 (B better)"))) << describe(self);
}

TEST(CovmapCli, TheMapRecomputedFromTheExportedReadingsIsTheSame)
{
    const Sweeps &sweeps = coarseSweeps();
    const QString exported = sweeps.file("readings.csv");
    const CliRun run = runReloki({QStringLiteral("export"), sweeps.orthogonal, QStringLiteral("--csv"), exported,
                                  QStringLiteral("--what"), QStringLiteral("sweep")},
                                 kTimeoutMs);
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    const QStringList lines = readLines(exported);
    ASSERT_GT(lines.size(), kCoarseCells);
    const QStringList header = lines.first().split(QLatin1Char(','));
    const auto column = [&](const char *name) {
        const qsizetype at = header.indexOf(QString::fromLatin1(name));
        EXPECT_GE(at, 0) << name;
        return at;
    };
    const qsizetype range = column("true_range_m"), pan = column("pan_deg"), tilt = column("tilt_deg"),
                    x = column("x_m"), y = column("y_m"), z = column("z_m"), status = column("status"),
                    source = column("source"), trueX = column("true_x_m");

    // Elsewhere, from the CSV alone: one map from the station's estimates,
    // one from the board's.
    std::map<QString, CovarianceMap> maps;
    for (qsizetype i = 1; i < lines.size(); ++i) {
        const QStringList f = lines[i].split(QLatin1Char(','));
        ASSERT_EQ(f.size(), header.size());
        const SweepCellTruth cell{f[range].toDouble(), f[pan].toDouble(), f[tilt].toDouble()};
        EXPECT_NEAR(f[trueX].toDouble(), cell.position().x(), 1e-9);
        if (f[source].isEmpty()) {
            // A cell without any reading.
            for (const char *name : {"station", "board"})
                maps[QString::fromLatin1(name)].addCell(cell);
            continue;
        }
        std::optional<Eigen::Vector3d> position;
        if (!f[x].isEmpty()) {
            EXPECT_EQ(f[status], QStringLiteral("ok"));
            position = Eigen::Vector3d(f[x].toDouble(), f[y].toDouble(), f[z].toDouble());
        }
        maps[f[source]].addReading(cell, position);
    }
    ASSERT_EQ(maps.size(), 2u);

    for (const auto &[estimates, method] : {std::pair{QStringLiteral("station"), QStringLiteral("exact")},
                                            std::pair{QStringLiteral("board"), QStringLiteral("board")}}) {
        QStringList recomputed{
            QString::fromLatin1(kCovarianceMapHeader.data(), static_cast<qsizetype>(kCovarianceMapHeader.size()))};
        for (const CellFigures &cell : maps[estimates].figures())
            recomputed.append(QString::fromStdString(formatCellFiguresCsv(cell)));
        const QStringList fromCommand = covmapLines(sweeps.orthogonal, sweeps.file("map.csv"), method);
        ASSERT_EQ(recomputed.size(), fromCommand.size()) << estimates.toStdString();
        for (qsizetype i = 0; i < recomputed.size(); ++i)
            ASSERT_EQ(recomputed[i].toStdString(), fromCommand[i].toStdString())
                << estimates.toStdString() << " line " << i + 1;
    }
}

TEST(CovmapCli, FilesThatAreNotSweepsAreRefusedClearly)
{
    QTemporaryDir dir;
    const QString csv = dir.filePath(QStringLiteral("out.csv"));
    const QString paper = dir.filePath(QStringLiteral("paper.db"));
    SessionFixtureOptions options;
    options.durationS = 3.0;
    ASSERT_EQ(writeSessionFixture(paper, options), "");
    const QByteArray bytes = fileBytes(paper);
    ASSERT_TRUE(writeBytes(dir.filePath(QStringLiteral("truncated.db")), bytes.left(bytes.size() / 3)));
    ASSERT_TRUE(writeBytes(dir.filePath(QStringLiteral("random.db")), randomBytes(20'000, 5)));
    ASSERT_TRUE(writeBytes(dir.filePath(QStringLiteral("empty.db")), QByteArray()));
    ASSERT_EQ(writeForeignDatabase(dir.filePath(QStringLiteral("foreign.db"))), "");

    struct Case {
        const char *file;
        int exitCode;
        const char *says;
    };
    for (const Case &c : {Case{"paper.db", 1, "holds no sweep"}, Case{"truncated.db", 1, "truncated.db"},
                          Case{"random.db", 1, "random.db"}, Case{"empty.db", 1, "empty.db"},
                          Case{"foreign.db", 1, "foreign.db"}, Case{"missing.db", 2, "missing.db"}}) {
        const QString path = dir.filePath(QString::fromLatin1(c.file));
        const CliRun map = runReloki({QStringLiteral("covmap"), path, QStringLiteral("--csv"), csv}, kTimeoutMs);
        EXPECT_EQ(map.exitCode, c.exitCode) << c.file << "\n" << describe(map);
        EXPECT_TRUE(map.err.startsWith(QStringLiteral("reloki covmap: "))) << describe(map);
        EXPECT_TRUE(map.err.contains(QString::fromLatin1(c.says))) << describe(map);
        EXPECT_FALSE(QFile::exists(csv)) << c.file;
    }
    // covmap-compare refuses them the same way, naming the file.
    for (const char *file : {"paper.db", "random.db"}) {
        const QString path = dir.filePath(QString::fromLatin1(file));
        const CliRun compare = runReloki(
            {QStringLiteral("covmap-compare"), coarseSweeps().rta, path, QStringLiteral("--csv"), csv}, kTimeoutMs);
        EXPECT_EQ(compare.exitCode, 1) << file << "\n" << describe(compare);
        EXPECT_TRUE(compare.err.contains(QString::fromLatin1(file))) << describe(compare);
        EXPECT_FALSE(QFile::exists(csv)) << file;
    }
    // Usage errors.
    const QString rta = coarseSweeps().rta;
    for (const QStringList &arguments :
         {QStringList{QStringLiteral("covmap"), rta},
          QStringList{QStringLiteral("covmap"), rta, QStringLiteral("--csv"), csv, QStringLiteral("--method"),
                      QStringLiteral("fast")},
          QStringList{QStringLiteral("covmap-compare"), rta, QStringLiteral("--csv"), csv},
          QStringList{QStringLiteral("sweep"), QStringLiteral("--output"), dir.filePath(QStringLiteral("s.db"))},
          QStringList{QStringLiteral("sweep"), QStringLiteral("--simulate"), QStringLiteral("--grid"),
                      QStringLiteral("fine"), QStringLiteral("--output"), dir.filePath(QStringLiteral("s.db"))},
          QStringList{QStringLiteral("sweep"), QStringLiteral("--simulate"), QStringLiteral("--array"),
                      QStringLiteral("custom"), QStringLiteral("--output"), dir.filePath(QStringLiteral("s.db"))},
          QStringList{QStringLiteral("sweep"), QStringLiteral("--simulate"), QStringLiteral("--seed"),
                      QStringLiteral("-4"), QStringLiteral("--output"), dir.filePath(QStringLiteral("s.db"))}}) {
        const CliRun run = runReloki(arguments, kTimeoutMs);
        EXPECT_EQ(run.exitCode, 2) << arguments.join(QLatin1Char(' ')).toStdString() << "\n" << describe(run);
        EXPECT_TRUE(run.err.startsWith(QStringLiteral("reloki ") + arguments.first() + QStringLiteral(": ")))
            << describe(run);
        EXPECT_FALSE(QFile::exists(dir.filePath(QStringLiteral("s.db"))));
    }
}

// The paper's findings (pdoa-math.md, "Numbers from the paper"), on the
// paper's grid with a few readings per cell so that it runs in minutes:
// errors within 15 deg on average for elevations inside -60..60, large
// ones below -60 and near +90, and (for this seed) the RTA better than the
// orthogonal array at high elevations.
TEST(CovmapCli, PaperGridShowsThePapersFindings)
{
    QTemporaryDir dir;
    std::map<QString, std::vector<MapRow>> maps;
    for (const QString &array : {QStringLiteral("rta"), QStringLiteral("orthogonal")}) {
        const QString path = dir.filePath(array + QStringLiteral(".db"));
        const CliRun run = sweep(array, QStringLiteral("paper"), 4, path);
        ASSERT_EQ(run.exitCode, 0) << describe(run);
        ASSERT_TRUE(run.out.startsWith(QStringLiteral("swept 2275 cells, "))) << describe(run);
        maps[array] = parseMap(covmapLines(path, dir.filePath(QStringLiteral("map.csv"))));
        ASSERT_EQ(maps[array].size(), 2275u);
    }

    auto cellsOf = [](const std::vector<MapRow> &rows) {
        std::vector<FindingCell> cells;
        for (const MapRow &row : rows)
            cells.push_back({row.panDeg, row.tiltDeg, row.azAbsErr, row.elAbsErr, row.gcErr});
        return cells;
    };
    // The RTA better than the orthogonal array at high elevations holds for
    // this seed (3) but not for every one: with seed 1 and 50 readings the
    // two arrays are within a few degrees at +75 and the orthogonal array
    // is ahead at +90 (docs/cli.md, "The paper's maps"). Checked here as
    // what this seed shows, so a change in the physics is noticed.
    const std::vector<std::string> missed =
        papersFindingsMissed(cellsOf(maps[QStringLiteral("rta")]), cellsOf(maps[QStringLiteral("orthogonal")]), true);
    for (const std::string &finding : missed)
        ADD_FAILURE() << finding;
}
