// The per-neighbour constant-velocity Kalman filter on known trajectories,
// its measurement covariance, its gating and its bad input; and the
// board's low-pass filter it is compared with. This executable also counts
// every operator new, to check that an update allocates nothing.
#include "Angles.h"
#include "BearingLowpass.h"
#include "Direction.h"
#include "NeighbourTracker.h"

#include "AllocationCounter.h"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace reloki;

namespace {

constexpr double kRangeSigmaM = 0.1;
constexpr double kBearingSigmaRad = degToRad(6.0);
/// About the paper scenario's RPP period per neighbour, two agents sharing the air.
constexpr std::int64_t kPeriodUs = 100'000;

/// A measurement of `truth` the way the board makes one: range noise along
/// the line of sight, bearing noise across it; and its covariance.
struct Measurement {
    Eigen::Vector3d position;
    Eigen::Matrix3d covariance;
};

class Sensor {
public:
    explicit Sensor(unsigned seed, double noiseScale = 1.0) : m_rng(seed), m_scale(noiseScale) {}

    Measurement measure(const Eigen::Vector3d &truth)
    {
        const double range = truth.norm();
        const Eigen::Vector3d u = truth / range;
        const Eigen::Matrix3d covariance =
            positionCovariance(range, kRangeSigmaM, u, Eigen::Matrix2d::Zero(), kBearingSigmaRad);
        // Draw from N(0, covariance) through its Cholesky factor.
        const Eigen::Matrix3d l = covariance.llt().matrixL();
        const Eigen::Vector3d z(m_normal(m_rng), m_normal(m_rng), m_normal(m_rng));
        return {truth + m_scale * (l * z), covariance};
    }

private:
    std::mt19937 m_rng;
    std::normal_distribution<double> m_normal{0.0, 1.0};
    double m_scale;
};

double seconds(std::int64_t us) { return static_cast<double>(us) * 1e-6; }

Eigen::Vector3d paperCircle(double t)
{
    const double angle = 2.0 * kPi * t / 20.0;
    return {2.5 + 1.5 * std::cos(angle), 0.8 + 1.5 * std::sin(angle), 0.5};
}

double rms(const std::vector<double> &squares)
{
    double sum = 0.0;
    for (double s : squares)
        sum += s;
    return std::sqrt(sum / static_cast<double>(squares.size()));
}

} // namespace

TEST(PositionCovariance, FallbackIsRangeAlongAndBearingAcross)
{
    const Eigen::Matrix3d c = positionCovariance(2.0, 0.1, Eigen::Vector3d::UnitX(), Eigen::Matrix2d::Zero(), 0.05);
    EXPECT_NEAR(c(0, 0), 0.01, 1e-15);
    EXPECT_NEAR(c(1, 1), 0.01, 1e-15); // (2 m * 0.05 rad)^2
    EXPECT_NEAR(c(2, 2), 0.01, 1e-15);
    EXPECT_NEAR((c - Eigen::Matrix3d(c.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.0, 1e-15);

    // Straight up, where azimuth means nothing, the fallback stays defined.
    const Eigen::Matrix3d up = positionCovariance(3.0, 0.2, Eigen::Vector3d::UnitZ(), Eigen::Matrix2d::Zero(), 0.1);
    EXPECT_TRUE(up.allFinite());
    EXPECT_NEAR(up(2, 2), 0.04, 1e-15);
    EXPECT_NEAR(up(0, 0), 0.09, 1e-15);
}

TEST(PositionCovariance, BearingCovarianceGoesThroughTheJacobian)
{
    // At az = 0, el = 0 the azimuth turns toward +y and the elevation toward +z.
    Eigen::Matrix2d azEl;
    azEl << 0.01, 0.0, 0.0, 0.0004;
    const Eigen::Matrix3d c = positionCovariance(2.0, 0.1, Eigen::Vector3d::UnitX(), azEl, 0.0);
    EXPECT_NEAR(c(0, 0), 0.01, 1e-15);
    EXPECT_NEAR(c(1, 1), 4.0 * 0.01, 1e-15);
    EXPECT_NEAR(c(2, 2), 4.0 * 0.0004, 1e-15);

    // Anywhere else: the same as a numerical Jacobian of r u(az, el).
    const double range = 3.0;
    const double az = degToRad(130.0);
    const double el = degToRad(-35.0);
    Eigen::Matrix2d cov;
    cov << 0.003, 0.001, 0.001, 0.002;
    constexpr double h = 1e-6;
    Eigen::Matrix<double, 3, 2> numeric;
    numeric.col(0) = range * (directionFromAzEl(az + h, el) - directionFromAzEl(az - h, el)) / (2.0 * h);
    numeric.col(1) = range * (directionFromAzEl(az, el + h) - directionFromAzEl(az, el - h)) / (2.0 * h);
    const Eigen::Vector3d u = directionFromAzEl(az, el);
    const Eigen::Matrix3d expected = 0.04 * u * u.transpose() + numeric * cov * numeric.transpose();
    EXPECT_LT((positionCovariance(range, 0.2, u, cov, 0.0) - expected).cwiseAbs().maxCoeff(), 1e-8);

    // The isotropic bearing error comes on top, across u only: an
    // estimator's covariance holds its assumed phase noise, not the board's
    // distortion.
    const double sigma = degToRad(4.0);
    const Eigen::Matrix3d across = range * range * sigma * sigma * (Eigen::Matrix3d::Identity() - u * u.transpose());
    EXPECT_LT((positionCovariance(range, 0.2, u, cov, sigma) - expected - across).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT((positionCovariance(range, 0.2, u, cov) - expected - across).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(ChiSquare3, QuantilesMatchTheTables)
{
    EXPECT_NEAR(chiSquare3Quantile(0.95), 7.8147, 1e-4);
    EXPECT_NEAR(chiSquare3Quantile(0.99), 11.3449, 1e-4);
    EXPECT_NEAR(chiSquare3Quantile(0.999), 16.2662, 1e-4);
    EXPECT_TRUE(std::isnan(chiSquare3Quantile(1.0)));
    EXPECT_TRUE(std::isnan(chiSquare3Quantile(0.0)));
}

TEST(TrackerConfig, ProblemsNameTheField)
{
    EXPECT_FALSE(TrackerConfig{}.problem());
    TrackerConfig config;
    config.accelerationPsd = 0.0;
    ASSERT_TRUE(config.problem());
    EXPECT_NE(config.problem()->find("accelerationPsd"), std::string::npos);
    config = {};
    config.gateProbability = 1.0;
    EXPECT_NE(config.problem()->find("gateProbability"), std::string::npos);
    config = {};
    config.maxGapS = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(config.problem()->find("maxGapS"), std::string::npos);
}

TEST(NeighbourTracker, StaticPointConvergesAndCovarianceShrinks)
{
    const Eigen::Vector3d truth(2.0, 1.0, 0.5);
    Sensor sensor(11);
    NeighbourTracker tracker;
    double traceAfterFirst = 0.0;
    double previousTrace = std::numeric_limits<double>::infinity();
    TrackUpdate last;
    for (int i = 0; i < 300; ++i) {
        const Measurement m = sensor.measure(truth);
        last = tracker.update(i * kPeriodUs, m.position, m.covariance);
        ASSERT_NE(last.outcome, TrackOutcome::Rejected);
        const double trace = last.state.positionCovariance.trace();
        if (i == 0) {
            EXPECT_EQ(last.outcome, TrackOutcome::Started);
            traceAfterFirst = trace;
        }
        if (i < 20) { // shrinks from the start until the process noise balances it
            EXPECT_LT(trace, previousTrace) << "update " << i;
        }
        previousTrace = trace;
    }
    EXPECT_LT(last.state.positionCovariance.trace(), traceAfterFirst / 3.0);
    const double sigma = std::sqrt(last.state.positionCovariance.trace());
    EXPECT_LT((last.state.position - truth).norm(), 4.0 * sigma);
    EXPECT_LT(last.state.velocity.norm(), 0.15);
    EXPECT_EQ(tracker.counters().updates + tracker.counters().gated, 299u);
}

TEST(NeighbourTracker, ConstantVelocityLineHasNoLagInSteadyState)
{
    const Eigen::Vector3d start(1.0, -2.0, 0.3);
    const Eigen::Vector3d velocity(0.5, 0.3, -0.05);
    auto truthAt = [&](std::int64_t us) -> Eigen::Vector3d { return start + seconds(us) * velocity; };

    // Noise-free measurements: the filter ends exactly on the line.
    {
        Sensor exact(1, 0.0);
        NeighbourTracker tracker;
        TrackUpdate last;
        for (int i = 0; i < 400; ++i) {
            const Measurement m = exact.measure(truthAt(i * kPeriodUs));
            last = tracker.update(i * kPeriodUs, m.position, m.covariance);
        }
        EXPECT_LT((last.state.position - truthAt(399 * kPeriodUs)).norm(), 1e-3);
        EXPECT_LT((last.state.velocity - velocity).norm(), 1e-3);
    }

    // With noise: no error along the direction of travel on average, and the
    // velocity estimated.
    Sensor sensor(7);
    NeighbourTracker tracker;
    double alongSum = 0.0;
    Eigen::Vector3d velocitySum = Eigen::Vector3d::Zero();
    int counted = 0;
    for (int i = 0; i < 1500; ++i) {
        const std::int64_t t = i * kPeriodUs;
        const Measurement m = sensor.measure(truthAt(t));
        const TrackUpdate update = tracker.update(t, m.position, m.covariance);
        if (i >= 300) {
            alongSum += (update.state.position - truthAt(t)).dot(velocity.normalized());
            velocitySum += update.state.velocity;
            ++counted;
        }
    }
    EXPECT_LT(std::abs(alongSum / counted), 0.03);
    EXPECT_LT((velocitySum / counted - velocity).norm(), 0.03);
}

TEST(NeighbourTracker, PaperCircleIsFollowedWithBoundedLagAndLessError)
{
    Sensor sensor(3);
    NeighbourTracker tracker;
    std::vector<std::int64_t> times;
    std::vector<Eigen::Vector3d> filtered;
    std::vector<double> rawSquares;
    std::vector<double> filteredSquares;
    for (int i = 0; i < 1300; ++i) { // two laps
        const std::int64_t t = i * kPeriodUs;
        const Eigen::Vector3d truth = paperCircle(seconds(t));
        const Measurement m = sensor.measure(truth);
        const TrackUpdate update = tracker.update(t, m.position, m.covariance);
        ASSERT_TRUE(update.state.position.allFinite());
        if (i < 50)
            continue; // the start, before the velocity is known
        times.push_back(t);
        filtered.push_back(update.state.position);
        rawSquares.push_back((m.position - truth).squaredNorm());
        filteredSquares.push_back((update.state.position - truth).squaredNorm());
    }
    EXPECT_LT(rms(filteredSquares), 0.6 * rms(rawSquares));

    // The shift of the truth that fits the track best: within one period.
    double bestLagS = 0.0;
    double bestRms = std::numeric_limits<double>::infinity();
    for (double lagS = 0.0; lagS <= 1.0; lagS += 0.001) {
        std::vector<double> squares;
        squares.reserve(times.size());
        for (std::size_t i = 0; i < times.size(); ++i)
            squares.push_back((filtered[i] - paperCircle(seconds(times[i]) - lagS)).squaredNorm());
        if (const double r = rms(squares); r < bestRms) {
            bestRms = r;
            bestLagS = lagS;
        }
    }
    EXPECT_LE(bestLagS, seconds(kPeriodUs));
}

TEST(NeighbourTracker, OutlierBurstIsGatedAndCountedWithoutPullingTheTrack)
{
    const Eigen::Vector3d start(2.0, 0.0, 0.0);
    const Eigen::Vector3d velocity(0.0, 0.4, 0.0);
    auto truthAt = [&](std::int64_t us) -> Eigen::Vector3d { return start + seconds(us) * velocity; };
    Sensor sensor(5);
    NeighbourTracker tracker;
    int i = 0;
    for (; i < 200; ++i) {
        const Measurement m = sensor.measure(truthAt(i * kPeriodUs));
        tracker.update(i * kPeriodUs, m.position, m.covariance);
    }
    const std::uint64_t gatedBefore = tracker.counters().gated;

    // Four late-path ranges (1.2 m long), as a TWR outlier burst looks.
    for (int k = 0; k < 4; ++k, ++i) {
        const Eigen::Vector3d truth = truthAt(i * kPeriodUs);
        Measurement m = sensor.measure(truth);
        m.position += 1.2 * truth.normalized();
        const TrackUpdate update = tracker.update(i * kPeriodUs, m.position, m.covariance);
        EXPECT_EQ(update.outcome, TrackOutcome::Gated) << "outlier " << k;
        EXPECT_TRUE(update.gated());
        EXPECT_GT(update.mahalanobisSquared, tracker.gateThreshold());
        // Not pulled outward (a used 1.2 m outlier would move it by tenths of a metre).
        EXPECT_LT((update.state.position - truth).dot(truth.normalized()), 0.15) << "outlier " << k;
        EXPECT_LT((update.state.position - truth).norm(), 0.3) << "outlier " << k;
    }
    EXPECT_EQ(tracker.counters().gated - gatedBefore, 4u);
    EXPECT_EQ(tracker.counters().restarts, 0u);

    // Back to good measurements: used again at once.
    const Measurement m = sensor.measure(truthAt(i * kPeriodUs));
    const TrackUpdate update = tracker.update(i * kPeriodUs, m.position, m.covariance);
    EXPECT_EQ(update.outcome, TrackOutcome::Updated);
    EXPECT_LT((update.state.position - truthAt(i * kPeriodUs)).norm(), 0.3);
}

TEST(NeighbourTracker, RunOfRejectionsRestartsAWrongLock)
{
    // The track locked onto a wrong place; the neighbour is really 3 m away.
    const Eigen::Vector3d wrong(1.0, 1.0, 0.0);
    const Eigen::Vector3d real(-2.0, 1.5, 0.5);
    Sensor sensor(9);
    TrackerConfig config;
    config.reinitialiseAfterRejections = 5;
    NeighbourTracker tracker(config);
    int i = 0;
    for (; i < 100; ++i) {
        const Measurement m = sensor.measure(wrong);
        tracker.update(i * kPeriodUs, m.position, m.covariance);
    }
    for (int k = 1; k <= 5; ++k, ++i) {
        const Measurement m = sensor.measure(real);
        const TrackUpdate update = tracker.update(i * kPeriodUs, m.position, m.covariance);
        EXPECT_EQ(update.outcome, k < 5 ? TrackOutcome::Gated : TrackOutcome::Restarted) << "measurement " << k;
    }
    EXPECT_EQ(tracker.counters().restarts, 1u);
    for (int k = 0; k < 30; ++k, ++i) {
        const Measurement m = sensor.measure(real);
        EXPECT_EQ(tracker.update(i * kPeriodUs, m.position, m.covariance).outcome, TrackOutcome::Updated);
    }
    EXPECT_LT((tracker.predict(i * kPeriodUs)->position - real).norm(), 0.3);
}

TEST(NeighbourTracker, ShortGapGrowsTheCovarianceLongGapStartsAfresh)
{
    const Eigen::Vector3d truth(3.0, 0.0, 1.0);
    Sensor sensor(13);
    NeighbourTracker tracker;
    std::int64_t t = 0;
    for (int i = 0; i < 100; ++i, t += kPeriodUs) {
        const Measurement m = sensor.measure(truth);
        tracker.update(t, m.position, m.covariance);
    }
    const std::int64_t last = t - kPeriodUs;
    // Within maxGapS the prediction's covariance grows with the gap (by at
    // least q dt^3 / 3 per axis).
    const double trace0 = tracker.predict(last)->positionCovariance.trace();
    const double gapS = 2.0;
    const std::int64_t after = last + static_cast<std::int64_t>(gapS * 1e6);
    const TrackState predicted = *tracker.predict(after);
    EXPECT_GT(predicted.positionCovariance.trace(),
              trace0 + 3.0 * tracker.config().accelerationPsd * gapS * gapS * gapS / 3.0);
    EXPECT_GT(tracker.predict(last + 500'000)->positionCovariance.trace(), trace0);
    EXPECT_LT(tracker.predict(last + 500'000)->positionCovariance.trace(), predicted.positionCovariance.trace());
    Measurement m = sensor.measure(truth);
    EXPECT_EQ(tracker.update(after, m.position, m.covariance).outcome, TrackOutcome::Updated);

    // Longer than maxGapS: the track starts again at the measurement.
    const std::int64_t much = after + static_cast<std::int64_t>((tracker.config().maxGapS + 0.5) * 1e6);
    m = sensor.measure(truth);
    const TrackUpdate restarted = tracker.update(much, m.position, m.covariance);
    EXPECT_EQ(restarted.outcome, TrackOutcome::Started);
    EXPECT_EQ(restarted.state.position, m.position);
    EXPECT_EQ(restarted.state.velocity, Eigen::Vector3d::Zero());
    EXPECT_EQ(tracker.counters().gapStarts, 1u);
}

TEST(NeighbourTracker, BadInputIsRejectedWithAReasonAndChangesNothing)
{
    NeighbourTracker tracker;
    const Eigen::Matrix3d good = 0.01 * Eigen::Matrix3d::Identity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();

    // Before any track: rejected, and still no track.
    TrackUpdate u = tracker.update(0, Eigen::Vector3d(nan, 0.0, 0.0), good);
    EXPECT_EQ(u.outcome, TrackOutcome::Rejected);
    EXPECT_EQ(u.reason, TrackReject::NonFiniteMeasurement);
    EXPECT_FALSE(tracker.hasTrack());
    EXPECT_FALSE(tracker.predict(0));

    ASSERT_EQ(tracker.update(1'000'000, Eigen::Vector3d(1.0, 2.0, 0.0), good).outcome, TrackOutcome::Started);
    ASSERT_EQ(tracker.update(1'100'000, Eigen::Vector3d(1.0, 2.0, 0.0), good).outcome, TrackOutcome::Updated);
    const TrackState before = *tracker.predict(1'100'000);

    struct Case {
        const char *what;
        std::int64_t timeUs;
        Eigen::Vector3d position;
        Eigen::Matrix3d covariance;
        TrackReject reason;
    };
    Eigen::Matrix3d asymmetric = good;
    asymmetric(0, 1) = 0.005;
    Eigen::Matrix3d indefinite = good;
    indefinite(2, 2) = -0.01;
    Eigen::Matrix3d withNan = good;
    withNan(1, 1) = nan;
    const Case cases[] = {
        {"NaN coordinate", 1'200'000, Eigen::Vector3d(1.0, nan, 0.0), good, TrackReject::NonFiniteMeasurement},
        {"infinite coordinate", 1'200'000, Eigen::Vector3d(inf, 2.0, 0.0), good, TrackReject::NonFiniteMeasurement},
        {"NaN covariance", 1'200'000, Eigen::Vector3d(1.0, 2.0, 0.0), withNan, TrackReject::BadCovariance},
        {"zero covariance", 1'200'000, Eigen::Vector3d(1.0, 2.0, 0.0), Eigen::Matrix3d::Zero(),
         TrackReject::BadCovariance},
        {"asymmetric covariance", 1'200'000, Eigen::Vector3d(1.0, 2.0, 0.0), asymmetric, TrackReject::BadCovariance},
        {"indefinite covariance", 1'200'000, Eigen::Vector3d(1.0, 2.0, 0.0), indefinite, TrackReject::BadCovariance},
        {"time went back", 1'050'000, Eigen::Vector3d(1.0, 2.0, 0.0), good, TrackReject::TimeWentBack},
    };
    for (const Case &c : cases) {
        const TrackUpdate rejected = tracker.update(c.timeUs, c.position, c.covariance);
        EXPECT_EQ(rejected.outcome, TrackOutcome::Rejected) << c.what;
        EXPECT_EQ(rejected.reason, c.reason) << c.what;
        EXPECT_FALSE(trackRejectName(rejected.reason).empty());
        EXPECT_EQ(rejected.state.position, before.position) << c.what;
        EXPECT_EQ(rejected.state.timeUs, before.timeUs) << c.what;
        EXPECT_TRUE(rejected.state.positionCovariance.allFinite()) << c.what;
    }
    EXPECT_EQ(tracker.counters().rejected, 1u + std::size(cases));

    // Same time again is fine (two RPPs stamped alike); the track goes on.
    const TrackUpdate same = tracker.update(1'100'000, Eigen::Vector3d(1.0, 2.0, 0.0), good);
    EXPECT_EQ(same.outcome, TrackOutcome::Updated);
    EXPECT_TRUE(same.state.position.allFinite());
    EXPECT_TRUE(same.state.velocity.allFinite());

    // reset() forgets the track (a rebooted board's time starts again).
    tracker.reset();
    EXPECT_FALSE(tracker.hasTrack());
    EXPECT_EQ(tracker.update(0, Eigen::Vector3d(1.0, 2.0, 0.0), good).outcome, TrackOutcome::Started);
}

TEST(NeighbourTracker, UpdateAllocatesNothing)
{
    Sensor sensor(17);
    NeighbourTracker tracker;
    std::vector<Measurement> measurements;
    for (int i = 0; i < 200; ++i)
        measurements.push_back(sensor.measure(paperCircle(0.1 * i)));
    measurements[150].position.x() += 5.0; // a gated one too
    const long before = reloki::test::allocationCount();
    for (std::size_t i = 0; i < measurements.size(); ++i)
        tracker.update(static_cast<std::int64_t>(i) * kPeriodUs, measurements[i].position, measurements[i].covariance);
    const std::optional<TrackState> predicted = tracker.predict(300 * kPeriodUs);
    EXPECT_EQ(reloki::test::allocationCount() - before, 0);
    EXPECT_TRUE(predicted);
    EXPECT_GE(tracker.counters().gated, 1u);
}

TEST(BearingLowpass, MixesWithAlphaAndNormalises)
{
    BearingLowpass lowpass;
    EXPECT_FALSE(lowpass.hasDirection());
    EXPECT_EQ(lowpass.update(Eigen::Vector3d::UnitX(), 0.5), Eigen::Vector3d::UnitX()); // the first is taken as it is
    const Eigen::Vector3d mixed = lowpass.update(Eigen::Vector3d::UnitY(), 0.5);
    EXPECT_NEAR(mixed.norm(), 1.0, 1e-15);
    EXPECT_NEAR(mixed.x(), std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(mixed.y(), std::sqrt(0.5), 1e-15);

    // Alpha 1 is no filtering.
    EXPECT_EQ(lowpass.update(Eigen::Vector3d::UnitZ(), 1.0), Eigen::Vector3d::UnitZ());
    // Opposite directions half and half cancel: the old one stays.
    EXPECT_EQ(lowpass.update(-Eigen::Vector3d::UnitZ(), 0.5), Eigen::Vector3d::UnitZ());

    lowpass.reset();
    EXPECT_FALSE(lowpass.hasDirection());
    EXPECT_EQ(lowpass.update(Eigen::Vector3d::UnitY(), 0.1), Eigen::Vector3d::UnitY());
}
