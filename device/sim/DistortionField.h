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
/// weak ripple everywhere. Each region has a smooth weight on the sphere.
/// Inside it the wave front is bent: the phases are those of a direction
/// turned by up to the region's warp angle (about a smoothly varying axis),
/// which is what a strong reflection off the board does and what sets the
/// size of the bearing error; on top of that each antenna gets its own
/// residual, a low-order polynomial in the direction. All coefficients are
/// drawn once from the seed.
class DistortionField {
public:
    /// The field of one board: the regions are those of the board design,
    /// the coefficients differ from board to board.
    DistortionField(std::uint64_t seed, std::uint16_t boardId);

    /// The effect on an array with antennas at `positionsM` (board frame)
    /// and wave number `k` for a wave from direction `unit`.
    DirectionalEffect at(const Eigen::Vector3d &unit, const std::array<Eigen::Vector3d, kAntennaCount> &positionsM,
                         double k) const;

    /// One region, exposed for the documentation and the tests.
    struct Region {
        std::string name;
        enum class Shape { Everywhere, CapBelow, CapAbove, Patch, Lobe } shape = Shape::Lobe;
        /// Caps: sin(elevation) where the weight starts and where it
        /// reaches 1. Patches: the cosine of the angle from the centre.
        double edge0 = 0.0;
        double edge1 = 0.0;
        Eigen::Vector3d centre = Eigen::Vector3d::UnitX(); ///< patches and lobes
        double kappa = 1.0;                                ///< lobes: weight exp(kappa (c.u - 1))
        /// Largest turn of the apparent direction (radians), at full weight.
        double warpRad = 0.0;
        /// The turn is about normalize(warpAxis x u), by an angle that
        /// varies as 0.75 + 0.25 warpModulation.u over the region.
        Eigen::Vector3d warpAxis = Eigen::Vector3d::UnitX();
        Eigen::Vector3d warpModulation = Eigen::Vector3d::Zero();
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
