#include "BearingBound.h"

#include "Angles.h"
#include "Direction.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <utility>

namespace reloki {

namespace {

// Nodes of the midpoint rule over a quarter turn: q(t) has period pi and
// is even, so a quarter turn holds the whole integral; 32 nodes put the
// error far below anything a median is quoted to.
constexpr int kAngleNodes = 32;

// P(|x| > m) and its derivative in m, for variances `major` >= `minor`
// along the principal axes.
struct Tail {
    double probability = 0.0;
    double slope = 0.0;
};

Tail tailBeyond(double m, double major, double minor)
{
    Tail tail;
    for (int node = 0; node < kAngleNodes; ++node) {
        const double t = (static_cast<double>(node) + 0.5) * (kPi / 2.0) / kAngleNodes;
        const double c = std::cos(t);
        const double s = std::sin(t);
        const double variance = major * c * c + minor * s * s;
        if (variance <= 0.0)
            continue; // that direction holds no spread: P(|x| > m) is 0 there
        const double e = std::exp(-m * m / (2.0 * variance));
        tail.probability += e;
        tail.slope -= m / variance * e;
    }
    tail.probability /= kAngleNodes;
    tail.slope /= kAngleNodes;
    return tail;
}

// The variances along the principal axes, larger first, negatives from
// rounding cut to zero.
std::pair<double, double> principalVariances(const Eigen::Matrix2d &covariance)
{
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(0.5 * (covariance + covariance.transpose()),
                                                                Eigen::EigenvaluesOnly);
    return {std::max(0.0, solver.eigenvalues()(1)), std::max(0.0, solver.eigenvalues()(0))};
}

} // namespace

double medianRadialError(const Eigen::Matrix2d &covariance)
{
    const auto [major, minor] = principalVariances(covariance);
    if (!(major > 0.0) || !std::isfinite(major))
        return std::isfinite(major) ? 0.0 : major;

    // The median lies between those of the isotropic Gaussians of the
    // smaller and the larger variance (sqrt(2 ln 2 variance) each).
    const double isotropic = std::sqrt(2.0 * std::log(2.0));
    double low = isotropic * std::sqrt(minor);
    double high = isotropic * std::sqrt(major);
    double m = isotropic * std::sqrt(0.5 * (major + minor));
    for (int iteration = 0; iteration < 60; ++iteration) {
        const Tail tail = tailBeyond(m, major, minor);
        const double excess = tail.probability - 0.5;
        if (excess > 0.0)
            low = m;
        else
            high = m;
        double next = tail.slope < 0.0 ? m - excess / tail.slope : 0.5 * (low + high);
        if (!(next > low && next < high))
            next = 0.5 * (low + high); // Newton left the bracket: bisect
        if (std::abs(next - m) <= 1e-13 * m)
            return next;
        m = next;
    }
    return m;
}

double probabilityWithin(const Eigen::Matrix2d &covariance, double radius)
{
    const auto [major, minor] = principalVariances(covariance);
    if (!(major > 0.0))
        return radius >= 0.0 ? 1.0 : 0.0;
    return 1.0 - tailBeyond(radius, major, minor).probability;
}

BearingBound bearingBound(const ArrayGeometry &geometry, const Eigen::Vector3d &direction, double phaseNoiseRad)
{
    BearingBound bound;
    if (!(phaseNoiseRad > 0.0))
        return bound; // no noise, no error
    const Eigen::Vector3d u = direction.normalized();
    const Eigen::Matrix<double, 3, 2> basis = azElTangentBasis(u);
    const double k = geometry.carrier().wavenumber();

    // d Phi_n / d(t_az, t_el, theta) = (k p_n . e_az, k p_n . e_el, 1).
    Eigen::Matrix<double, kAntennaCount, 3> jacobian;
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        const Eigen::Vector3d &p = geometry.positions()[n];
        jacobian.row(static_cast<Eigen::Index>(n)) << k * p.dot(basis.col(0)), k * p.dot(basis.col(1)), 1.0;
    }
    const double variance = phaseNoiseRad * phaseNoiseRad;
    const Eigen::Matrix3d fisher = jacobian.transpose() * jacobian / variance;
    const Eigen::Matrix2d bearingInformation =
        fisher.topLeftCorner<2, 2>() - fisher.topRightCorner<2, 1>() * fisher.bottomLeftCorner<1, 2>() / fisher(2, 2);

    bound.tangentCovariance = bearingInformation.inverse();
    const double cosEl = std::max(std::sqrt(std::max(0.0, 1.0 - u.z() * u.z())), 1e-9);
    const Eigen::DiagonalMatrix<double, 2> toAzEl(1.0 / cosEl, 1.0);
    bound.covariance = toAzEl * bound.tangentCovariance * toAzEl;
    bound.medianErrorRad = medianRadialError(bound.tangentCovariance);
    return bound;
}

} // namespace reloki
