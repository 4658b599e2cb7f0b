#include "NormalEquations.h"

namespace reloki {

NormalEquations analyseNormalMatrix(const Eigen::Matrix3d &n)
{
    NormalEquations result;
    Eigen::Matrix3d &adj = result.adjugate;
    adj(0, 0) = n(1, 1) * n(2, 2) - n(1, 2) * n(2, 1);
    adj(0, 1) = n(0, 2) * n(2, 1) - n(0, 1) * n(2, 2);
    adj(0, 2) = n(0, 1) * n(1, 2) - n(0, 2) * n(1, 1);
    adj(1, 0) = n(1, 2) * n(2, 0) - n(1, 0) * n(2, 2);
    adj(1, 1) = n(0, 0) * n(2, 2) - n(0, 2) * n(2, 0);
    adj(1, 2) = n(0, 2) * n(1, 0) - n(0, 0) * n(1, 2);
    adj(2, 0) = n(1, 0) * n(2, 1) - n(1, 1) * n(2, 0);
    adj(2, 1) = n(0, 1) * n(2, 0) - n(0, 0) * n(2, 1);
    adj(2, 2) = n(0, 0) * n(1, 1) - n(0, 1) * n(1, 0);
    result.determinant = n.row(0).dot(adj.col(0));

    // Eigenvalues of N are squared singular values of A.
    const double tol2 = kRankTolerance * kRankTolerance;
    const double trace = n.trace();      // ~ l3
    const double minorSum = adj.trace(); // ~ l2 * l3
    if (!(trace > 0.0))
        result.rank = 0;
    else if (!(minorSum > tol2 * trace * trace))
        result.rank = 1;
    else if (!(result.determinant > tol2 * trace * minorSum))
        result.rank = 2;
    else
        result.rank = 3;
    return result;
}

} // namespace reloki
