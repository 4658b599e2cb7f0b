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

double greatCircleAngle(const Eigen::Vector3d &a, const Eigen::Vector3d &b)
{
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

} // namespace reloki
