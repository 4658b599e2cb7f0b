#include "Angles.h"
#include "ArrayGeometry.h"
#include "BearingBound.h"
#include "Direction.h"
#include "MeasurementModel.h"
#include "MlBearingEstimator.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace reloki;

namespace {

Carrier channel(int number) { return *Carrier::forChannel(number); }

// An irregular array, none of the built-in shapes: baselines of 10 to 30 mm.
ArrayGeometry irregularArray()
{
    const ArrayGeometry::Positions positions{
        {{0.011, 0.002, -0.004}, {-0.006, 0.013, 0.001}, {-0.007, -0.010, 0.003}, {0.001, -0.001, 0.015}}};
    return *ArrayGeometry::fromPositions(positions, channel(5));
}

// The directions of a 15 deg az/el grid, each pole once.
std::vector<Eigen::Vector3d> gridDirections()
{
    std::vector<Eigen::Vector3d> directions;
    for (int elDeg = -90; elDeg <= 90; elDeg += 15) {
        for (int azDeg = -180; azDeg < 180; azDeg += 15) {
            directions.push_back(directionFromAzEl(degToRad(azDeg), degToRad(elDeg)));
            if (std::abs(elDeg) == 90)
                break;
        }
    }
    return directions;
}

void expectExactOnNoiseFreeGrid(const ArrayGeometry &geometry)
{
    const MlBearingEstimator estimator(geometry, EstimatorConfig{});
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> commonPhase(-20.0, 20.0);
    double worstDeg = 0.0;
    for (const Eigen::Vector3d &u : gridDirections()) {
        const BearingEstimate estimate = estimator.estimate(idealPhasesOfArrival(geometry, u, commonPhase(rng)));
        ASSERT_EQ(estimate.status, BearingStatus::Ok) << u.transpose();
        EXPECT_EQ(estimate.maskString(), "111111");
        EXPECT_GT(estimate.confidence, 0.99) << u.transpose();
        worstDeg = std::max(worstDeg, radToDeg(greatCircleAngle(estimate.direction, u)));
        for (const PairRow &row : estimate.rows) {
            EXPECT_EQ(row.state, RowState::Used);
            EXPECT_NEAR(row.residual, 0.0, 1e-6);
        }
    }
    EXPECT_LT(worstDeg, 0.01);
}

} // namespace

TEST(MlBearingEstimator, NoiseFreeRtaGridIsExact)
{
    expectExactOnNoiseFreeGrid(*ArrayGeometry::rta(channel(5)));
    expectExactOnNoiseFreeGrid(*ArrayGeometry::rta(channel(9)));
}

TEST(MlBearingEstimator, NoiseFreeOrthogonalGridIsExactWhereThePaperMethodHasNoBearing)
{
    expectExactOnNoiseFreeGrid(*ArrayGeometry::orthogonal(channel(5)));
}

TEST(MlBearingEstimator, NoiseFreeCustomArrayGridIsExact) { expectExactOnNoiseFreeGrid(irregularArray()); }

TEST(MlBearingEstimator, AzimuthAndElevationFollowTheDirection)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    const MlBearingEstimator estimator(geometry, EstimatorConfig{});
    const BearingEstimate estimate =
        estimator.estimate(idealPhasesOfArrival(geometry, directionFromAzEl(degToRad(-150.0), degToRad(50.0))));
    ASSERT_TRUE(estimate.hasBearing());
    EXPECT_NEAR(radToDeg(estimate.azEl.azimuth), -150.0, 0.01);
    EXPECT_NEAR(radToDeg(estimate.azEl.elevation), 50.0, 0.01);
}

TEST(MlBearingEstimator, PairBiasesUndoPerAntennaOffsets)
{
    // A board's cables add o_n to each antenna; the calibrated bias of pair
    // (n, o) is -(o_n - o_o), wrapped, as the linear methods take it.
    const ArrayGeometry geometry = *ArrayGeometry::orthogonal(channel(5));
    const std::array<double, kAntennaCount> offsets{2.5, -1.0, 0.4, 3.0};
    EstimatorConfig config;
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        config.biasRad[pair] = wrapAngle(-(offsets[kAntennaPairs[pair].n] - offsets[kAntennaPairs[pair].o]));
    const MlBearingEstimator calibrated(geometry, config);
    const MlBearingEstimator uncalibrated(geometry, EstimatorConfig{});
    double worstCalibratedDeg = 0.0;
    double worstUncalibratedDeg = 0.0;
    for (const Eigen::Vector3d &u : gridDirections()) {
        std::array<double, kAntennaCount> phases = idealPhasesOfArrival(geometry, u, 0.7);
        for (std::size_t n = 0; n < kAntennaCount; ++n)
            phases[n] += offsets[n];
        const BearingEstimate estimate = calibrated.estimate(phases);
        ASSERT_EQ(estimate.status, BearingStatus::Ok);
        worstCalibratedDeg = std::max(worstCalibratedDeg, radToDeg(greatCircleAngle(estimate.direction, u)));
        const BearingEstimate raw = uncalibrated.estimate(phases);
        worstUncalibratedDeg = std::max(worstUncalibratedDeg, radToDeg(greatCircleAngle(raw.direction, u)));
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            const AntennaPair &ids = kAntennaPairs[pair];
            EXPECT_NEAR(estimate.rows[pair].phaseDifferenceRad,
                        wrapAngle(phases[ids.n] - phases[ids.o] + config.biasRad[pair]), 1e-12);
        }
    }
    EXPECT_LT(worstCalibratedDeg, 0.01);
    EXPECT_GT(worstUncalibratedDeg, 10.0); // the offsets matter, so the biases did the work
}

TEST(MlBearingEstimator, TwoDirectionsWithTheSamePhasesAreAmbiguous)
{
    // Orthogonal array with a full wavelength per edge (spacing factor 2):
    // u and its mirror in x give phases 2 pi apart on antenna 1, the same
    // phases once wrapped.
    const ArrayGeometry geometry = *ArrayGeometry::orthogonal(channel(5), 2.0);
    const Eigen::Vector3d u(0.5, std::sqrt(0.75), 0.0);
    const Eigen::Vector3d mirror(-0.5, std::sqrt(0.75), 0.0);
    const MlBearingEstimator estimator(geometry, EstimatorConfig{});
    for (const Eigen::Vector3d &truth : {u, mirror}) {
        const BearingEstimate estimate = estimator.estimate(idealPhasesOfArrival(geometry, truth, 0.3));
        EXPECT_EQ(estimate.status, BearingStatus::Ambiguous);
        EXPECT_FALSE(estimate.hasBearing());
        EXPECT_NEAR(estimate.confidence, 0.5, 0.01);
        // The peak it holds is one of the two, not a point between them.
        const double toOne =
            std::min(greatCircleAngle(estimate.direction, u), greatCircleAngle(estimate.direction, mirror));
        EXPECT_LT(radToDeg(toOne), 0.01);
    }
    // With noise the measured likelihoods of the two peaks part by chance;
    // the array still cannot tell them apart, so it stays Ambiguous.
    std::mt19937_64 rng(5);
    std::normal_distribution<double> normal;
    int ambiguous = 0;
    for (int trial = 0; trial < 50; ++trial) {
        std::array<double, kAntennaCount> phases = idealPhasesOfArrival(geometry, u, 1.0);
        for (double &phase : phases)
            phase += degToRad(3.0) * normal(rng);
        ambiguous += estimator.estimate(phases).status == BearingStatus::Ambiguous ? 1 : 0;
    }
    EXPECT_EQ(ambiguous, 50);
    // Away from the aliasing circle the same array is unambiguous.
    const Eigen::Vector3d elsewhere = directionFromAzEl(degToRad(0.0), degToRad(-45.0));
    const BearingEstimate clear = estimator.estimate(idealPhasesOfArrival(geometry, elsewhere, 0.3));
    EXPECT_EQ(clear.status, BearingStatus::Ok);
    EXPECT_LT(radToDeg(greatCircleAngle(clear.direction, elsewhere)), 0.01);
}

TEST(MlBearingEstimator, NonFinitePhasesAreBadInput)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    const MlBearingEstimator estimator(geometry, EstimatorConfig{});
    for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()}) {
        for (std::size_t antenna = 0; antenna < kAntennaCount; ++antenna) {
            std::array<double, kAntennaCount> phases{0.1, 0.2, 0.3, 0.4};
            phases[antenna] = bad;
            const BearingEstimate estimate = estimator.estimate(phases);
            EXPECT_EQ(estimate.status, BearingStatus::BadInput);
            EXPECT_FALSE(estimate.hasBearing());
        }
    }
    EstimatorConfig badBias;
    badBias.biasRad[2] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(MlBearingEstimator(geometry, badBias).estimate({0.1, 0.2, 0.3, 0.4}).status, BearingStatus::BadInput);
}

TEST(MlBearingEstimator, ResidualsAreWrappedPairMisfitsAtTheEstimate)
{
    const ArrayGeometry geometry = *ArrayGeometry::orthogonal(channel(5));
    const MlBearingEstimator estimator(geometry, EstimatorConfig{});
    std::mt19937_64 rng(9);
    std::normal_distribution<double> normal;
    const double k = geometry.carrier().wavenumber();
    for (int trial = 0; trial < 200; ++trial) {
        const Eigen::Vector3d u = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
        std::array<double, kAntennaCount> phases = idealPhasesOfArrival(geometry, u, 2.0);
        for (double &phase : phases)
            phase += degToRad(8.0) * normal(rng);
        const BearingEstimate estimate = estimator.estimate(phases);
        ASSERT_NE(estimate.status, BearingStatus::BadInput);
        EXPECT_EQ(estimate.mask, 0x3F);
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            const double model = k * geometry.baselines().row(static_cast<Eigen::Index>(pair)).dot(estimate.direction);
            EXPECT_NEAR(estimate.rows[pair].residual, wrapAngle(estimate.rows[pair].phaseDifferenceRad - model), 1e-9);
            EXPECT_LE(std::abs(estimate.rows[pair].residual), kPi);
        }
    }
}

TEST(MlBearingEstimator, CovarianceIsPositiveDefiniteAndMatchesTheBoundAtSmallNoise)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    const double sigma = degToRad(1.0);
    MlOptions options;
    options.phaseNoiseRad = sigma;
    const MlBearingEstimator estimator(geometry, EstimatorConfig{}, options);
    std::mt19937_64 rng(21);
    std::normal_distribution<double> normal;
    for (const AzEl truth : {AzEl{degToRad(30.0), degToRad(20.0)}, AzEl{degToRad(-120.0), degToRad(-45.0)}}) {
        const Eigen::Vector3d u = directionFromAzEl(truth.azimuth, truth.elevation);
        const BearingBound bound = bearingBound(geometry, u, sigma);
        constexpr int kDraws = 4000;
        Eigen::Matrix2d sampleCovariance = Eigen::Matrix2d::Zero();
        Eigen::Matrix2d meanReported = Eigen::Matrix2d::Zero();
        for (int draw = 0; draw < kDraws; ++draw) {
            std::array<double, kAntennaCount> phases = idealPhasesOfArrival(geometry, u, -1.2);
            for (double &phase : phases)
                phase += sigma * normal(rng);
            const BearingEstimate estimate = estimator.estimate(phases);
            ASSERT_EQ(estimate.status, BearingStatus::Ok);
            const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(estimate.covariance);
            ASSERT_GT(solver.eigenvalues()(0), 0.0);
            const Eigen::Vector2d error(wrapAngle(estimate.azEl.azimuth - truth.azimuth),
                                        estimate.azEl.elevation - truth.elevation);
            sampleCovariance += error * error.transpose() / kDraws;
            meanReported += estimate.covariance / kDraws;
        }
        // The reported covariance is the curvature's: within a few percent
        // of the bound; the spread of the estimates within sampling error.
        const double scale = bound.covariance.norm();
        EXPECT_LT((meanReported - bound.covariance).norm(), 0.05 * scale) << meanReported << "\n" << bound.covariance;
        EXPECT_LT((sampleCovariance - bound.covariance).norm(), 0.12 * scale) << sampleCovariance << "\n"
                                                                              << bound.covariance;
    }
}
