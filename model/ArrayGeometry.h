#pragma once

#include "AntennaPairs.h"
#include "Carrier.h"
#include "NormalEquations.h"
#include "Result.h"

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string_view>

namespace reloki {

enum class ArrayKind { Rta, Orthogonal, Custom };

std::string_view arrayKindName(ArrayKind kind);
/// The kind arrayKindName() spells `name`, or nullopt.
std::optional<ArrayKind> arrayKindFromName(std::string_view name);
/// "rta" or "orthogonal": the kinds built from the carrier and a spacing
/// alone (ArrayGeometry::builtIn); nullopt for any other word.
std::optional<ArrayKind> builtInArrayKind(std::string_view name);

/// The paper's spacing factor: edge d = s * lambda / 2 with s = 0.95.
inline constexpr double kDefaultSpacingFactor = 0.95;

/// A validated four-antenna array on a given carrier, with everything
/// pdoa-math.md derives from the positions: baselines, rows, lengths and
/// which pairs are ambiguous (longer than lambda / 2).
class ArrayGeometry {
public:
    using Positions = std::array<Eigen::Vector3d, kAntennaCount>;
    using PairMatrix = Eigen::Matrix<double, kPairCount, 3>;
    using PairVector = Eigen::Matrix<double, kPairCount, 1>;

    /// Regular tetrahedron, centroid at the origin, A4 on top.
    static Result<ArrayGeometry> rta(const Carrier &carrier, double spacingFactor = kDefaultSpacingFactor);
    /// The earlier ReLoki array: A4 at the origin, A1..A3 along x, y, z.
    static Result<ArrayGeometry> orthogonal(const Carrier &carrier, double spacingFactor = kDefaultSpacingFactor);
    /// Any four positions (board frame, metres). Refuses non-finite or
    /// coinciding positions and baselines that do not span 3D, saying which.
    /// rta() or orthogonal() by `kind`; Custom has no positions of its own
    /// and is refused.
    static Result<ArrayGeometry> builtIn(ArrayKind kind, const Carrier &carrier,
                                         double spacingFactor = kDefaultSpacingFactor);
    static Result<ArrayGeometry> fromPositions(const Positions &positions, const Carrier &carrier,
                                               ArrayKind kind = ArrayKind::Custom);

    /// The default positions of the two built-in kinds for an edge length d.
    static Positions rtaPositions(double edgeM);
    static Positions orthogonalPositions(double edgeM);

    ArrayKind kind() const { return m_kind; }
    const Carrier &carrier() const { return m_carrier; }
    const Positions &positions() const { return m_positions; }
    /// b_no = p_n - p_o, one row per pair in pair order.
    const PairMatrix &baselines() const { return m_baselines; }
    /// a_no = b_no / |b_no|.
    const PairMatrix &rows() const { return m_rows; }
    /// |b_no| in metres.
    const PairVector &baselineLengths() const { return m_lengths; }
    bool isAmbiguous(std::size_t pair) const { return m_ambiguous[pair]; }
    const std::array<bool, kPairCount> &ambiguousPairs() const { return m_ambiguous; }

private:
    ArrayGeometry() = default;

    ArrayKind m_kind = ArrayKind::Custom;
    Carrier m_carrier;
    Positions m_positions;
    PairMatrix m_baselines;
    PairMatrix m_rows;
    PairVector m_lengths;
    std::array<bool, kPairCount> m_ambiguous{};
};

/// The number of singular values of `rows` above kRankTolerance times the
/// largest (0 for an all-zero matrix).
int numericalRank(const ArrayGeometry::PairMatrix &rows);

} // namespace reloki
