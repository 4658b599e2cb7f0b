#include "Angles.h"
#include "BiasCalibration.h"
#include "BearingEstimator.h"
#include "Direction.h"
#include "MeasurementModel.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace reloki;

namespace {

// Readings from random directions with per-antenna phase offsets (cables,
// module paths) and per-antenna Gaussian noise.
std::vector<CalibrationReading> makeReadings(const ArrayGeometry &geometry, const std::array<double, 4> &offsets,
                                             double noiseRad, int count, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> common(-kPi, kPi);
    std::vector<CalibrationReading> readings;
    for (int m = 0; m < count; ++m) {
        CalibrationReading reading;
        reading.trueDirection = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
        reading.phaseOfArrivalRad = idealPhasesOfArrival(geometry, reading.trueDirection, common(rng));
        for (std::size_t n = 0; n < 4; ++n)
            reading.phaseOfArrivalRad[n] += offsets[n] + noiseRad * normal(rng);
        readings.push_back(reading);
    }
    return readings;
}

std::array<double, 6> expectedBiases(const std::array<double, 4> &offsets)
{
    std::array<double, 6> bias{};
    for (std::size_t pair = 0; pair < 6; ++pair)
        bias[pair] = wrapAngle(-(offsets[kAntennaPairs[pair].n] - offsets[kAntennaPairs[pair].o]));
    return bias;
}

} // namespace

TEST(BiasCalibration, NoiseFreeReadingsGiveTheExactBiases)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(*Carrier::forChannel(5));
    const std::array<double, 4> offsets{0.4, -1.1, 2.9, -2.5};
    const auto readings = makeReadings(geometry, offsets, 0.0, 20, 1);
    const auto bias = calibrateBiases(geometry, readings);
    const auto expected = expectedBiases(offsets);
    for (std::size_t pair = 0; pair < 6; ++pair)
        EXPECT_NEAR(wrapAngle(bias[pair] - expected[pair]), 0.0, 1e-9) << pair;
}

TEST(BiasCalibration, Recovers200ReadingsAt3DegNoiseWithinHalfADegree)
{
    const Carrier carrier = *Carrier::forChannel(5);
    for (const ArrayGeometry &geometry : {*ArrayGeometry::rta(carrier), *ArrayGeometry::orthogonal(carrier)}) {
        const std::array<double, 4> offsets{degToRad(25.0), degToRad(-70.0), degToRad(140.0), degToRad(-10.0)};
        const auto readings = makeReadings(geometry, offsets, degToRad(3.0), 200, 2024);
        const auto bias = calibrateBiases(geometry, readings);
        const auto expected = expectedBiases(offsets);
        for (std::size_t pair = 0; pair < 6; ++pair)
            EXPECT_LT(std::abs(radToDeg(wrapAngle(bias[pair] - expected[pair]))), 0.5) << pairLabel(pair);
    }
}

TEST(BiasCalibration, CalibratedBiasesRemoveTheBearingError)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(*Carrier::forChannel(5));
    const std::array<double, 4> offsets{degToRad(30.0), degToRad(-20.0), degToRad(10.0), degToRad(-35.0)};
    EstimatorConfig config;
    config.biasRad = calibrateBiases(geometry, makeReadings(geometry, offsets, degToRad(3.0), 200, 5));
    const auto check = makeReadings(geometry, offsets, 0.0, 100, 6);
    const BearingEstimator calibrated(geometry, config);
    const BearingEstimator raw(geometry, {});
    double calibratedError = 0.0;
    double rawError = 0.0;
    for (const CalibrationReading &reading : check) {
        const BearingEstimate a = calibrated.estimate(reading.phaseOfArrivalRad);
        const BearingEstimate b = raw.estimate(reading.phaseOfArrivalRad);
        if (a.hasBearing())
            calibratedError += radToDeg(greatCircleAngle(a.direction, reading.trueDirection)) / check.size();
        if (b.hasBearing())
            rawError += radToDeg(greatCircleAngle(b.direction, reading.trueDirection)) / check.size();
    }
    EXPECT_LT(calibratedError, 1.0);
    EXPECT_GT(rawError, 5.0 * calibratedError);
}

TEST(BiasCalibration, NoReadingsGiveZeroBiases)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(*Carrier::forChannel(5));
    const auto bias = calibrateBiases(geometry, {});
    for (double b : bias)
        EXPECT_EQ(b, 0.0);
}
