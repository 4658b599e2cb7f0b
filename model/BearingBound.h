#pragma once

#include "ArrayGeometry.h"

#include <Eigen/Core>

namespace reloki {

/// The Cramer-Rao bound of a bearing (docs/accuracy.md): what no unbiased
/// estimator can beat for a given array, direction and phase noise.
struct BearingBound {
    /// Covariance of (azimuth, elevation), rad^2. The azimuth variance grows
    /// as 1 / cos^2(el) towards the poles (cos(el) is floored at 1e-9).
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    /// The same in the tangent plane (azElTangentBasis: cos(el) d_az, d_el),
    /// rad^2, finite everywhere.
    Eigen::Matrix2d tangentCovariance = Eigen::Matrix2d::Zero();
    /// The median great-circle error, radians, of an efficient unbiased
    /// estimator: the median of sqrt(cos^2(el) d_az^2 + d_el^2) for
    /// (d_az, d_el) drawn from `covariance`. Compares like for like with a
    /// measured median error.
    double medianErrorRad = 0.0;
};

/// The bound for independent Gaussian phase noise of `phaseNoiseRad` on
/// each antenna (Phi_n = k p_n . u + theta + noise), the common phase theta
/// an unknown nuisance: the Fisher information of (az, el, theta), theta
/// removed by the Schur complement, inverted.
BearingBound bearingBound(const ArrayGeometry &geometry, const Eigen::Vector3d &direction, double phaseNoiseRad);

/// The median of |x| for a 2D Gaussian x ~ N(0, covariance): a few Newton
/// steps on P(|x| <= m) = 1/2, each an integral over the angle of
/// exp(-m^2 / (2 q(t))), q(t) the variance along t (exact to rounding for a
/// smooth periodic integrand). 0 for a zero covariance.
double medianRadialError(const Eigen::Matrix2d &covariance);

/// P(|x| <= radius) for x ~ N(0, covariance), by the same integral.
double probabilityWithin(const Eigen::Matrix2d &covariance, double radius);

} // namespace reloki
