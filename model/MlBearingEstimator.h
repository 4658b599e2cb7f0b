#pragma once

#include "Angles.h"
#include "ArrayGeometry.h"
#include "BearingEstimator.h"

#include <Eigen/Core>

#include <array>
#include <memory>

namespace reloki {

/// What the maximum-likelihood estimator assumes beyond the estimator
/// settings every method shares.
struct MlOptions {
    /// Per-antenna phase noise (standard deviation, radians) the likelihood
    /// assumes: it scales the covariance and decides how much more likely
    /// one peak must be than another before the estimate is not Ambiguous.
    double phaseNoiseRad = degToRad(4.0);
};

/// Peaks closer than this are one peak, not two candidate directions.
inline constexpr double kDistinctPeakRad = degToRad(20.0);
/// A second distinct peak makes the estimate Ambiguous when the array
/// cannot tell it from the best: the phases the best direction gives
/// without noise are, at the assumed noise, less than this factor more
/// likely there than at the best direction near the rival. 20 (3 nats): the
/// noise moves an estimate off an exact alias by its own uncertainty, which
/// costs chi2(2 dof) / 2 nats, below 3 nats 95% of the time
/// (docs/accuracy.md).
inline constexpr double kAmbiguityLikelihoodRatio = 20.0;

/// Maximum likelihood bearing over the unit sphere (docs/accuracy.md).
///
/// For independent per-antenna phase noise and an unknown common phase,
/// the likelihood of a direction u grows with
///     |sum_n exp(i (Phi_n - k p_n . u))|^2 = 4 + 2 J(u),
///     J(u) = sum over the six pairs of cos(dPhi_no - k b_no . u),
/// dPhi_no = Phi_n - Phi_o + bias_no. The estimator maximises J: the pair
/// form is the per-antenna likelihood exactly when the biases are zero (all
/// six pairs weigh the same), and it applies each pair's bias as the linear
/// methods do. All pairs take part, ambiguous or not, and there is no
/// threshold: wrapping is part of the model.
///
/// A coarse search on a Fibonacci grid (steering phases precomputed here),
/// Newton refinement on the sphere from the best grid peaks, the
/// covariance from the curvature at the peak scaled by the assumed noise,
/// Ambiguous when a second peak more than kDistinctPeakRad away is as
/// likely (see kAmbiguityLikelihoodRatio), and the confidence from the
/// measured likelihoods of the distinct peaks. Every row is Used; a row's residual is
/// wrap(dPhi_no - k b_no . u_hat) in radians. estimate() allocates nothing.
class MlBearingEstimator {
public:
    MlBearingEstimator(const ArrayGeometry &geometry, const EstimatorConfig &config, const MlOptions &options = {});

    /// From phi, the phase of arrival per antenna (radians, SFD already removed).
    BearingEstimate estimate(const std::array<double, kAntennaCount> &phi) const;

    const ArrayGeometry &geometry() const { return m_geometry; }
    const EstimatorConfig &config() const { return m_config; }
    const MlOptions &options() const { return m_options; }

    /// Directions of the coarse search grid.
    static std::size_t gridSize();

private:
    struct Steering;

    ArrayGeometry m_geometry;
    EstimatorConfig m_config;
    MlOptions m_options;
    /// k b_no per pair, rad per unit of u.
    std::array<Eigen::Vector3d, kPairCount> m_pairWavevectors;
    /// cos and sin of k b_no . u for every grid direction; immutable, so
    /// copies of the estimator share it.
    std::shared_ptr<const Steering> m_steering;
};

} // namespace reloki
