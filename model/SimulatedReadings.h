#pragma once

// Readings of known truth for measuring the estimators and the covariance
// map: the same draws for a seed on every platform, so figures in docs/
// can be reproduced anywhere.

#include "ArrayGeometry.h"
#include "CovarianceMap.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

namespace reloki {

/// Uniform and normal draws spelled out rather than taken from <random>'s
/// distributions, whose algorithms the standard leaves to each library.
class PortableRandom {
public:
    explicit PortableRandom(std::uint64_t seed) : m_engine(seed) {}

    /// [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(m_engine() >> 11) * 0x1.0p-53; }
    double uniform(double low, double high) { return low + (high - low) * uniform(); }
    /// Standard normal by Box-Muller, both values of a pair used.
    double normal();

private:
    std::mt19937_64 m_engine;
    double m_spare = 0.0;
    bool m_haveSpare = false;
};

/// One reception: where the source truly is and the four phases of
/// arrival the array measured.
struct PhaseReading {
    Eigen::Vector3d truth;
    std::array<double, kAntennaCount> phases;
};

/// `count` directions uniform on the sphere, each with a random common
/// phase and independent Gaussian noise of `phaseNoiseRad` per antenna
/// (no distortion).
std::vector<PhaseReading> simulatePhaseReadings(const ArrayGeometry &geometry, std::size_t count, double phaseNoiseRad,
                                                PortableRandom &random);

/// A sweep's reading: the cell the rig set and the position estimated
/// there (none: no bearing).
struct SweepReading {
    SweepCellTruth cell;
    std::optional<Eigen::Vector3d> position;
};

/// Readings in the order a sweep records them, cell by cell: each the
/// truth with `directionNoiseDeg` of pan and tilt noise and `rangeNoiseM`
/// of range noise; one in twenty has no bearing.
std::vector<SweepReading> simulateSweepReadings(const std::vector<SweepCellTruth> &cells, int readingsPerCell,
                                                double directionNoiseDeg, double rangeNoiseM, PortableRandom &random);

} // namespace reloki
