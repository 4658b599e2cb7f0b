// `reloki bench --quick`: every path measured on the real binary, the
// figures the performance issue names in the JSON, the simulated session
// kept for the window's replay bench, bad options refused.
// No figure is compared with its budget here: timings belong to the
// machine (docs/performance.md), the test checks that each was measured.
#include "LastLineJson.h"
#include "RelokiRun.h"
#include "SessionSchema.h"

#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cmath>

using namespace reloki::test;

namespace {

constexpr int kQuickRunMs = 10 * 60 * 1000; // a sanitizer build on a loaded machine

} // namespace

TEST(BenchCli, QuickRunMeasuresEveryPathAndEndsWithTheJson)
{
    QTemporaryDir folder;
    ASSERT_TRUE(folder.isValid());
    const QString kept = folder.filePath(QStringLiteral("quick-session.db"));
    const CliRun run = runReloki({QStringLiteral("bench"), QStringLiteral("--quick"), QStringLiteral("--json"),
                                  QStringLiteral("--keep-session"), kept},
                                 kQuickRunMs);
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    // The five-minute session it simulated stays, a recording like any other.
    ASSERT_TRUE(QFileInfo::exists(kept));
    const CliRun info = runReloki({QStringLiteral("info"), kept});
    EXPECT_EQ(info.exitCode, 0) << describe(info);
    EXPECT_TRUE(info.out.contains(
        QStringLiteral("session recording, schema %1, complete").arg(reloki::session::kSchemaVersion)))
        << info.out.toStdString();
    EXPECT_TRUE(info.out.contains(QStringLiteral("rpp_report"))) << info.out.toStdString();
    ASSERT_GE(run.out.trimmed().count(QLatin1Char('\n')), 2) << describe(run);
    const QJsonObject figures = lastLineJson(run.out);
    ASSERT_FALSE(figures.isEmpty()) << describe(run);
    for (const char *key :
         {"decode_frames_per_s", "estimate_exact_ns", "estimate_ml_us", "pipeline_rpp_per_s", "record_frames_per_s",
          "replay_speedup", "seek_ms", "covmap_paper_s", "headroom_vs_line_rate", "pipeline_32_neighbours_ratio"}) {
        const QJsonValue value = figures.value(QLatin1String(key));
        ASSERT_TRUE(value.isDouble()) << key << "\n" << describe(run);
        EXPECT_TRUE(std::isfinite(value.toDouble()) && value.toDouble() > 0.0) << key << " = " << value.toDouble();
    }
    EXPECT_TRUE(figures.value(QStringLiteral("quick")).toBool());
    // The headroom is the pipeline's throughput over what the line carries.
    const double lineFrames = figures.value(QStringLiteral("pipeline_rpp_per_s")).toDouble() /
                              figures.value(QStringLiteral("headroom_vs_line_rate")).toDouble();
    EXPECT_GT(lineFrames, 500.0);
    EXPECT_LT(lineFrames, 1500.0); // 92,160 bytes/s over frames of some 60 to 180 bytes
    // The table names every path beside its budget.
    for (const char *row : {"frame decoding", "exact bearing estimate", "maximum-likelihood estimate",
                            "pipeline, bytes", "pipeline, one board hearing 32 x 50 RPP/s", "recording",
                            "replay as fast as possible", "seek anywhere", "covariance map", "chart decimation"})
        EXPECT_TRUE(run.out.contains(QLatin1String(row))) << row << "\n" << run.out.toStdString();
    EXPECT_TRUE(run.out.contains(QStringLiteral(">= 1e+06"))) << run.out.toStdString();
}

TEST(BenchCli, BadOptionsExitTwoNamingTheProblem)
{
    for (const QStringList &bad : {QStringList{QStringLiteral("--frobnicate")}, QStringList{QStringLiteral("extra")}}) {
        const CliRun run = runReloki(QStringList{QStringLiteral("bench")} + bad);
        EXPECT_EQ(run.exitCode, 2) << describe(run);
        EXPECT_TRUE(run.err.contains(bad.first().mid(bad.first().startsWith(QLatin1Char('-')) ? 2 : 0)))
            << run.err.toStdString();
        EXPECT_TRUE(run.out.isEmpty()) << run.out.toStdString();
    }
    // --keep-session makes a new file and leaves an existing one alone.
    QTemporaryDir folder;
    ASSERT_TRUE(folder.isValid());
    const QString existing = folder.filePath(QStringLiteral("mine.db"));
    {
        QFile file(existing);
        ASSERT_TRUE(file.open(QIODevice::WriteOnly));
        file.write("not to be replaced");
    }
    const CliRun run =
        runReloki({QStringLiteral("bench"), QStringLiteral("--quick"), QStringLiteral("--keep-session"), existing});
    EXPECT_EQ(run.exitCode, 2) << describe(run);
    EXPECT_TRUE(run.err.contains(existing)) << run.err.toStdString();
    QFile file(existing);
    ASSERT_TRUE(file.open(QIODevice::ReadOnly));
    EXPECT_EQ(file.readAll(), QByteArray("not to be replaced"));
}
