// `reloki info`, `reloki export` and `reloki replay` as a user runs them:
// the real binary on recordings written by tests/support/SessionFixture.h
// and by `reloki record`, and on every kind of file that is not one.
#include "RecordedFile.h"
#include "RelokiRun.h"
#include "SessionFixture.h"
#include "SessionReaderCsv.h"
#include "SessionSweep.h"

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSet>
#include <QTemporaryDir>

#include <gtest/gtest.h>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr int kTimeoutMs = 240'000;

QStringList withSource(const QStringList &lines, const QString &source)
{
    QStringList kept{lines.value(0)};
    for (qsizetype i = 1; i < lines.size(); ++i)
        if (lines[i].endsWith(QLatin1Char(',') + source))
            kept.append(lines[i]);
    return kept;
}

void expectSameLines(const QStringList &actual, const QStringList &expected)
{
    ASSERT_EQ(actual.size(), expected.size());
    for (qsizetype i = 0; i < expected.size(); ++i) {
        ASSERT_EQ(actual[i].toStdString(), expected[i].toStdString()) << "line " << i + 1;
    }
}

QJsonObject infoJson(const QString &path)
{
    const CliRun run = runReloki({QStringLiteral("info"), path, QStringLiteral("--json")}, kTimeoutMs);
    EXPECT_EQ(run.exitCode, 0) << describe(run);
    return QJsonDocument::fromJson(run.out.toUtf8()).object();
}

struct Session {
    QTemporaryDir dir;
    QString path;
    SessionFixtureCounts counts;
    QString file(const char *name) const { return dir.filePath(QString::fromLatin1(name)); }
};

std::unique_ptr<Session> recordFixture(SessionFixtureOptions options = {})
{
    auto session = std::make_unique<Session>();
    session->path = session->file("session.db");
    EXPECT_EQ(writeSessionFixture(session->path, options, &session->counts), "");
    return session;
}

// `reloki replay FILE --max --csv OUT [extra]` and its lines.
QStringList replayLines(const QString &recording, const QString &output, const QStringList &extra = {})
{
    const CliRun run = runReloki(
        QStringList{QStringLiteral("replay"), recording, QStringLiteral("--max"), QStringLiteral("--csv"), output} +
            extra,
        kTimeoutMs);
    EXPECT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("station estimates to "))) << describe(run);
    return readLines(output);
}

QStringList exportLines(const QString &recording, const QString &output,
                        const QString &what = QStringLiteral("estimates"))
{
    const CliRun run = runReloki(
        {QStringLiteral("export"), recording, QStringLiteral("--csv"), output, QStringLiteral("--what"), what},
        kTimeoutMs);
    EXPECT_EQ(run.exitCode, 0) << describe(run);
    return readLines(output);
}

} // namespace

TEST(SessionCli, InfoSummarisesARecordingForPeopleAndAsOneJsonObject)
{
    SessionFixtureOptions options;
    options.durationS = 10.0;
    options.userMarkers = {{4.0, "turned left"}, {6.0, "stopped"}};
    const auto session = recordFixture(options);

    const CliRun text = runReloki({QStringLiteral("info"), session->path}, kTimeoutMs);
    ASSERT_EQ(text.exitCode, 0) << describe(text);
    EXPECT_TRUE(
        text.out.contains(QStringLiteral("session recording, schema %1, complete").arg(session::kSchemaVersion)))
        << describe(text);
    EXPECT_TRUE(text.out.contains(QStringLiteral("slot 2: board 3"))) << describe(text);
    EXPECT_TRUE(text.out.contains(QStringLiteral("rpp_report %1").arg(session->counts.framesByType.at("rpp_report"))))
        << describe(text);

    const QJsonObject info = infoJson(session->path);
    EXPECT_EQ(info.value(QStringLiteral("schema_version")).toInt(), session::kSchemaVersion);
    EXPECT_EQ(info.value(QStringLiteral("boards")).toArray(), (QJsonArray{1, 2, 3}));
    EXPECT_NEAR(info.value(QStringLiteral("duration_s")).toDouble(),
                static_cast<double>(session->counts.lastHostUs - session->counts.firstHostUs) / 1e6, 1e-9);
    EXPECT_EQ(info.value(QStringLiteral("frames")).toInteger(), session->counts.frames);
    const QJsonObject byType = info.value(QStringLiteral("frames_by_type")).toObject();
    EXPECT_EQ(byType.size(), static_cast<qsizetype>(session->counts.framesByType.size()));
    for (const auto &[type, count] : session->counts.framesByType)
        EXPECT_EQ(byType.value(QString::fromStdString(type)).toInteger(), count) << type;
    EXPECT_EQ(info.value(QStringLiteral("estimates")).toInteger(), session->counts.estimates);
    EXPECT_EQ(info.value(QStringLiteral("markers")).toInteger(), 2);
    EXPECT_TRUE(info.value(QStringLiteral("complete")).toBool());

    SessionFixtureOptions killed;
    killed.durationS = 2.0;
    killed.closed = false;
    const auto incomplete = recordFixture(killed);
    EXPECT_FALSE(infoJson(incomplete->path).value(QStringLiteral("complete")).toBool(true));
    const CliRun incompleteText = runReloki({QStringLiteral("info"), incomplete->path}, kTimeoutMs);
    EXPECT_EQ(incompleteText.exitCode, 0);
    EXPECT_TRUE(incompleteText.out.contains(QStringLiteral("not closed cleanly"))) << describe(incompleteText);
}

TEST(SessionCli, ExportedCsvReadsBackWithItsExactColumnsAndTheCountsInfoGives)
{
    SessionFixtureOptions options;
    options.durationS = 10.0;
    const auto session = recordFixture(options);
    const QJsonObject info = infoJson(session->path);

    const QStringList estimates = exportLines(session->path, session->file("estimates.csv"));
    ASSERT_FALSE(estimates.isEmpty());
    EXPECT_EQ(estimates.first(), QStringLiteral("host_time_s,device_time_us,board_id,neighbour_id,range_m,x_m,y_m,z_m,"
                                                "az_deg,el_deg,mask,status,source"));
    EXPECT_EQ(estimates.size() - 1, info.value(QStringLiteral("estimates")).toInteger());
    for (qsizetype i = 1; i < estimates.size(); ++i) {
        const QStringList fields = estimates[i].split(QLatin1Char(','));
        ASSERT_EQ(fields.size(), 13) << estimates[i].toStdString();
        EXPECT_EQ(fields[12], i % 2 == 1 ? QStringLiteral("board") : QStringLiteral("station"));
        EXPECT_EQ(fields[10].size(), 6);
        EXPECT_TRUE(fields[0].toDouble() > 1.7e9);
    }
    EXPECT_EQ(
        withSource(estimates, QStringLiteral("station")).size() - 1,
        info.value(QStringLiteral("estimates_by_source")).toObject().value(QStringLiteral("station")).toInteger());

    // One row per RPP report; the phases are what `reloki estimate` reads.
    const QStringList measurements = exportLines(session->path, session->file("m.csv"), QStringLiteral("measurements"));
    ASSERT_FALSE(measurements.isEmpty());
    EXPECT_EQ(measurements.first().toStdString(), measurementExportHeader());
    EXPECT_EQ(measurements.size() - 1,
              info.value(QStringLiteral("frames_by_type")).toObject().value(QStringLiteral("rpp_report")).toInteger());
    const CliRun estimate = runReloki({QStringLiteral("estimate"), QStringLiteral("--input"), session->file("m.csv"),
                                       QStringLiteral("--output"), session->file("reestimated.csv")},
                                      kTimeoutMs);
    EXPECT_EQ(estimate.exitCode, 0) << describe(estimate);
    EXPECT_EQ(readLines(session->file("reestimated.csv")).size(), measurements.size());

    // To stdout.
    const CliRun toStdout =
        runReloki({QStringLiteral("export"), session->path, QStringLiteral("--csv"), QStringLiteral("-")}, kTimeoutMs);
    ASSERT_EQ(toStdout.exitCode, 0) << describe(toStdout);
    EXPECT_EQ(toStdout.out, QString::fromUtf8(fileBytes(session->file("estimates.csv"))));
}

TEST(SessionCli, ExportsTheSweepReadingsWithTheirCells)
{
    SessionFixtureOptions options;
    options.scenario.kind = sim::ScenarioKind::Sweep;
    options.scenario.sweep.readingsPerCell = 3;
    options.durationS = 5.0;
    const auto session = recordFixture(options);
    const QStringList rows = exportLines(session->path, session->file("sweep.csv"), QStringLiteral("sweep"));
    ASSERT_GE(rows.size(), 3);
    EXPECT_EQ(rows.first().toStdString(), kSweepReadingExportHeader);
    // Every estimate of every reading (board and station), with its cell.
    QSet<QString> cells;
    for (qsizetype i = 1; i < rows.size(); ++i) {
        const QStringList fields = rows[i].split(QLatin1Char(','));
        ASSERT_EQ(fields.size(), 19) << rows[i].toStdString();
        cells.insert(fields[2]);
    }
    EXPECT_EQ(cells.size(), session->counts.markers);
    EXPECT_EQ(infoJson(session->path)
                  .value(QStringLiteral("markers_by_kind"))
                  .toObject()
                  .value(QStringLiteral("sweep_cell"))
                  .toInteger(),
              session->counts.markers);
    EXPECT_TRUE(rows[1].contains(QStringLiteral(",1,0,1.5,-180,-90,2,")))
        << rows[1].toStdString(); // board 1, cell 0, source 2
}

TEST(SessionCli, AReplayGivesTheRecordedStationEstimatesToTheLastDigit)
{
    SessionFixtureOptions options;
    options.durationS = 15.0;
    options.thresholdChangeS = 7.0;
    options.thresholdDeg = 115.0;
    const auto session = recordFixture(options);
    const QStringList recorded =
        withSource(exportLines(session->path, session->file("estimates.csv")), QStringLiteral("station"));
    ASSERT_GT(recorded.size(), 300);
    expectSameLines(replayLines(session->path, session->file("replay.csv")), recorded);

    // In (accelerated) real time too.
    const CliRun paced = runReloki({QStringLiteral("replay"), session->path, QStringLiteral("--speed"),
                                    QStringLiteral("10"), QStringLiteral("--csv"), session->file("paced.csv")},
                                   kTimeoutMs);
    ASSERT_EQ(paced.exitCode, 0) << describe(paced);
    expectSameLines(readLines(session->file("paced.csv")), recorded);
}

TEST(SessionCli, AFileTheRecorderWroteReplaysToItsOwnStationEstimates)
{
    // Record the simulated boards for a minute with the real recorder, then
    // replay that file: the station's re-estimates equal the live ones.
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("live.db"));
    const CliRun record =
        runReloki({QStringLiteral("record"), QStringLiteral("--simulate"), QStringLiteral("--duration"),
                   QStringLiteral("60"), QStringLiteral("--output"), path},
                  kTimeoutMs);
    ASSERT_EQ(record.exitCode, 0) << describe(record);
    const QJsonObject info = infoJson(path);
    EXPECT_TRUE(info.value(QStringLiteral("complete")).toBool());
    EXPECT_EQ(info.value(QStringLiteral("boards")).toArray().size(), 3);
    const QStringList exported = exportLines(path, dir.filePath(QStringLiteral("estimates.csv")));
    EXPECT_EQ(exported.size() - 1, info.value(QStringLiteral("estimates")).toInteger());
    const QStringList recorded = withSource(exported, QStringLiteral("station"));
    ASSERT_GT(recorded.size(), 1000);
    expectSameLines(replayLines(path, dir.filePath(QStringLiteral("replay.csv"))), recorded);
}

TEST(SessionCli, AReplayReestimatesWithAnotherConfigOrMethod)
{
    SessionFixtureOptions options;
    options.durationS = 10.0;
    const auto session = recordFixture(options);
    const QStringList recorded =
        withSource(exportLines(session->path, session->file("estimates.csv")), QStringLiteral("station"));

    // The board's own parameters, as the recording keeps them.
    QString snapshot;
    {
        RecordedFile file(session->path);
        ASSERT_TRUE(file.opened());
        snapshot = file.value(QStringLiteral("SELECT json FROM parameters WHERE slot = 2 ORDER BY id DESC LIMIT 1"))
                       .toString();
    }
    ASSERT_FALSE(snapshot.isEmpty());
    const QString same = session->file("same.json");
    ASSERT_TRUE(writeBytes(same, snapshot.toUtf8()));
    expectSameLines(replayLines(session->path, session->file("same.csv"), {QStringLiteral("--config"), same}),
                    recorded);

    // A lower threshold masks more pairs; the rows stay the same RPPs.
    Result<ConfigFile> lower = parseConfigJson(snapshot.toStdString());
    ASSERT_TRUE(lower) << lower.error();
    lower.value().parameters["pdoa.threshold_deg"] = 95.0;
    const QString lowerPath = session->file("lower.json");
    ASSERT_FALSE(saveConfigFile(*lower, lowerPath.toStdString()));
    const QStringList reestimated =
        replayLines(session->path, session->file("lower.csv"), {QStringLiteral("--config"), lowerPath});
    ASSERT_EQ(reestimated.size(), recorded.size());
    int moreMasked = 0;
    for (qsizetype i = 1; i < recorded.size(); ++i) {
        const QStringList before = recorded[i].split(QLatin1Char(','));
        const QStringList after = reestimated[i].split(QLatin1Char(','));
        EXPECT_EQ(before.mid(0, 5), after.mid(0, 5)) << "same RPP, same range";
        moreMasked += after[10].count(QLatin1Char('0')) > before[10].count(QLatin1Char('0'));
        EXPECT_GE(after[10].count(QLatin1Char('0')), before[10].count(QLatin1Char('0')));
    }
    EXPECT_GT(moreMasked, (recorded.size() - 1) / 10);

    // The paper's incidence model moves the bearings.
    const QStringList paper =
        replayLines(session->path, session->file("paper.csv"), {QStringLiteral("--method"), QStringLiteral("paper")});
    ASSERT_EQ(paper.size(), recorded.size());
    int moved = 0;
    for (qsizetype i = 1; i < recorded.size(); ++i)
        moved += paper[i].split(QLatin1Char(','))[8] != recorded[i].split(QLatin1Char(','))[8];
    EXPECT_GT(moved, (recorded.size() - 1) / 2);

    // A config that is not one, or names no file, is a usage error.
    const QString broken = session->file("broken.json");
    ASSERT_TRUE(writeBytes(
        broken, QByteArrayLiteral("{\"schema_version\": 1, \"parameters\": {\"pdoa.threshold_deg\": 500}}")));
    for (const QString &config : {broken, session->file("missing.json")}) {
        const CliRun run =
            runReloki({QStringLiteral("replay"), session->path, QStringLiteral("--max"), QStringLiteral("--config"),
                       config, QStringLiteral("--csv"), session->file("never.csv")},
                      kTimeoutMs);
        EXPECT_EQ(run.exitCode, 2) << describe(run);
        EXPECT_TRUE(run.err.contains(config)) << describe(run);
        EXPECT_FALSE(QFile::exists(session->file("never.csv")));
    }
}

TEST(SessionCli, TruncatedDamagedEmptyRandomAndForeignFilesAreRefusedByEveryCommand)
{
    QTemporaryDir dir;
    const QString good = dir.filePath(QStringLiteral("good.db"));
    SessionFixtureOptions options;
    options.durationS = 8.0;
    ASSERT_EQ(writeSessionFixture(good, options), "");
    const QByteArray bytes = fileBytes(good);

    struct BadFile {
        QString name;
        QByteArray content; ///< empty name of a folder or a missing file below
        int exitCode;
    };
    std::vector<BadFile> files{
        {QStringLiteral("empty.db"), QByteArray(), 1},
        {QStringLiteral("random.db"), randomBytes(20'000, 3), 1},
        {QStringLiteral("truncated.db"), bytes.left(bytes.size() / 3), 1},
        {QStringLiteral("damaged.db"), withNoise(bytes, bytes.size() / 2 - (bytes.size() / 2) % 4096, 3 * 4096, 9), 1},
        {QStringLiteral("text.csv"), QByteArrayLiteral("host_time_s,board_id\n"), 1},
    };
    for (const BadFile &file : files)
        ASSERT_TRUE(writeBytes(dir.filePath(file.name), file.content));
    ASSERT_EQ(writeForeignDatabase(dir.filePath(QStringLiteral("foreign.db"))), "");
    files.push_back({QStringLiteral("foreign.db"), {}, 1});
    files.push_back({QStringLiteral("missing.db"), {}, 2});
    ASSERT_TRUE(QDir(dir.path()).mkdir(QStringLiteral("folder.db")));
    files.push_back({QStringLiteral("folder.db"), {}, 2});

    for (const BadFile &file : files) {
        const QString path = dir.filePath(file.name);
        const QString out = dir.filePath(QStringLiteral("out.csv"));
        for (const QStringList &command :
             {QStringList{QStringLiteral("info"), path},
              QStringList{QStringLiteral("info"), path, QStringLiteral("--json")},
              QStringList{QStringLiteral("export"), path, QStringLiteral("--csv"), out},
              QStringList{QStringLiteral("export"), path, QStringLiteral("--csv"), out, QStringLiteral("--what"),
                          QStringLiteral("measurements")},
              QStringList{QStringLiteral("export"), path, QStringLiteral("--mcap"), out},
              QStringList{QStringLiteral("replay"), path, QStringLiteral("--max"), QStringLiteral("--csv"), out}}) {
            const CliRun run = runReloki(command, kTimeoutMs);
            const std::string what = command.join(QLatin1Char(' ')).toStdString() + "\n" + describe(run);
            ASSERT_NE(run.exitCode, -1) << "crashed: " << what;
            EXPECT_EQ(run.exitCode, file.exitCode) << what;
            EXPECT_TRUE(run.err.startsWith(QStringLiteral("reloki ") + command.first() + QStringLiteral(": ") + path +
                                           QStringLiteral(": ")))
                << what;
            EXPECT_EQ(run.err.count(QLatin1Char('\n')), 1) << "one clear line: " << what;
            EXPECT_FALSE(QFile::exists(out)) << "no half output: " << what;
        }
    }
}

// Damage on many pages makes SQLite report a hundred problems: the error is
// still one line, naming the first and how many more, and --verbose lists
// them all.
TEST(SessionCli, ADamagedFilesManyProblemsAreOneLineAndVerboseListsThem)
{
    QTemporaryDir dir;
    const QString good = dir.filePath(QStringLiteral("good.db"));
    SessionFixtureOptions options;
    options.durationS = 8.0;
    ASSERT_EQ(writeSessionFixture(good, options), "");
    QByteArray bytes = fileBytes(good);
    for (qsizetype page = 3; page + 1 < bytes.size() / 4096; page += 3)
        bytes = withNoise(bytes, page * 4096 + 50, 200, static_cast<std::uint32_t>(page));
    const QString damaged = dir.filePath(QStringLiteral("damaged.db"));
    ASSERT_TRUE(writeBytes(damaged, bytes));
    const QString out = dir.filePath(QStringLiteral("out.csv"));
    for (const QStringList &command :
         {QStringList{QStringLiteral("info"), damaged},
          QStringList{QStringLiteral("export"), damaged, QStringLiteral("--csv"), out},
          QStringList{QStringLiteral("replay"), damaged, QStringLiteral("--max"), QStringLiteral("--csv"), out}}) {
        const CliRun brief = runReloki(command, kTimeoutMs);
        const std::string what = command.join(QLatin1Char(' ')).toStdString() + "\n" + describe(brief);
        EXPECT_EQ(brief.exitCode, 1) << what;
        EXPECT_EQ(brief.err.count(QLatin1Char('\n')), 1) << "one line: " << what;
        EXPECT_TRUE(brief.err.contains(QStringLiteral("damaged: "))) << what;
        EXPECT_TRUE(brief.err.contains(QStringLiteral(" more problems)"))) << what;
        EXPECT_TRUE(brief.err.contains(QStringLiteral("--verbose lists them"))) << what;

        const CliRun verbose = runReloki(command + QStringList{QStringLiteral("--verbose")}, kTimeoutMs);
        EXPECT_EQ(verbose.exitCode, 1) << describe(verbose);
        EXPECT_GT(verbose.err.count(QLatin1Char('\n')), 10) << "every problem: " << describe(verbose);
        EXPECT_FALSE(QFile::exists(out));
    }
}

TEST(SessionCli, UsageErrorsExitTwoAndSayWhatIsWrong)
{
    SessionFixtureOptions options;
    options.durationS = 2.0;
    const auto session = recordFixture(options);
    const QString out = session->file("out.csv");
    const std::vector<std::pair<QStringList, QString>> cases{
        {{QStringLiteral("info")}, QStringLiteral("a recording FILE.db is required")},
        {{QStringLiteral("info"), session->path, session->path}, QStringLiteral("one recording at a time")},
        {{QStringLiteral("info"), session->path, QStringLiteral("--bogus")}, QStringLiteral("bogus")},
        {{QStringLiteral("export"), session->path}, QStringLiteral("--csv OUT.csv is required")},
        {{QStringLiteral("export"), session->path, QStringLiteral("--csv"), out, QStringLiteral("--what"),
          QStringLiteral("everything")},
         QStringLiteral("--what must be estimates, measurements, sweep or swarm, got 'everything'")},
        {{QStringLiteral("export"), session->path, QStringLiteral("--csv"), session->file("no/such/folder/out.csv")},
         QStringLiteral("--csv: cannot create")},
        {{QStringLiteral("replay"), session->path}, QStringLiteral("--csv OUT.csv is required")},
        {{QStringLiteral("replay"), session->path, QStringLiteral("--speed"), QStringLiteral("20"),
          QStringLiteral("--csv"), out},
         QStringLiteral("--speed must be a number from 0.1 to 10, got '20'")},
        {{QStringLiteral("replay"), session->path, QStringLiteral("--speed"), QStringLiteral("fast"),
          QStringLiteral("--csv"), out},
         QStringLiteral("--speed must be a number from 0.1 to 10, got 'fast'")},
        {{QStringLiteral("replay"), session->path, QStringLiteral("--speed"), QStringLiteral("2"),
          QStringLiteral("--max"), QStringLiteral("--csv"), out},
         QStringLiteral("--speed and --max exclude each other")},
        {{QStringLiteral("replay"), session->path, QStringLiteral("--max"), QStringLiteral("--method"),
          QStringLiteral("guess"), QStringLiteral("--csv"), out},
         QStringLiteral("--method must be exact or paper, got 'guess'")},
    };
    for (const auto &[arguments, message] : cases) {
        const CliRun run = runReloki(arguments, kTimeoutMs);
        const std::string what = arguments.join(QLatin1Char(' ')).toStdString() + "\n" + describe(run);
        EXPECT_EQ(run.exitCode, 2) << what;
        EXPECT_TRUE(run.err.contains(message)) << what;
        EXPECT_FALSE(QFile::exists(out)) << what;
    }
    // Help is not an error.
    for (const char *command : {"info", "export", "replay"}) {
        const CliRun help = runReloki({QString::fromLatin1(command), QStringLiteral("--help")}, kTimeoutMs);
        EXPECT_EQ(help.exitCode, 0) << describe(help);
        EXPECT_TRUE(help.out.startsWith(QStringLiteral("Usage: reloki ") + QString::fromLatin1(command)))
            << describe(help);
    }
}
