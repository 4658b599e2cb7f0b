#pragma once

#include <Eigen/Core>

namespace reloki {

/// Azimuth and elevation in radians: az = atan2(u_y, u_x), el = asin(u_z).
struct AzEl {
    double azimuth = 0.0;
    double elevation = 0.0;
};

/// Unit vector of (az, el): (cos el cos az, cos el sin az, sin el).
Eigen::Vector3d directionFromAzEl(double azimuthRad, double elevationRad);

/// Azimuth and elevation of a unit vector (elevation clamped against
/// rounding just outside [-1, 1]).
AzEl azElFromDirection(const Eigen::Vector3d &unit);

/// An orthonormal basis of the tangent plane at a unit vector: columns the
/// directions of growing azimuth and growing elevation (at a pole, those of
/// azimuth 0). A small step (t_az, t_el) in it moves azimuth by
/// t_az / cos(el) and elevation by t_el.
Eigen::Matrix<double, 3, 2> azElTangentBasis(const Eigen::Vector3d &unit);

/// Great-circle angle between two unit vectors, radians, accurate also for
/// tiny angles (atan2 of cross and dot rather than acos).
double greatCircleAngle(const Eigen::Vector3d &a, const Eigen::Vector3d &b);

} // namespace reloki
