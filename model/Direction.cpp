#include "Direction.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace reloki {

Eigen::Vector3d directionFromAzEl(double azimuthRad, double elevationRad)
{
    const double cosEl = std::cos(elevationRad);
    return {cosEl * std::cos(azimuthRad), cosEl * std::sin(azimuthRad), std::sin(elevationRad)};
}

AzEl azElFromDirection(const Eigen::Vector3d &unit)
{
    return {std::atan2(unit.y(), unit.x()), std::asin(std::clamp(unit.z(), -1.0, 1.0))};
}

Eigen::Matrix<double, 3, 2> azElTangentBasis(const Eigen::Vector3d &unit)
{
    const double horizontal = std::hypot(unit.x(), unit.y());
    Eigen::Matrix<double, 3, 2> basis;
    if (horizontal > 1e-12) {
        const double cosAz = unit.x() / horizontal;
        const double sinAz = unit.y() / horizontal;
        basis.col(0) = Eigen::Vector3d(-sinAz, cosAz, 0.0);
        basis.col(1) = Eigen::Vector3d(-unit.z() * cosAz, -unit.z() * sinAz, horizontal);
    } else {
        basis.col(0) = Eigen::Vector3d(0.0, 1.0, 0.0);
        basis.col(1) = Eigen::Vector3d(-unit.z(), 0.0, 0.0);
    }
    return basis;
}

double greatCircleAngle(const Eigen::Vector3d &a, const Eigen::Vector3d &b)
{
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

} // namespace reloki
