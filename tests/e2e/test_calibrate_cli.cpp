// `reloki calibrate` against `reloki sim --pty`, through the real serial
// path: a sweep's cell markers give the poses, and the simulator's truth
// (its injected per-pair offsets and antenna delay, fixed by its seed)
// says what calibration must find.
#include "Angles.h"
#include "AntennaPairs.h"
#include "Carrier.h"
#include "RadioPhysics.h"
#include "RelokiRun.h"
#include "SimProcess.h"

#include <QRegularExpression>

#include <gtest/gtest.h>

#include <array>
#include <optional>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr int kCalibrateTimeoutMs = 150000;

/// A sweep short enough to run twice within a test, close enough (1.5 to
/// 3 m) for little phase noise, above the error regions (tilt 0..30 deg),
/// with a full turn of pan per tilt so that the azimuth ripple averages
/// out. 384 cells of 5 readings: about 60 s at speed 3, twice what two
/// calibrations of 300 readings take, so a loaded machine does not run
/// out of sweep.
SimProcess startSweep(int seed)
{
    return SimProcess(
        {QStringLiteral("--scenario"), QStringLiteral("sweep"), QStringLiteral("--seed"), QString::number(seed),
         QStringLiteral("--pan"), QStringLiteral("-180:165:15"), QStringLiteral("--tilt"), QStringLiteral("0:30:10"),
         QStringLiteral("--range"), QStringLiteral("1.5:3:0.5"), QStringLiteral("--readings"), QStringLiteral("5"),
         QStringLiteral("--speed"), QStringLiteral("3"), QStringLiteral("--duration"), QStringLiteral("3000")});
}

CliRun calibrate(const QString &port, const QStringList &extra)
{
    return runReloki(QStringList{QStringLiteral("calibrate"), QStringLiteral("--port"), port} + extra,
                     kCalibrateTimeoutMs);
}

struct BiasRow {
    double nowDeg = 0.0;
    double calibratedDeg = 0.0;
    double changeDeg = 0.0;
};

/// The bias table of a calibrate run, in pair order; nullopt (and a test
/// failure) when a row is missing.
std::optional<std::array<BiasRow, kPairCount>> biasTable(const CliRun &run)
{
    std::array<BiasRow, kPairCount> rows{};
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const QRegularExpression pattern(QStringLiteral("^") +
                                             QRegularExpression::escape(QString::fromStdString(pairLabel(pair))) +
                                             QStringLiteral(R"(\s+(-?\d+\.\d+)\s+(-?\d+\.\d+)\s+(-?\d+\.\d+)$)"),
                                         QRegularExpression::MultilineOption);
        const QRegularExpressionMatch match = pattern.match(run.out);
        EXPECT_TRUE(match.hasMatch()) << pairLabel(pair) << "\n" << describe(run);
        if (!match.hasMatch())
            return std::nullopt;
        rows[pair] = {match.captured(1).toDouble(), match.captured(2).toDouble(), match.captured(3).toDouble()};
    }
    return rows;
}

/// The median of "bearing error before|after ...: median X deg".
double medianError(const CliRun &run, const QString &which)
{
    const QRegularExpression pattern(QStringLiteral("bearing error ") + which +
                                     QStringLiteral(R"([^:]*:\s+median (\d+\.\d+) deg)"));
    const QRegularExpressionMatch match = pattern.match(run.out);
    EXPECT_TRUE(match.hasMatch()) << which.toStdString() << "\n" << describe(run);
    return match.hasMatch() ? match.captured(1).toDouble() : -1.0;
}

/// "range offset: now X cm, calibrated Y cm; median range error E cm ..."
std::optional<std::array<double, 3>> rangeLine(const CliRun &run)
{
    const QRegularExpression pattern(QStringLiteral(
        R"(range offset: now (-?\d+\.\d+) cm, calibrated (-?\d+\.\d+) cm; median range error ([-+]\d+\.\d+) cm)"));
    const QRegularExpressionMatch match = pattern.match(run.out);
    EXPECT_TRUE(match.hasMatch()) << describe(run);
    if (!match.hasMatch())
        return std::nullopt;
    return std::array<double, 3>{match.captured(1).toDouble(), match.captured(2).toDouble(),
                                 match.captured(3).toDouble()};
}

} // namespace

TEST(CalibrateCli, ASweepRecoversTheInjectedOffsetsAndWriteAndSaveMakeThemStick)
{
    constexpr int kSeed = 5;
    SimProcess sim = startSweep(kSeed);
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();

    const CliRun first = calibrate(sim.path(), {QStringLiteral("--readings"), QStringLiteral("300"),
                                                QStringLiteral("--write"), QStringLiteral("--save")});
    ASSERT_EQ(first.exitCode, 0) << describe(first);
    EXPECT_TRUE(first.out.contains(QStringLiteral("poses from the board's sweep cell markers"))) << describe(first);
    EXPECT_TRUE(first.out.contains(QStringLiteral("300 readings from neighbour 2 over"))) << describe(first);
    EXPECT_TRUE(first.out.contains(QStringLiteral("(10 warm-up discarded"))) << describe(first);

    // The truth: the rig is board 1; calibration finds minus each pair's
    // cable offset difference.
    const sim::RadioPhysics truth(kSeed, 1, ArrayKind::Rta);
    const std::array<double, kPairCount> injected = truth.pairOffsetsRad(*Carrier::forChannel(5));
    const auto table = biasTable(first);
    ASSERT_TRUE(table);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const double expectedDeg = radToDeg(wrapAngle(-injected[pair]));
        EXPECT_NEAR(radToDeg(wrapAngle(degToRad((*table)[pair].calibratedDeg - expectedDeg))), 0.0, 1.0)
            << pairLabel(pair) << ": found " << (*table)[pair].calibratedDeg << " deg, injected offset "
            << radToDeg(injected[pair]) << " deg\n"
            << describe(first);
        EXPECT_EQ((*table)[pair].nowDeg, 0.0);
    }
    const double beforeDeg = medianError(first, QStringLiteral("before"));
    const double afterDeg = medianError(first, QStringLiteral("after"));
    EXPECT_LT(afterDeg, 0.5 * beforeDeg) << describe(first);

    // The range offset: the ranging module's antenna delay bias, removed.
    // The median of 300 ranges with about 10 cm of noise is good to about
    // 0.75 cm (one sigma), and A4 sits 13 mm above the centre: 3 cm.
    const auto range = rangeLine(first);
    ASSERT_TRUE(range);
    const double delayBiasCm = (truth.antennaDelaysDtu()[3] - 16436) * 0.469;
    EXPECT_NEAR((*range)[1], -delayBiasCm, 3.0) << describe(first);

    for (const char *name : {"pdoa.bias_21_deg", "pdoa.bias_32_deg", "pdoa.bias_13_deg", "pdoa.bias_41_deg",
                             "pdoa.bias_42_deg", "pdoa.bias_43_deg", "twr.range_offset_m"})
        EXPECT_TRUE(first.out.contains(QString::fromLatin1(name) + QStringLiteral(" = "))) << name << "\n"
                                                                                           << describe(first);
    EXPECT_TRUE(first.out.contains(QStringLiteral("verified 7 of 7\nsaved to flash"))) << describe(first);

    // The board holds what was written.
    const ConfigFile written = getConfig(sim.path());
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        EXPECT_NEAR(realValue(written, biasParameterName(pair)), (*table)[pair].calibratedDeg, 0.006)
            << pairLabel(pair);
    EXPECT_NEAR(realValue(written, "twr.range_offset_m") * 100.0, (*range)[1], 0.006);

    // A second calibration on later cells finds the board calibrated: the
    // biases change by little, and the error before is the low one.
    const CliRun second = calibrate(sim.path(), {QStringLiteral("--readings"), QStringLiteral("300")});
    ASSERT_EQ(second.exitCode, 0) << describe(second);
    EXPECT_TRUE(second.out.contains(QStringLiteral("not written"))) << describe(second);
    const auto again = biasTable(second);
    ASSERT_TRUE(again);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        EXPECT_NEAR((*again)[pair].nowDeg, (*table)[pair].calibratedDeg, 0.006) << pairLabel(pair);
        EXPECT_LT(std::abs((*again)[pair].changeDeg), 1.0) << pairLabel(pair) << "\n" << describe(second);
    }
    EXPECT_LT(medianError(second, QStringLiteral("before")), 0.5 * beforeDeg) << describe(first) << describe(second);
    const auto rangeAgain = rangeLine(second);
    ASSERT_TRUE(rangeAgain);
    EXPECT_NEAR((*rangeAgain)[0], (*range)[1], 0.006);
    // Two medians of independent readings: about 1 cm apart (one sigma).
    EXPECT_LT(std::abs((*rangeAgain)[2]), 3.5) << "median range error with the calibrated offset\n" << describe(second);
}

TEST(CalibrateCli, AFixedPoseAgainstASweepingBoardIsRefused)
{
    SimProcess sim = startSweep(6);
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    const CliRun run =
        calibrate(sim.path(), {QStringLiteral("--direction"), QStringLiteral("30,10"), QStringLiteral("--write")});
    EXPECT_EQ(run.exitCode, 1) << describe(run);
    EXPECT_TRUE(run.err.contains(QStringLiteral("the board is sweeping (it sends cell markers)"))) << describe(run);
    EXPECT_FALSE(run.out.contains(QStringLiteral("verified"))) << describe(run);
    EXPECT_EQ(realValue(getConfig(sim.path()), "pdoa.bias_21_deg"), 0.0);
}

TEST(CalibrateCli, WithoutCellMarkersOrAFixedPoseItGivesUpNamingTheOptions)
{
    // The paper scenario: moving agents, no sweep.
    SimProcess sim(
        {QStringLiteral("--seed"), QStringLiteral("7"), QStringLiteral("--duration"), QStringLiteral("120")});
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    const CliRun run = calibrate(sim.path(), {QStringLiteral("--timeout"), QStringLiteral("2")});
    EXPECT_EQ(run.exitCode, 1) << describe(run);
    EXPECT_TRUE(run.err.contains(QStringLiteral("only 0 of 200 readings after 2 s"))) << describe(run);
    EXPECT_TRUE(run.err.contains(QStringLiteral("no sweep cell markers"))) << describe(run);
    EXPECT_TRUE(run.err.contains(QStringLiteral("--direction AZ_DEG,EL_DEG"))) << describe(run);
}

TEST(CalibrateCli, AFixedPoseNeedsTheNeighbourWhenSeveralAreHeard)
{
    // Board 3 of the paper scenario hears boards 1 and 2.
    SimProcess sim(
        {QStringLiteral("--seed"), QStringLiteral("8"), QStringLiteral("--duration"), QStringLiteral("120")});
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    const CliRun several = calibrate(sim.path(), {QStringLiteral("--direction"), QStringLiteral("0,0")});
    EXPECT_EQ(several.exitCode, 1) << describe(several);
    EXPECT_TRUE(several.err.contains(QStringLiteral("--neighbour ID"))) << describe(several);

    // Told which one, the fixed-pose path runs to the end (the agent moves,
    // so these biases mean nothing and are not written).
    const CliRun one =
        calibrate(sim.path(), {QStringLiteral("--direction"), QStringLiteral("0,0"), QStringLiteral("--distance"),
                               QStringLiteral("2.5"), QStringLiteral("--neighbour"), QStringLiteral("1"),
                               QStringLiteral("--readings"), QStringLiteral("20"), QStringLiteral("--warm-up"),
                               QStringLiteral("2")});
    ASSERT_EQ(one.exitCode, 0) << describe(one);
    EXPECT_TRUE(one.out.contains(QStringLiteral("fixed pose az 0.00 deg, el 0.00 deg, 2.5 m"))) << describe(one);
    EXPECT_TRUE(one.out.contains(QStringLiteral("20 readings from neighbour 1 (2 warm-up discarded"))) << describe(one);
    EXPECT_TRUE(biasTable(one));
    EXPECT_TRUE(rangeLine(one));
    EXPECT_TRUE(one.out.contains(QStringLiteral("not written"))) << describe(one);
}

TEST(CalibrateCli, BadOptionsExitTwoBeforeConnecting)
{
    struct Case {
        QStringList arguments;
        QString mention;
    };
    const QString port = QStringLiteral("/nonexistent/tty");
    for (const Case &c : {
             Case{{}, QStringLiteral("--port PORT is required")},
             Case{{QStringLiteral("--port"), port, QStringLiteral("--readings"), QStringLiteral("0")},
                  QStringLiteral("--readings")},
             Case{{QStringLiteral("--port"), port, QStringLiteral("--warm-up"), QStringLiteral("-1")},
                  QStringLiteral("--warm-up")},
             Case{{QStringLiteral("--port"), port, QStringLiteral("--direction"), QStringLiteral("10")},
                  QStringLiteral("AZ_DEG,EL_DEG")},
             Case{{QStringLiteral("--port"), port, QStringLiteral("--direction"), QStringLiteral("10,95")},
                  QStringLiteral("-90..90")},
             Case{{QStringLiteral("--port"), port, QStringLiteral("--distance"), QStringLiteral("-1")},
                  QStringLiteral("--distance")},
             Case{{QStringLiteral("--port"), port, QStringLiteral("--neighbour"), QStringLiteral("x")},
                  QStringLiteral("--neighbour")},
             Case{{QStringLiteral("--port"), port, QStringLiteral("--timeout"), QStringLiteral("0")},
                  QStringLiteral("--timeout")},
             Case{{QStringLiteral("--port"), port, QStringLiteral("--save")}, QStringLiteral("--write")},
             Case{{QStringLiteral("--port"), port, QStringLiteral("extra")},
                  QStringLiteral("unexpected argument 'extra'")},
             Case{{QStringLiteral("--port"), port, QStringLiteral("--bogus")}, QStringLiteral("bogus")},
         }) {
        const CliRun run = runReloki(QStringList{QStringLiteral("calibrate")} + c.arguments);
        EXPECT_EQ(run.exitCode, 2) << c.arguments.join(QLatin1Char(' ')).toStdString() << "\n" << describe(run);
        EXPECT_TRUE(run.err.contains(c.mention)) << c.mention.toStdString() << "\n" << describe(run);
    }
    const CliRun help = runReloki({QStringLiteral("calibrate"), QStringLiteral("--help")});
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_TRUE(help.out.contains(QStringLiteral("Usage: reloki calibrate"))) << describe(help);

    const CliRun absent = runReloki({QStringLiteral("calibrate"), QStringLiteral("--port"), port});
    EXPECT_EQ(absent.exitCode, 1) << describe(absent);
}
