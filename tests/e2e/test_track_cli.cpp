// `reloki track --simulate` as a user runs it: the real binary tracking the
// simulated paper scenario, the JSON it ends with, the target
// (filtered RMS at most half the raw estimates', lag within one RPP
// period), and the options it must refuse.
#include "LastLineJson.h"
#include "RelokiRun.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <gtest/gtest.h>

using namespace reloki::test;

namespace {

constexpr int kTimeoutMs = 170'000;

} // namespace

TEST(TrackCli, ShortRunMeetsTheTargetAndEndsWithJson)
{
    const CliRun run = runReloki({QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--duration"),
                                  QStringLiteral("30"), QStringLiteral("--json")},
                                 kTimeoutMs);
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    const QJsonObject json = lastLineJson(run.out);
    ASSERT_FALSE(json.isEmpty()) << describe(run);
    for (const char *key : {"raw_rms_m", "filtered_rms_m", "lowpass_rms_m", "ratio", "lag_ms", "rpp_period_ms",
                            "lag_periods", "points", "gated", "neighbours", "target_met"})
        EXPECT_TRUE(json.contains(QLatin1String(key))) << key << "\n" << describe(run);

    const double raw = json.value(QStringLiteral("raw_rms_m")).toDouble();
    const double filtered = json.value(QStringLiteral("filtered_rms_m")).toDouble();
    EXPECT_GT(raw, 0.0);
    EXPECT_GT(filtered, 0.0);
    EXPECT_NEAR(json.value(QStringLiteral("ratio")).toDouble(), filtered / raw, 1e-9);
    EXPECT_LT(json.value(QStringLiteral("ratio")).toDouble(), 0.5) << describe(run);
    const double lagMs = json.value(QStringLiteral("lag_ms")).toDouble();
    EXPECT_GE(lagMs, 0.0);
    EXPECT_LE(lagMs, json.value(QStringLiteral("rpp_period_ms")).toDouble()) << describe(run);
    EXPECT_GT(json.value(QStringLiteral("rpp_period_ms")).toDouble(), 46.0); // two agents share the air
    EXPECT_TRUE(json.value(QStringLiteral("target_met")).toBool());

    // Both agents of the paper scenario, each with its own figures.
    const QJsonArray neighbours = json.value(QStringLiteral("neighbours")).toArray();
    ASSERT_EQ(neighbours.size(), 2) << describe(run);
    for (const QJsonValue &n : neighbours) {
        EXPECT_GT(n.toObject().value(QStringLiteral("points")).toInt(), 100);
        EXPECT_TRUE(n.toObject().contains(QStringLiteral("lag_ms")));
    }
    // The human-readable table comes first.
    EXPECT_TRUE(run.out.contains(QStringLiteral("filtered_rms_m"))) << describe(run);
}

TEST(TrackCli, BadOptionsExitWithUsageError)
{
    const QStringList bad[] = {
        {QStringLiteral("track")},
        {QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--duration"), QStringLiteral("0")},
        {QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--duration"), QStringLiteral("nan")},
        {QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--seed"), QStringLiteral("x")},
        {QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--range-sigma"), QStringLiteral("-1")},
        {QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--bearing-sigma-deg"),
         QStringLiteral("95")},
        {QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--process-noise"), QStringLiteral("0")},
        {QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--lowpass-alpha"), QStringLiteral("2")},
        {QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--calibration"),
         QStringLiteral("maybe")},
        {QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--no-such-option")},
        {QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("extra")},
    };
    for (const QStringList &arguments : bad) {
        const CliRun run = runReloki(arguments);
        EXPECT_EQ(run.exitCode, 2) << describe(run);
        EXPECT_TRUE(run.err.contains(QStringLiteral("reloki track"))) << describe(run);
        EXPECT_TRUE(run.out.isEmpty()) << describe(run);
    }
}

TEST(TrackCli, HelpListsTheOptions)
{
    const CliRun run = runReloki({QStringLiteral("track"), QStringLiteral("--help")});
    EXPECT_EQ(run.exitCode, 0) << describe(run);
    for (const char *option : {"--simulate", "--seed", "--duration", "--range-sigma", "--bearing-sigma-deg",
                               "--process-noise", "--lowpass-alpha", "--calibration", "--json"})
        EXPECT_TRUE(run.out.contains(QLatin1String(option))) << option;
}
