#include "DistortionField.h"

#include "Angles.h"
#include "Direction.h"
#include "Rng.h"

#include <Eigen/Geometry>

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
    case Shape::Everywhere:
        return 1.0;
    case Shape::CapBelow:
    case Shape::CapAbove:
        return smoothstep(edge0, edge1, u.z());
    case Shape::Patch:
        return smoothstep(edge0, edge1, centre.dot(u));
    case Shape::Lobe:
        break;
    }
    return std::exp(kappa * (centre.dot(u) - 1.0));
}

namespace {

Eigen::Vector3d randomUnit(Rng &rng)
{
    const double z = rng.uniform(-1.0, 1.0);
    return directionFromAzEl(rng.uniform(-kPi, kPi), std::asin(z));
}

// A random unit vector perpendicular to `centre`: a warp axis that stays
// well defined over the whole region around `centre`.
Eigen::Vector3d randomPerpendicular(Rng &rng, const Eigen::Vector3d &centre)
{
    Eigen::Vector3d v = randomUnit(rng);
    v -= v.dot(centre) * centre;
    return v.norm() > 1e-6 ? v.normalized() : centre.unitOrthogonal();
}

} // namespace

DistortionField::DistortionField(std::uint64_t seed, std::uint16_t boardId)
{
    Rng rng(Rng::mix({seed, boardId, 0x4449535431ull /* "DIST1" */}));
    constexpr std::array<double, kAntennaCount> all{1.0, 1.0, 1.0, 1.0};

    // Electronics in the path below the board: the paper sees more than
    // 100 deg of error at elevation -90..-60. The cap is full below -62 deg
    // and gone above -45 deg.
    Region below;
    below.name = "electronics below (elevation < -60 deg)";
    below.shape = Region::Shape::CapBelow;
    below.edge0 = std::sin(degToRad(-45.0));
    below.edge1 = std::sin(degToRad(-62.0));
    below.warpRad = degToRad(115.0);
    below.warpAxis = randomPerpendicular(rng, -Eigen::Vector3d::UnitZ());
    below.warpModulation = randomUnit(rng);
    below.coefficients = shape(rng, 0.6, 1.0, all);
    below.noiseRad = 0.6;
    below.lossDb = 6.0;
    below.multipathDb = 6.0;
    m_regions.push_back(below);

    // Little illumination at the zenith (antenna pattern): up to 80 deg.
    Region above;
    above.name = "antenna null above (elevation near +90 deg)";
    above.shape = Region::Shape::CapAbove;
    above.edge0 = std::sin(degToRad(58.0));
    above.edge1 = std::sin(degToRad(86.0));
    above.warpRad = degToRad(50.0);
    above.warpAxis = randomPerpendicular(rng, Eigen::Vector3d::UnitZ());
    above.warpModulation = randomUnit(rng);
    above.coefficients = shape(rng, 0.25, 0.8, all);
    above.noiseRad = 0.45;
    above.multipathDb = 3.0;
    m_regions.push_back(above);

    // The ground plane of the protruding A4 disturbs A1 and A2 near azimuth
    // -30 and +60 at elevation -15..-45 (up to 45 deg of error).
    for (const double azimuthDeg : {-30.0, 60.0}) {
        Region lobe;
        lobe.name =
            "A4 ground plane (azimuth " + std::to_string(static_cast<int>(azimuthDeg)) + " deg, elevation -30 deg)";
        // Full within 10 deg of the centre, nothing beyond 28 deg: the
        // elevation band -15..-45 is covered and the horizon is clean.
        lobe.shape = Region::Shape::Patch;
        lobe.centre = directionFromAzEl(degToRad(azimuthDeg), degToRad(-30.0));
        lobe.edge0 = std::cos(degToRad(28.0));
        lobe.edge1 = std::cos(degToRad(10.0));
        lobe.warpRad = degToRad(42.0);
        lobe.warpAxis = randomPerpendicular(rng, lobe.centre);
        lobe.warpModulation = randomUnit(rng);
        lobe.coefficients = shape(rng, 0.15, 0.4, {1.0, 1.0, 0.1, 0.2});
        lobe.noiseRad = 0.12;
        lobe.multipathDb = 4.0;
        m_regions.push_back(lobe);
    }

    // A weak ripple everywhere (mounting, cables): a degree or two of
    // phase that varies with azimuth only through its harmonics, so that it
    // averages out over a full turn and a calibration sweep finds the
    // cable offsets, not the ripple.
    Region ripple;
    ripple.name = "ripple (everywhere)";
    ripple.shape = Region::Shape::Everywhere;
    ripple.coefficients = shape(rng, 0.03, 1.0, all);
    for (auto &c : ripple.coefficients) {
        c[0] = 0.0;
        c[3] = 0.0;
    }
    m_regions.push_back(ripple);
}

DirectionalEffect DistortionField::at(const Eigen::Vector3d &u,
                                      const std::array<Eigen::Vector3d, kAntennaCount> &positions, double k) const
{
    DirectionalEffect effect;
    double noiseSquared = 0.0;
    const std::array<double, 6> basis{1.0, u.x(), u.y(), u.z(), u.x() * u.x() - u.y() * u.y(), 2.0 * u.x() * u.y()};
    for (const Region &region : m_regions) {
        const double w = region.weight(u);
        if (w < 1e-6)
            continue;
        if (region.warpRad > 0.0) {
            const Eigen::Vector3d axis = region.warpAxis.cross(u);
            if (axis.norm() > 1e-9) {
                const double angle = w * region.warpRad * (0.75 + 0.25 * region.warpModulation.dot(u));
                // Rodrigues with the axis perpendicular to u: the turned
                // direction stays a unit vector.
                const Eigen::Vector3d a = axis.normalized();
                const Eigen::Vector3d turned = std::cos(angle) * u + std::sin(angle) * a.cross(u);
                for (std::size_t n = 0; n < kAntennaCount; ++n)
                    effect.phaseRad[n] += k * positions[n].dot(turned - u);
            }
        }
        for (std::size_t n = 0; n < kAntennaCount; ++n) {
            double phase = 0.0;
            for (std::size_t i = 0; i < basis.size(); ++i)
                phase += region.coefficients[n][i] * basis[i];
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
