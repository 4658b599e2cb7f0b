// The calibration collector (which readings count) and the statistics of
// a calibration: quantiles, bearing error before and after, range offset.
#include "Angles.h"
#include "BiasCalibration.h"
#include "CalibrationCollector.h"
#include "Direction.h"
#include "MeasurementModel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace reloki;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const std::array<double, 4> kPhases{0.1, 0.2, 0.3, 0.4};

CalibrationCollectorOptions options(std::size_t readings, std::size_t warmUp)
{
    CalibrationCollectorOptions o;
    o.readings = readings;
    o.warmUp = warmUp;
    return o;
}

} // namespace

TEST(CalibrationStatistics, QuantilesInterpolateBetweenOrderStatistics)
{
    EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
    EXPECT_EQ(quantile({4.0}, 0.9), 4.0);
    EXPECT_EQ(quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
    EXPECT_EQ(quantile({4.0, 1.0, 3.0, 2.0}, 0.5), 2.5);
    EXPECT_DOUBLE_EQ(quantile({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.9), 9.0);
    EXPECT_DOUBLE_EQ(quantile({0.0, 10.0}, 0.9), 9.0);
    EXPECT_EQ(quantile({0.0, 10.0}, 0.0), 0.0);
    EXPECT_EQ(quantile({0.0, 10.0}, 1.0), 10.0);
}

TEST(CalibrationStatistics, BearingErrorsCountAReadingWithoutABearingAs180Deg)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(*Carrier::forChannel(5));
    std::vector<CalibrationReading> readings;
    for (int i = 0; i < 9; ++i) {
        const Eigen::Vector3d u = directionFromAzEl(degToRad(10.0 * i), degToRad(5.0));
        readings.push_back({idealPhasesOfArrival(geometry, u, 0.3), u, std::nullopt});
    }
    BearingErrorSummary exact = bearingErrors(geometry, {}, readings);
    EXPECT_EQ(exact.readings, 9u);
    EXPECT_EQ(exact.withoutBearing, 0u);
    EXPECT_LT(exact.medianDeg, 1e-6);
    EXPECT_LT(exact.p90Deg, 1e-6);

    readings.push_back({{kNaN, 0.0, 0.0, 0.0}, Eigen::Vector3d::UnitX(), std::nullopt});
    const BearingErrorSummary withBad = bearingErrors(geometry, {}, readings);
    EXPECT_EQ(withBad.withoutBearing, 1u);
    EXPECT_NEAR(withBad.p90Deg, 0.1 * 180.0, 1e-9) << "p90 of nine zeros and one 180";

    EXPECT_TRUE(std::isnan(bearingErrors(geometry, {}, {}).medianDeg));
}

TEST(CalibrationStatistics, CalibratedBiasesLowerTheErrorOnTheSameReadings)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(*Carrier::forChannel(5));
    const std::array<double, 4> offsets{degToRad(15.0), degToRad(-12.0), degToRad(4.0), degToRad(-9.0)};
    std::vector<CalibrationReading> readings;
    for (int i = 0; i < 48; ++i) {
        const Eigen::Vector3d u = directionFromAzEl(degToRad(7.5 * i), degToRad(-20.0 + i));
        CalibrationReading reading{idealPhasesOfArrival(geometry, u, 0.1 * i), u, std::nullopt};
        for (std::size_t n = 0; n < 4; ++n)
            reading.phaseOfArrivalRad[n] += offsets[n];
        readings.push_back(reading);
    }
    EstimatorConfig calibrated;
    calibrated.biasRad = calibrateBiases(geometry, readings);
    const BearingErrorSummary before = bearingErrors(geometry, {}, readings);
    const BearingErrorSummary after = bearingErrors(geometry, calibrated, readings);
    EXPECT_GT(before.medianDeg, 3.0);
    EXPECT_LT(after.medianDeg, 1e-6);
    EXPECT_LT(after.p90Deg, 1e-6);
}

TEST(CalibrationStatistics, TheRangeOffsetIsTheMedianErrorAndIgnoresRareLatePaths)
{
    std::vector<RangeReading> readings;
    for (int i = 0; i < 99; ++i) // 3.04 +- up to 2 cm, with the board's current offset of 1 cm in it
        readings.push_back({3.04 + 0.02 * std::sin(i), 3.0});
    readings.push_back({4.2, 3.0}); // a late path
    const RangeOffsetCalibration result = calibrateRangeOffset(readings, 0.01);
    EXPECT_EQ(result.readings, 100u);
    EXPECT_NEAR(result.medianErrorBeforeM, 0.04, 0.005);
    EXPECT_NEAR(result.offsetM, 0.01 - 0.04, 0.005);
    EXPECT_NEAR(result.medianErrorAfterM, 0.0, 1e-12);
    EXPECT_LT(result.p90AbsErrorAfterM, 0.021);
    EXPECT_GT(result.p90AbsErrorBeforeM, 0.04);

    const RangeOffsetCalibration none = calibrateRangeOffset({}, 0.25);
    EXPECT_EQ(none.offsetM, 0.25);
    EXPECT_TRUE(std::isnan(none.medianErrorBeforeM));
}

TEST(CalibrationCollector, ASweepWaitsForTheFirstCellThenDiscardsTheWarmUp)
{
    CalibrationCollector collector(options(3, 2));
    EXPECT_TRUE(collector.calibratesBiases());
    EXPECT_TRUE(collector.calibratesRange());
    EXPECT_EQ(collector.reading(2, kPhases, 1.5), CalibrationCollector::Outcome::NoPose);
    ASSERT_TRUE(collector.cellMarker(degToRad(30.0), degToRad(10.0), 2.5));
    EXPECT_EQ(collector.reading(2, kPhases, 2.6), CalibrationCollector::Outcome::WarmUp);
    EXPECT_EQ(collector.reading(2, {kNaN, 0, 0, 0}, 2.6), CalibrationCollector::Outcome::NoMeasurement);
    EXPECT_EQ(collector.reading(2, kPhases, std::nullopt), CalibrationCollector::Outcome::NoMeasurement);
    EXPECT_EQ(collector.reading(2, kPhases, 2.6), CalibrationCollector::Outcome::WarmUp);
    EXPECT_EQ(collector.reading(2, kPhases, 2.6), CalibrationCollector::Outcome::Kept);
    ASSERT_TRUE(collector.cellMarker(degToRad(-90.0), degToRad(0.0), 3.5));
    EXPECT_EQ(collector.reading(2, kPhases, 3.6), CalibrationCollector::Outcome::Kept);
    EXPECT_FALSE(collector.complete());
    EXPECT_EQ(collector.reading(2, kPhases, 3.7), CalibrationCollector::Outcome::Kept);
    EXPECT_TRUE(collector.complete());
    EXPECT_EQ(collector.reading(2, kPhases, 3.7), CalibrationCollector::Outcome::Complete);

    ASSERT_EQ(collector.directionReadings().size(), 3u);
    EXPECT_LT(
        (collector.directionReadings()[0].trueDirection - directionFromAzEl(degToRad(30.0), degToRad(10.0))).norm(),
        1e-12);
    EXPECT_LT((collector.directionReadings()[2].trueDirection - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
    EXPECT_EQ(collector.directionReadings()[1].phaseOfArrivalRad, kPhases);
    ASSERT_EQ(collector.rangeReadings().size(), 3u);
    EXPECT_EQ(collector.rangeReadings()[0].trueM, 2.5);
    EXPECT_EQ(collector.rangeReadings()[2].measuredM, 3.7);
    EXPECT_EQ(collector.neighbour(), std::uint16_t{2});
    EXPECT_EQ(collector.cellsSeen(), 2u);
    EXPECT_EQ(collector.cellsUsed(), 2u);
    EXPECT_EQ(collector.count(CalibrationCollector::Outcome::WarmUp), 2u);
    EXPECT_EQ(collector.count(CalibrationCollector::Outcome::NoMeasurement), 2u);
    EXPECT_EQ(collector.count(CalibrationCollector::Outcome::NoPose), 1u);
}

TEST(CalibrationCollector, AFixedDirectionCalibratesBiasesOnlyAndRefusesCellMarkers)
{
    CalibrationCollectorOptions o = options(2, 1);
    o.fixedPose = CalibrationPose{directionFromAzEl(degToRad(45.0), 0.0), std::nullopt};
    CalibrationCollector collector(o);
    EXPECT_TRUE(collector.calibratesBiases());
    EXPECT_FALSE(collector.calibratesRange());
    EXPECT_EQ(collector.reading(1, kPhases, std::nullopt), CalibrationCollector::Outcome::WarmUp)
        << "no range is needed";
    EXPECT_FALSE(collector.cellMarker(0.0, 0.0, 2.0));
    EXPECT_EQ(collector.reading(1, kPhases, 2.0), CalibrationCollector::Outcome::Kept);
    EXPECT_EQ(collector.reading(1, kPhases, 2.0), CalibrationCollector::Outcome::Kept);
    EXPECT_TRUE(collector.complete());
    EXPECT_EQ(collector.directionReadings().size(), 2u);
    EXPECT_TRUE(collector.rangeReadings().empty());
    EXPECT_EQ(collector.cellsSeen(), 0u);
}

TEST(CalibrationCollector, AKnownDistanceAloneCalibratesTheRangeWithoutPhases)
{
    CalibrationCollectorOptions o = options(2, 0);
    o.fixedPose = CalibrationPose{std::nullopt, 4.0};
    CalibrationCollector collector(o);
    EXPECT_FALSE(collector.calibratesBiases());
    EXPECT_TRUE(collector.calibratesRange());
    EXPECT_EQ(collector.reading(1, {kNaN, kNaN, kNaN, kNaN}, 4.1), CalibrationCollector::Outcome::Kept);
    EXPECT_EQ(collector.reading(1, kPhases, std::nullopt), CalibrationCollector::Outcome::NoMeasurement);
    EXPECT_EQ(collector.reading(1, kPhases, 3.9), CalibrationCollector::Outcome::Kept);
    EXPECT_TRUE(collector.directionReadings().empty());
    ASSERT_EQ(collector.rangeReadings().size(), 2u);
    EXPECT_EQ(collector.rangeReadings()[1].trueM, 4.0);
}

TEST(CalibrationCollector, ASecondNeighbourIsRefusedUnlessOneWasChosen)
{
    CalibrationCollectorOptions o = options(5, 0);
    o.fixedPose = CalibrationPose{Eigen::Vector3d::UnitX(), 2.0};
    CalibrationCollector any(o);
    EXPECT_EQ(any.reading(4, kPhases, 2.0), CalibrationCollector::Outcome::Kept);
    EXPECT_EQ(any.reading(7, kPhases, 2.0), CalibrationCollector::Outcome::SecondNeighbour);
    EXPECT_EQ(any.neighbour(), std::uint16_t{4});

    o.neighbour = 7;
    CalibrationCollector chosen(o);
    EXPECT_EQ(chosen.reading(4, kPhases, 2.0), CalibrationCollector::Outcome::OtherNeighbour);
    EXPECT_EQ(chosen.reading(7, kPhases, 2.0), CalibrationCollector::Outcome::Kept);
    EXPECT_EQ(chosen.count(CalibrationCollector::Outcome::OtherNeighbour), 1u);
    EXPECT_EQ(chosen.kept(), 1u);
}
