#include "ArrayGeometry.h"

#include <cmath>
#include <string>

namespace reloki {

namespace {

// Two antennas closer than this are the same point for every purpose.
constexpr double kCoincideM = 1e-6;

// A baseline exactly lambda / 2 long (spacing factor 1) stays unambiguous
// despite rounding in the positions.
constexpr double kAmbiguityRelTolerance = 1e-9;

std::string formatPosition(const Eigen::Vector3d &p)
{
    return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")";
}

Result<double> edgeFor(const Carrier &carrier, double spacingFactor)
{
    if (!std::isfinite(spacingFactor) || spacingFactor <= 0.0)
        return Error{"spacing factor must be a positive finite number, got " + std::to_string(spacingFactor)};
    return spacingFactor * carrier.wavelength() / 2.0;
}

} // namespace

std::string_view arrayKindName(ArrayKind kind)
{
    switch (kind) {
    case ArrayKind::Rta:
        return "rta";
    case ArrayKind::Orthogonal:
        return "orthogonal";
    case ArrayKind::Custom:
        break;
    }
    return "custom";
}

std::optional<ArrayKind> arrayKindFromName(std::string_view name)
{
    for (const ArrayKind kind : {ArrayKind::Rta, ArrayKind::Orthogonal, ArrayKind::Custom}) {
        if (arrayKindName(kind) == name)
            return kind;
    }
    return std::nullopt;
}

std::optional<ArrayKind> builtInArrayKind(std::string_view name)
{
    const std::optional<ArrayKind> kind = arrayKindFromName(name);
    if (kind == ArrayKind::Custom)
        return std::nullopt;
    return kind;
}

ArrayGeometry::Positions ArrayGeometry::rtaPositions(double edgeM)
{
    const double height = edgeM * std::sqrt(2.0 / 3.0);
    const double radius = edgeM / std::sqrt(3.0);
    const double c120 = -0.5;
    const double s120 = std::sqrt(3.0) / 2.0;
    return {{
        {radius, 0.0, -height / 4.0},
        {radius * c120, radius * s120, -height / 4.0},
        {radius * c120, -radius * s120, -height / 4.0},
        {0.0, 0.0, 3.0 * height / 4.0},
    }};
}

ArrayGeometry::Positions ArrayGeometry::orthogonalPositions(double edgeM)
{
    return {{
        {edgeM, 0.0, 0.0},
        {0.0, edgeM, 0.0},
        {0.0, 0.0, edgeM},
        {0.0, 0.0, 0.0},
    }};
}

Result<ArrayGeometry> ArrayGeometry::rta(const Carrier &carrier, double spacingFactor)
{
    const Result<double> edge = edgeFor(carrier, spacingFactor);
    if (!edge)
        return Error{edge.error()};
    return fromPositions(rtaPositions(*edge), carrier, ArrayKind::Rta);
}

Result<ArrayGeometry> ArrayGeometry::orthogonal(const Carrier &carrier, double spacingFactor)
{
    const Result<double> edge = edgeFor(carrier, spacingFactor);
    if (!edge)
        return Error{edge.error()};
    return fromPositions(orthogonalPositions(*edge), carrier, ArrayKind::Orthogonal);
}

Result<ArrayGeometry> ArrayGeometry::builtIn(ArrayKind kind, const Carrier &carrier, double spacingFactor)
{
    switch (kind) {
    case ArrayKind::Rta:
        return rta(carrier, spacingFactor);
    case ArrayKind::Orthogonal:
        return orthogonal(carrier, spacingFactor);
    case ArrayKind::Custom:
        break;
    }
    return Error{std::string("a custom array has no built-in positions")};
}

Result<ArrayGeometry> ArrayGeometry::fromPositions(const Positions &positions, const Carrier &carrier, ArrayKind kind)
{
    for (std::size_t i = 0; i < kAntennaCount; ++i) {
        if (!positions[i].allFinite())
            return Error{"antenna " + std::to_string(i + 1) + " position is not finite"};
    }
    for (std::size_t i = 0; i < kAntennaCount; ++i) {
        for (std::size_t j = i + 1; j < kAntennaCount; ++j) {
            if ((positions[i] - positions[j]).norm() < kCoincideM)
                return Error{"antennas " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + " coincide at " +
                             formatPosition(positions[i]) + " m"};
        }
    }

    ArrayGeometry geometry;
    geometry.m_kind = kind;
    geometry.m_carrier = carrier;
    geometry.m_positions = positions;
    const double halfWavelength = carrier.wavelength() / 2.0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const AntennaPair &ids = kAntennaPairs[pair];
        const Eigen::Vector3d baseline = positions[ids.n] - positions[ids.o];
        const double length = baseline.norm();
        geometry.m_baselines.row(static_cast<Eigen::Index>(pair)) = baseline.transpose();
        geometry.m_rows.row(static_cast<Eigen::Index>(pair)) = (baseline / length).transpose();
        geometry.m_lengths(static_cast<Eigen::Index>(pair)) = length;
        geometry.m_ambiguous[pair] = length > halfWavelength * (1.0 + kAmbiguityRelTolerance);
    }

    const int rank = numericalRank(geometry.m_rows);
    if (rank < 3) {
        return Error{std::string{"the antenna baselines do not span 3D: the four antennas lie "} +
                     (rank <= 1 ? "on one line" : "in one plane") + " (rank " + std::to_string(rank) + ")"};
    }
    return geometry;
}

int numericalRank(const ArrayGeometry::PairMatrix &rows) { return analyseNormalMatrix(rows.transpose() * rows).rank; }

} // namespace reloki
