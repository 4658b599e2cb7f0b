#pragma once

#include "AntennaPairs.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace reloki::sim {

/// What the board itself does to a wave arriving from one direction.
struct DirectionalEffect {
    /// Phase added at each antenna (radians): repeatable, smooth in the
    /// direction, so calibration with per-pair biases cannot remove it.
    std::array<double, kAntennaCount> phaseRad{};
    /// Extra random phase noise (radians, standard deviation).
    double extraNoiseRad = 0.0;
    /// Extra attenuation of the whole signal (dB).
    double lossDb = 0.0;
    /// How much stronger the multipath is than on a clear line of sight (dB):
    /// lowers the first path against the total received power.
    double multipathDb = 0.0;
};

/// The repeatable direction-dependent distortion of one board: the
/// paper's error regions (electronics below, antenna null above, the A4
/// ground plane near azimuth -30 and +60 at elevation -15..-45) plus a
/// weak ripple everywhere. Each region has a smooth weight on the sphere
/// and, per antenna, a low-order polynomial in the direction with
/// coefficients drawn once from the seed.
class DistortionField {
public:
    /// The field of one board: the regions are those of the board design,
    /// the coefficients differ from board to board.
    DistortionField(std::uint64_t seed, std::uint16_t boardId);

    DirectionalEffect at(const Eigen::Vector3d &unit) const;

    /// One region, exposed for the documentation and the tests.
    struct Region {
        std::string name;
        enum class Shape { CapBelow, CapAbove, Lobe } shape = Shape::Lobe;
        double edge0 = 0.0; ///< caps: sin(elevation) where the weight starts
        double edge1 = 0.0; ///< caps: sin(elevation) where it reaches 1
        Eigen::Vector3d centre = Eigen::Vector3d::UnitX(); ///< lobes
        double kappa = 1.0; ///< lobes: weight exp(kappa (c.u - 1))
        /// Per antenna: c0 + c1 ux + c2 uy + c3 uz + c4 (ux^2 - uy^2) + c5 2 ux uy.
        std::array<std::array<double, 6>, kAntennaCount> coefficients{};
        double noiseRad = 0.0;
        double lossDb = 0.0;
        double multipathDb = 0.0;

        double weight(const Eigen::Vector3d &unit) const;
    };
    const std::vector<Region> &regions() const { return m_regions; }

private:
    std::vector<Region> m_regions;
};

} // namespace reloki::sim
