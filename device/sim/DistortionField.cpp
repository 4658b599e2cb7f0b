#include "DistortionField.h"

#include "Angles.h"
#include "Direction.h"
#include "Rng.h"

#include <algorithm>
#include <cmath>

namespace reloki::sim {

namespace {

double smoothstep(double edge0, double edge1, double x)
{
    const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// Random per-antenna shape coefficients: a constant part of size `amplitude`
// and direction-dependent parts of size `amplitude * variation`, with
// random signs. `antennas` picks which antennas the region disturbs.
std::array<std::array<double, 6>, kAntennaCount> shape(Rng &rng, double amplitude, double variation,
                                                        const std::array<double, kAntennaCount> &antennas)
{
    std::array<std::array<double, 6>, kAntennaCount> c{};
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        const double scale = amplitude * antennas[n];
        const double sign = rng.chance(0.5) ? 1.0 : -1.0;
        c[n][0] = sign * scale * rng.uniform(0.6, 1.0);
        for (std::size_t k = 1; k < 6; ++k)
            c[n][k] = scale * variation * rng.uniform(-1.0, 1.0);
    }
    return c;
}

} // namespace

double DistortionField::Region::weight(const Eigen::Vector3d &u) const
{
    switch (shape) {
    case Shape::CapBelow:
    case Shape::CapAbove:
        return smoothstep(edge0, edge1, u.z());
    case Shape::Lobe:
        break;
    }
    return std::exp(kappa * (centre.dot(u) - 1.0));
}

DistortionField::DistortionField(std::uint64_t seed, std::uint16_t boardId)
{
    Rng rng(Rng::mix({seed, boardId, 0x4449535430ull /* "DIST0" */}));
    constexpr std::array<double, kAntennaCount> all{1.0, 1.0, 1.0, 1.0};

    // Electronics in the path below the board: the paper sees more than
    // 100 deg of error at elevation -90..-60. The cap is full below -72 deg
    // and gone above -50 deg.
    Region below;
    below.name = "electronics below (elevation < -60 deg)";
    below.shape = Region::Shape::CapBelow;
    below.edge0 = std::sin(degToRad(-50.0));
    below.edge1 = std::sin(degToRad(-72.0));
    below.coefficients = shape(rng, 2.4, 1.0, all);
    below.noiseRad = 0.7;
    below.lossDb = 6.0;
    below.multipathDb = 6.0;
    m_regions.push_back(below);

    // Little illumination at the zenith (antenna pattern): up to 80 deg.
    Region above;
    above.name = "antenna null above (elevation near +90 deg)";
    above.shape = Region::Shape::CapAbove;
    above.edge0 = std::sin(degToRad(58.0));
    above.edge1 = std::sin(degToRad(86.0));
    above.coefficients = shape(rng, 1.2, 0.8, all);
    above.noiseRad = 0.35;
    above.multipathDb = 3.0;
    m_regions.push_back(above);

    // The ground plane of the protruding A4 disturbs A1 and A2 near azimuth
    // -30 and +60 at elevation -15..-45 (up to 45 deg of error).
    for (const double azimuthDeg : {-30.0, 60.0}) {
        Region lobe;
        lobe.name = "A4 ground plane (azimuth " + std::to_string(static_cast<int>(azimuthDeg)) +
                    " deg, elevation -30 deg)";
        lobe.shape = Region::Shape::Lobe;
        lobe.centre = directionFromAzEl(degToRad(azimuthDeg), degToRad(-30.0));
        lobe.kappa = 14.0; // half weight about 18 deg from the centre
        lobe.coefficients = shape(rng, 1.0, 0.4, {1.0, 1.0, 0.1, 0.2});
        lobe.noiseRad = 0.15;
        lobe.multipathDb = 4.0;
        m_regions.push_back(lobe);
    }

    // A weak ripple everywhere (mounting, cables): a few degrees.
    for (int i = 0; i < 6; ++i) {
        Region ripple;
        ripple.name = "ripple " + std::to_string(i + 1);
        ripple.shape = Region::Shape::Lobe;
        const double z = rng.uniform(-1.0, 1.0);
        const double azimuth = rng.uniform(-kPi, kPi);
        ripple.centre = directionFromAzEl(azimuth, std::asin(z));
        ripple.kappa = rng.uniform(2.0, 5.0);
        ripple.coefficients = shape(rng, 0.03, 0.5, all);
        m_regions.push_back(ripple);
    }
}

DirectionalEffect DistortionField::at(const Eigen::Vector3d &u) const
{
    DirectionalEffect effect;
    double noiseSquared = 0.0;
    const std::array<double, 6> basis{1.0, u.x(), u.y(), u.z(), u.x() * u.x() - u.y() * u.y(), 2.0 * u.x() * u.y()};
    for (const Region &region : m_regions) {
        const double w = region.weight(u);
        if (w < 1e-6)
            continue;
        for (std::size_t n = 0; n < kAntennaCount; ++n) {
            double phase = 0.0;
            for (std::size_t k = 0; k < basis.size(); ++k)
                phase += region.coefficients[n][k] * basis[k];
            effect.phaseRad[n] += w * phase;
        }
        noiseSquared += (w * region.noiseRad) * (w * region.noiseRad);
        effect.lossDb += w * region.lossDb;
        effect.multipathDb += w * region.multipathDb;
    }
    effect.extraNoiseRad = std::sqrt(noiseSquared);
    return effect;
}

} // namespace reloki::sim
