#pragma once

#include "ArrayGeometry.h"

#include <Eigen/Core>

#include <array>

namespace reloki {

/// The noise-free measurement model of pdoa-math.md: for a source in
/// direction `unit`, Phi_n = k p_n . u + theta, with theta common to the
/// four modules (one shared clock). Radians, not wrapped.
std::array<double, kAntennaCount> idealPhasesOfArrival(const ArrayGeometry &geometry, const Eigen::Vector3d &unit,
                                                       double commonPhaseRad = 0.0);

} // namespace reloki
