#pragma once

#include "Angles.h"
#include "ArrayGeometry.h"
#include "Direction.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace reloki {

/// How a phase difference becomes sin(incidence) (pdoa-math.md, Incidence).
enum class IncidenceModel {
    Exact, ///< sin(alpha) = clamp(dPhi / (k d), -1, 1), any spacing
    Paper, ///< alpha = asin(dPhi / pi) / 0.95, reproduces the paper only
};

std::string_view incidenceModelName(IncidenceModel model);

/// Why a pair row took part in the solve or not.
enum class RowState : std::uint8_t {
    Used,
    MaskedThreshold, ///< |dPhi| above the threshold
    MaskedAmbiguous, ///< baseline longer than lambda / 2
};

enum class BearingStatus : std::uint8_t {
    Ok,
    TooFewRows,    ///< fewer than three rows survived the mask
    RankDeficient, ///< the used rows do not span 3D (or solve to a zero vector)
    BadInput,      ///< a phase was NaN or infinite
    Ambiguous,     ///< (ML) two distinct directions explain the phases about equally well
};

std::string_view bearingStatusName(BearingStatus status);

inline constexpr double kDefaultThresholdRad = degToRad(165.0);

struct EstimatorConfig {
    IncidenceModel incidence = IncidenceModel::Exact;
    double thresholdRad = kDefaultThresholdRad;
    /// Per-pair bias added before wrapping, in pair order (the paper's tilde Phi).
    std::array<double, kPairCount> biasRad{};
};

/// What the estimator computed for one pair row.
struct PairRow {
    double phaseDifferenceRad = 0.0; ///< wrap(Phi_n - Phi_o + bias)
    double sinIncidence = 0.0;       ///< right side of the solve
    double residual = 0.0;           ///< sinIncidence - a . v after the solve (0 with no bearing)
    RowState state = RowState::Used;
};

/// One bearing estimate: the rows, the mask and, when status is Ok, the
/// unit direction and its azimuth and elevation.
struct BearingEstimate {
    BearingStatus status = BearingStatus::TooFewRows;
    std::array<PairRow, kPairCount> rows{};
    /// Bit i set when pair i was used.
    std::uint8_t mask = 0;
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();
    AzEl azEl{};
    /// Covariance of (azimuth, elevation), rad^2. Zero when the method does
    /// not know it (the linear methods); the ML fills it from the curvature
    /// of the likelihood, also for Ambiguous (then of the most likely peak,
    /// which direction and azEl hold too, though hasBearing() is false).
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    /// Probability (0..1) that the reported peak, rather than another
    /// distinct peak of the likelihood, holds the true direction, under the
    /// ML's assumed phase noise; 1 when the likelihood has a single peak.
    /// 0 when the method does not measure it (the linear methods, and no
    /// bearing).
    double confidence = 0.0;

    bool hasBearing() const { return status == BearingStatus::Ok; }
    /// Six characters, '1' used and '0' masked, in pair order.
    std::string maskString() const;
};

/// The paper's Algorithm 1 with the conventions of pdoa-math.md: phase
/// differences with bias and wrapping, incidence, masking by threshold and
/// ambiguity, pseudo-inverse on the used rows, normalisation.
/// estimate() allocates nothing.
class BearingEstimator {
public:
    BearingEstimator(const ArrayGeometry &geometry, const EstimatorConfig &config);

    /// From phi, the phase of arrival per antenna (radians, SFD already removed).
    BearingEstimate estimate(const std::array<double, kAntennaCount> &phi) const;

    const ArrayGeometry &geometry() const { return m_geometry; }
    const EstimatorConfig &config() const { return m_config; }

private:
    ArrayGeometry m_geometry;
    EstimatorConfig m_config;
};

/// Any of the estimators: per-antenna phases (radians) to an estimate.
using PhaseEstimator = std::function<BearingEstimate(const std::array<double, kAntennaCount> &phaseOfArrivalRad)>;

/// Phase of arrival of one antenna: atan2(Q, I) - beta (the SFD angle).
double phaseOfArrival(double i, double q, double sfdAngleRad);

/// q = r * u; zero when there is no bearing.
Eigen::Vector3d relativePosition(double rangeM, const BearingEstimate &estimate);

} // namespace reloki
