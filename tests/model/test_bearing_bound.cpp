#include "Angles.h"
#include "ArrayGeometry.h"
#include "BearingBound.h"
#include "Direction.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace reloki;

namespace {
Carrier channel(int number) { return *Carrier::forChannel(number); }
} // namespace

TEST(BearingBound, OrthogonalArrayAlongXMatchesTheHandComputedBound)
{
    // u = x: e_az = y, e_el = z. d Phi / d(t_az, t_el, theta) per antenna:
    // A1 (d,0,0): (0, 0, 1); A2 (0,d,0): (kd, 0, 1); A3 (0,0,d): (0, kd, 1);
    // A4 at 0: (0, 0, 1). Fisher * sigma^2 = [[k2d2, 0, kd], [0, k2d2, kd],
    // [kd, kd, 4]]; the Schur complement is k2d2 [[3/4, -1/4], [-1/4, 3/4]],
    // whose inverse is [[3/2, 1/2], [1/2, 3/2]] / k2d2.
    const ArrayGeometry geometry = *ArrayGeometry::orthogonal(channel(5));
    const double sigma = degToRad(4.0);
    const double kd = geometry.carrier().wavenumber() * geometry.baselineLengths()(3);
    const BearingBound bound = bearingBound(geometry, Eigen::Vector3d::UnitX(), sigma);
    Eigen::Matrix2d expected;
    expected << 1.5, 0.5, 0.5, 1.5;
    expected *= sigma * sigma / (kd * kd);
    EXPECT_LT((bound.tangentCovariance - expected).norm(), 1e-12 * expected.norm());
    EXPECT_LT((bound.covariance - expected).norm(), 1e-12 * expected.norm()); // cos(el) = 1
    // Principal variances 2 and 1 (times sigma^2 / k2d2).
    EXPECT_NEAR(bound.medianErrorRad,
                medianRadialError(Eigen::Vector2d(2.0, 1.0).asDiagonal() * (sigma * sigma / (kd * kd))), 1e-12);
}

TEST(BearingBound, AzimuthVarianceGrowsAsOneOverCosSquaredElevation)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    const Eigen::Vector3d u = directionFromAzEl(degToRad(40.0), degToRad(60.0));
    const BearingBound bound = bearingBound(geometry, u, 0.05);
    EXPECT_NEAR(bound.covariance(0, 0), bound.tangentCovariance(0, 0) / 0.25, 1e-9 * bound.covariance(0, 0));
    EXPECT_NEAR(bound.covariance(0, 1), bound.tangentCovariance(0, 1) / 0.5, 1e-9 * bound.covariance(0, 0));
    EXPECT_NEAR(bound.covariance(1, 1), bound.tangentCovariance(1, 1), 1e-15);
}

TEST(BearingBound, BoundScalesWithTheNoiseAndVanishesWithout)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(channel(5));
    const Eigen::Vector3d u = directionFromAzEl(0.3, -0.2);
    const BearingBound one = bearingBound(geometry, u, 0.01);
    const BearingBound two = bearingBound(geometry, u, 0.02);
    EXPECT_NEAR(two.medianErrorRad, 2.0 * one.medianErrorRad, 1e-12);
    EXPECT_LT((two.covariance - 4.0 * one.covariance).norm(), 1e-12 * two.covariance.norm());
    const BearingBound none = bearingBound(geometry, u, 0.0);
    EXPECT_EQ(none.medianErrorRad, 0.0);
    EXPECT_EQ(none.covariance.norm(), 0.0);
}

TEST(BearingBound, MedianRadialErrorOfIsotropicAndFlatGaussians)
{
    // Isotropic: |x| is Rayleigh, median sigma sqrt(2 ln 2).
    EXPECT_NEAR(medianRadialError(Eigen::Matrix2d::Identity() * 9.0), 3.0 * std::sqrt(2.0 * std::log(2.0)), 1e-12);
    // All the spread on one axis: |x| is half-normal, median 0.6744897501960817 sigma.
    Eigen::Matrix2d flat = Eigen::Matrix2d::Zero();
    flat(1, 1) = 4.0;
    EXPECT_NEAR(medianRadialError(flat), 2.0 * 0.6744897501960817, 1e-6);
    EXPECT_EQ(medianRadialError(Eigen::Matrix2d::Zero()), 0.0);
    EXPECT_NEAR(probabilityWithin(Eigen::Matrix2d::Identity() * 9.0, 3.0 * std::sqrt(2.0 * std::log(2.0))), 0.5, 1e-12);
}

TEST(BearingBound, MedianRadialErrorOfACorrelatedGaussianMatchesSampling)
{
    Eigen::Matrix2d covariance;
    covariance << 2.0, 0.7, 0.7, 0.5;
    const Eigen::LLT<Eigen::Matrix2d> factor(covariance);
    std::mt19937_64 rng(17);
    std::normal_distribution<double> normal;
    std::vector<double> radii(200000);
    for (double &radius : radii)
        radius = (factor.matrixL() * Eigen::Vector2d(normal(rng), normal(rng))).norm();
    std::nth_element(radii.begin(), radii.begin() + static_cast<std::ptrdiff_t>(radii.size() / 2), radii.end());
    const double sampled = radii[radii.size() / 2];
    EXPECT_NEAR(medianRadialError(covariance), sampled, 0.01 * sampled);
}
