#pragma once

#include "ArrayGeometry.h"

#include <Eigen/Core>

#include <array>
#include <span>

namespace reloki {

/// One calibration reading: the phase of arrival per antenna (radians, SFD
/// removed) and the known true direction of the source (unit vector, board
/// frame).
struct CalibrationReading {
    std::array<double, kAntennaCount> phaseOfArrivalRad{};
    Eigen::Vector3d trueDirection = Eigen::Vector3d::UnitX();
};

/// Per-pair biases (radians, pair order) that minimise the wrapped squared
/// error against the ideal differences k b_no . u: the circular mean
/// bias_no = -arg(sum_m exp(i (raw_no(m) - k b_no . u_m))), wrapped to
/// (-pi, pi]. Zero for an empty set of readings.
std::array<double, kPairCount> calibrateBiases(const ArrayGeometry &geometry,
                                               std::span<const CalibrationReading> readings);

} // namespace reloki
