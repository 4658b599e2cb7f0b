#pragma once

#include <Eigen/Core>

namespace reloki {

/// Relative singular-value bound below which rows count as not spanning a
/// dimension (shared by geometry validation and the bearing solve).
inline constexpr double kRankTolerance = 1e-6;

/// The 3x3 normal matrix N = A^T A of a set of rows A, analysed once for
/// both the rank decision and the least-squares solve.
///
/// Why not an eigen solver: the invariants of N bound its eigenvalues
/// l1 <= l2 <= l3 within small factors (tr/3 <= l3 <= tr;
/// det/c1 <= l1 <= 3 det/c1 with c1 = trace of the adjugate), which is all a
/// rank decision needs, at a fraction of the cost and without the rounding
/// of closed-form eigenvectors.
struct NormalEquations {
    /// 0..3: singular values of A above kRankTolerance times the largest
    /// (up to the factor-of-three bounds above).
    int rank = 0;
    Eigen::Matrix3d adjugate = Eigen::Matrix3d::Zero();
    double determinant = 0.0;

    /// The least-squares (pseudo-inverse) solution N^-1 A^T s, valid when
    /// rank == 3, given A^T s.
    Eigen::Vector3d solve(const Eigen::Vector3d &rowsTransposedTimesRhs) const
    {
        return adjugate * rowsTransposedTimesRhs / determinant;
    }
};

NormalEquations analyseNormalMatrix(const Eigen::Matrix3d &normal);

} // namespace reloki
