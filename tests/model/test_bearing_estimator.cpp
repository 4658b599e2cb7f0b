#include "Angles.h"
#include "ArrayGeometry.h"
#include "BearingEstimator.h"
#include "Direction.h"
#include "MeasurementModel.h"
#include "ReferencePdoa.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace reloki;

namespace {

Carrier channel(int number) { return *Carrier::forChannel(number); }

// Runs `check(u)` over a dense az/el grid (2 deg steps, poles included) plus
// random directions.
template <typename Check>
void forDenseDirections(Check check)
{
    for (int elDeg = -90; elDeg <= 90; elDeg += 2) {
        for (int azDeg = -180; azDeg < 180; azDeg += 2) {
            check(directionFromAzEl(degToRad(azDeg), degToRad(elDeg)));
            if (std::abs(elDeg) == 90)
                break;
        }
    }
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal;
    for (int i = 0; i < 5000; ++i)
        check(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized());
}

// The expected mask straight from pdoa-math.md: noise-free differences are
// k b . u, used when within the threshold and the pair is not ambiguous.
std::uint8_t expectedMask(const ArrayGeometry &geometry, const Eigen::Vector3d &u, double thresholdRad)
{
    std::uint8_t mask = 0;
    const double k = geometry.carrier().wavenumber();
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const double dPhi = wrapAngle(k * geometry.baselines().row(static_cast<Eigen::Index>(pair)).dot(u));
        if (!geometry.isAmbiguous(pair) && std::abs(dPhi) <= thresholdRad)
            mask |= static_cast<std::uint8_t>(1u << pair);
    }
    return mask;
}

void expectNoiseFreeRoundTrip(const ArrayGeometry &geometry, bool everyDirectionHasABearing)
{
    const BearingEstimator estimator(geometry, EstimatorConfig{});
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> commonPhase(-50.0, 50.0);
    int withBearing = 0;
    int total = 0;
    double worstDeg = 0.0;
    forDenseDirections([&](const Eigen::Vector3d &u) {
        ++total;
        const BearingEstimate estimate = estimator.estimate(idealPhasesOfArrival(geometry, u, commonPhase(rng)));
        ASSERT_EQ(estimate.mask, expectedMask(geometry, u, kDefaultThresholdRad)) << u.transpose();
        if (!estimate.hasBearing()) {
            EXPECT_FALSE(everyDirectionHasABearing) << "no bearing at " << u.transpose();
            EXPECT_EQ(estimate.direction, Eigen::Vector3d::Zero());
            return;
        }
        ++withBearing;
        worstDeg = std::max(worstDeg, radToDeg(greatCircleAngle(estimate.direction, u)));
        for (const PairRow &row : estimate.rows) {
            if (row.state == RowState::Used) {
                EXPECT_LT(std::abs(row.residual), 1e-9);
            }
        }
    });
    EXPECT_LT(worstDeg, 1e-6);
    EXPECT_GT(withBearing, total * 8 / 10);
}

} // namespace

TEST(BearingEstimator, NoiseFreeRoundTripRta) { expectNoiseFreeRoundTrip(*ArrayGeometry::rta(channel(5)), true); }

TEST(BearingEstimator, NoiseFreeRoundTripOrthogonal)
{
    expectNoiseFreeRoundTrip(*ArrayGeometry::orthogonal(channel(5)), false);
}

TEST(BearingEstimator, NoiseFreeRoundTripOtherChannelsAndSpacings)
{
    expectNoiseFreeRoundTrip(*ArrayGeometry::rta(channel(9)), true);
    expectNoiseFreeRoundTrip(*ArrayGeometry::rta(channel(5), 0.6), true);
    expectNoiseFreeRoundTrip(*ArrayGeometry::orthogonal(channel(9), 0.8), false);
}

TEST(BearingEstimator, NoiseFreeRoundTripCustomArray)
{
    // An irregular array with every pair shorter than lambda / 2.
    const ArrayGeometry::Positions positions{
        {{0.011, 0.0, -0.002}, {-0.004, 0.009, 0.0}, {-0.006, -0.008, 0.001}, {0.001, 0.0, 0.012}}};
    const Result<ArrayGeometry> geometry = ArrayGeometry::fromPositions(positions, channel(5));
    ASSERT_TRUE(geometry) << geometry.error();
    expectNoiseFreeRoundTrip(*geometry, false);
}

TEST(BearingEstimator, OrthogonalLosesTheBearingNearItsArms)
{
    const ArrayGeometry geometry = *ArrayGeometry::orthogonal(channel(5));
    const BearingEstimate estimate =
        BearingEstimator(geometry, {}).estimate(idealPhasesOfArrival(geometry, Eigen::Vector3d::UnitZ()));
    EXPECT_EQ(estimate.status, BearingStatus::TooFewRows);
    EXPECT_EQ(estimate.maskString(), "000110");
    EXPECT_EQ(estimate.rows[0].state, RowState::MaskedAmbiguous);
    EXPECT_EQ(estimate.rows[5].state, RowState::MaskedThreshold);
}

TEST(BearingEstimator, MaskAtTheThresholdBoundary)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    EstimatorConfig config;
    config.thresholdRad = degToRad(150.0);
    const BearingEstimator estimator(geometry, config);

    // Pair (2,1) exactly at the threshold is used, a hair above is masked.
    const auto phases = [](double dPhi21) { return std::array<double, 4>{0.0, dPhi21, 0.3, 0.2}; };
    BearingEstimate at = estimator.estimate(phases(degToRad(150.0)));
    EXPECT_EQ(at.rows[0].state, RowState::Used);
    EXPECT_EQ(at.maskString()[0], '1');
    BearingEstimate above = estimator.estimate(phases(degToRad(150.0) + 1e-9));
    EXPECT_EQ(above.rows[0].state, RowState::MaskedThreshold);
    EXPECT_EQ(above.maskString()[0], '0');
    BearingEstimate below = estimator.estimate(phases(-degToRad(150.0)));
    EXPECT_EQ(below.rows[0].state, RowState::Used);
    BearingEstimate belowAbove = estimator.estimate(phases(-degToRad(150.0) - 1e-9));
    EXPECT_EQ(belowAbove.rows[0].state, RowState::MaskedThreshold);
}

TEST(BearingEstimator, ThresholdAppliesToTheWrappedBiasedDifference)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    EstimatorConfig config;
    config.biasRad[0] = degToRad(20.0);
    const BearingEstimator estimator(geometry, config);
    // Raw 350 deg wraps to -10, plus the bias is +10: well inside.
    const BearingEstimate estimate = estimator.estimate({0.0, degToRad(350.0), 0.0, 0.0});
    EXPECT_NEAR(radToDeg(estimate.rows[0].phaseDifferenceRad), 10.0, 1e-9);
    EXPECT_EQ(estimate.rows[0].state, RowState::Used);
}

TEST(BearingEstimator, BiasesAreAddedBeforeWrapping)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    const Eigen::Vector3d u = directionFromAzEl(degToRad(37.0), degToRad(21.0));
    // Offsets on per-antenna phases show up as pair offsets; the biases that
    // undo them make the estimate exact again.
    std::array<double, 4> phases = idealPhasesOfArrival(geometry, u, 1.0);
    const std::array<double, 4> antennaOffsets{0.1, -0.4, 0.7, 0.2};
    EstimatorConfig config;
    for (std::size_t n = 0; n < 4; ++n)
        phases[n] += antennaOffsets[n];
    for (std::size_t pair = 0; pair < 6; ++pair)
        config.biasRad[pair] = -(antennaOffsets[kAntennaPairs[pair].n] - antennaOffsets[kAntennaPairs[pair].o]);
    const BearingEstimate estimate = BearingEstimator(geometry, config).estimate(phases);
    ASSERT_TRUE(estimate.hasBearing());
    EXPECT_LT(radToDeg(greatCircleAngle(estimate.direction, u)), 1e-6);
    const BearingEstimate uncorrected = BearingEstimator(geometry, {}).estimate(phases);
    EXPECT_GT(radToDeg(greatCircleAngle(uncorrected.direction, u)), 1.0);
}

TEST(BearingEstimator, CoplanarUsedRowsAreRankDeficient)
{
    // A4 far out of phase masks rows 4..6; rows 1..3 lie in the base plane.
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    const BearingEstimate estimate = BearingEstimator(geometry, {}).estimate({0.0, 0.1, -0.1, degToRad(178.0)});
    EXPECT_EQ(estimate.status, BearingStatus::RankDeficient);
    EXPECT_EQ(estimate.maskString(), "111000");
    EXPECT_FALSE(estimate.hasBearing());
    EXPECT_TRUE(estimate.direction.allFinite());
}

TEST(BearingEstimator, ZeroSolutionHasNoBearing)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    const BearingEstimate estimate = BearingEstimator(geometry, {}).estimate({0.4, 0.4, 0.4, 0.4});
    EXPECT_EQ(estimate.status, BearingStatus::RankDeficient);
    EXPECT_EQ(estimate.maskString(), "111111");
}

TEST(BearingEstimator, TooFewRowsWhenTheThresholdMasksMost)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    EstimatorConfig config;
    config.thresholdRad = degToRad(5.0);
    const BearingEstimate estimate = BearingEstimator(geometry, config).estimate({0.0, 1.0, 2.0, 2.5});
    EXPECT_EQ(estimate.status, BearingStatus::TooFewRows);
    EXPECT_EQ(relativePosition(3.0, estimate), Eigen::Vector3d::Zero());
}

TEST(BearingEstimator, NonFinitePhasesAreBadInputAndLeakNoNaN)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    const BearingEstimator estimator(geometry, {});
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        for (std::size_t n = 0; n < 4; ++n) {
            std::array<double, 4> phases{0.1, 0.2, 0.3, 0.4};
            phases[n] = bad;
            const BearingEstimate estimate = estimator.estimate(phases);
            EXPECT_EQ(estimate.status, BearingStatus::BadInput);
            EXPECT_EQ(bearingStatusName(estimate.status), "bad_input");
            EXPECT_TRUE(estimate.direction.allFinite());
            for (const PairRow &row : estimate.rows)
                EXPECT_TRUE(std::isfinite(row.phaseDifferenceRad) && std::isfinite(row.sinIncidence));
        }
    }
}

TEST(BearingEstimator, PaperIncidenceModel)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    EstimatorConfig config;
    config.incidence = IncidenceModel::Paper;
    const BearingEstimate estimate = BearingEstimator(geometry, config).estimate({0.0, kPi / 2.0, 0.0, 0.0});
    // alpha = asin(dPhi / pi) / 0.95 with dPhi = 90 deg.
    EXPECT_NEAR(estimate.rows[0].sinIncidence, std::sin(std::asin(0.5) / 0.95), 1e-15);
    // The exact model divides by k d instead.
    const BearingEstimate exact = BearingEstimator(geometry, {}).estimate({0.0, kPi / 2.0, 0.0, 0.0});
    EXPECT_NEAR(exact.rows[0].sinIncidence, 0.5 / 0.95, 1e-12);
}

TEST(BearingEstimator, MatchesTheIndependentReferenceOnArbitraryPhases)
{
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> phaseDeg(-720.0, 720.0);
    for (IncidenceModel model : {IncidenceModel::Exact, IncidenceModel::Paper}) {
        const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
        EstimatorConfig config;
        config.incidence = model;
        config.thresholdRad = degToRad(160.0);
        reference::Config expectedConfig;
        expectedConfig.positions = reference::rta(0.95 * reference::wavelength(5) / 2.0);
        expectedConfig.paper = model == IncidenceModel::Paper;
        expectedConfig.thresholdDeg = 160.0;
        expectedConfig.biasDeg = {5.0, -12.0, 3.0, 17.0, -6.0, 0.0};
        for (std::size_t pair = 0; pair < kPairCount; ++pair)
            config.biasRad[pair] = degToRad(expectedConfig.biasDeg[pair]);
        const BearingEstimator estimator(geometry, config);
        int compared = 0;
        for (int trial = 0; trial < 4000; ++trial) {
            const std::array<double, 4> phiDeg{phaseDeg(rng), phaseDeg(rng), phaseDeg(rng), phaseDeg(rng)};
            const reference::Estimate expected = reference::estimate(expectedConfig, phiDeg);
            const BearingEstimate estimate = estimator.estimate(
                {degToRad(phiDeg[0]), degToRad(phiDeg[1]), degToRad(phiDeg[2]), degToRad(phiDeg[3])});
            ASSERT_EQ(estimate.maskString(), expected.mask);
            ASSERT_EQ(bearingStatusName(estimate.status), expected.status);
            if (estimate.hasBearing()) {
                EXPECT_LT((estimate.direction - expected.u).norm(), 1e-9);
                ++compared;
            }
        }
        EXPECT_GT(compared, 1000);
    }
}

TEST(Direction, AzimuthElevationConventions)
{
    EXPECT_LT((directionFromAzEl(0.0, 0.0) - Eigen::Vector3d::UnitX()).norm(), 1e-15);
    EXPECT_LT((directionFromAzEl(kPi / 2.0, 0.0) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
    EXPECT_LT((directionFromAzEl(0.3, kPi / 2.0) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
    const AzEl azEl = azElFromDirection(directionFromAzEl(degToRad(-135.0), degToRad(-40.0)));
    EXPECT_NEAR(radToDeg(azEl.azimuth), -135.0, 1e-12);
    EXPECT_NEAR(radToDeg(azEl.elevation), -40.0, 1e-12);
    EXPECT_NEAR(greatCircleAngle(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()), kPi / 2.0, 1e-15);
}

TEST(RelativePosition, IsRangeTimesBearing)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    const Eigen::Vector3d u = directionFromAzEl(1.0, 0.4);
    const BearingEstimate estimate = BearingEstimator(geometry, {}).estimate(idealPhasesOfArrival(geometry, u));
    EXPECT_LT((relativePosition(4.5, estimate) - 4.5 * u).norm(), 1e-9);
}

TEST(PhaseOfArrival, IsTheIqAngleMinusTheSfdAngle)
{
    EXPECT_NEAR(phaseOfArrival(0.0, 1.0, 0.0), kPi / 2.0, 1e-15);
    EXPECT_NEAR(phaseOfArrival(-1.0, 0.0, 0.5), kPi - 0.5, 1e-15);
    EXPECT_NEAR(phaseOfArrival(3.0, -3.0, -0.25), -kPi / 4.0 + 0.25, 1e-15);
}
