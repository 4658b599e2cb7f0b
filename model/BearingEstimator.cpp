#include "BearingEstimator.h"

#include <algorithm>
#include <cmath>

namespace reloki {

std::string_view incidenceModelName(IncidenceModel model) { return model == IncidenceModel::Paper ? "paper" : "exact"; }

std::string_view bearingStatusName(BearingStatus status)
{
    switch (status) {
    case BearingStatus::Ok:
        return "ok";
    case BearingStatus::TooFewRows:
        return "too_few_rows";
    case BearingStatus::RankDeficient:
        return "rank_deficient";
    case BearingStatus::Ambiguous:
        return "ambiguous";
    case BearingStatus::BadInput:
        break;
    }
    return "bad_input";
}

std::string BearingEstimate::maskString() const
{
    std::string text(kPairCount, '0');
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        if (mask & (1u << pair))
            text[pair] = '1';
    }
    return text;
}

BearingEstimator::BearingEstimator(const ArrayGeometry &geometry, const EstimatorConfig &config)
    : m_geometry(geometry), m_config(config)
{}

BearingEstimate BearingEstimator::estimate(const std::array<double, kAntennaCount> &phi) const
{
    constexpr double kPaperSpacing = 0.95; // the paper's model hard-codes its own spacing
    // A difference exactly at the threshold is used; the slack absorbs the
    // rounding of degrees to radians so that "exactly" holds for users too.
    constexpr double kThresholdSlackRad = 1e-12;
    const double k = m_geometry.carrier().wavenumber();
    const ArrayGeometry::PairMatrix &rows = m_geometry.rows();
    const ArrayGeometry::PairVector &lengths = m_geometry.baselineLengths();

    BearingEstimate result;
    for (const double phase : phi) {
        if (!std::isfinite(phase)) {
            result.status = BearingStatus::BadInput;
            return result;
        }
    }

    ArrayGeometry::PairMatrix used = ArrayGeometry::PairMatrix::Zero();
    ArrayGeometry::PairVector rhs = ArrayGeometry::PairVector::Zero();
    int usedCount = 0;

    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const auto index = static_cast<Eigen::Index>(pair);
        const AntennaPair &ids = kAntennaPairs[pair];
        PairRow &row = result.rows[pair];
        row.phaseDifferenceRad = wrapAngle(phi[ids.n] - phi[ids.o] + m_config.biasRad[pair]);
        if (m_config.incidence == IncidenceModel::Exact) {
            row.sinIncidence = std::clamp(row.phaseDifferenceRad / (k * lengths(index)), -1.0, 1.0);
        } else {
            row.sinIncidence = std::sin(std::asin(std::clamp(row.phaseDifferenceRad / kPi, -1.0, 1.0)) / kPaperSpacing);
        }

        if (m_geometry.isAmbiguous(pair)) {
            row.state = RowState::MaskedAmbiguous;
        } else if (std::abs(row.phaseDifferenceRad) > m_config.thresholdRad + kThresholdSlackRad) {
            row.state = RowState::MaskedThreshold;
        } else {
            row.state = RowState::Used;
            result.mask |= static_cast<std::uint8_t>(1u << pair);
            // Masked rows stay zero: a zero row adds nothing to A^T A or
            // A^T s, so the pseudo-inverse of the zero-padded 6x3 matrix is
            // the pseudo-inverse of the used rows alone.
            used.row(index) = rows.row(index);
            rhs(index) = row.sinIncidence;
            ++usedCount;
        }
    }

    if (usedCount < 3) {
        result.status = BearingStatus::TooFewRows;
        return result;
    }

    const NormalEquations normal = analyseNormalMatrix(used.transpose() * used);
    if (normal.rank < 3) {
        result.status = BearingStatus::RankDeficient;
        return result;
    }
    const Eigen::Vector3d v = normal.solve(used.transpose() * rhs);
    const double norm = v.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) {
        result.status = BearingStatus::RankDeficient;
        return result;
    }

    const ArrayGeometry::PairVector residuals = rhs - used * v;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const auto index = static_cast<Eigen::Index>(pair);
        PairRow &row = result.rows[pair];
        row.residual = row.state == RowState::Used ? residuals(index) : row.sinIncidence - rows.row(index).dot(v);
    }

    result.status = BearingStatus::Ok;
    result.direction = v / norm;
    result.azEl = azElFromDirection(result.direction);
    return result;
}

double phaseOfArrival(double i, double q, double sfdAngleRad) { return std::atan2(q, i) - sfdAngleRad; }

Eigen::Vector3d relativePosition(double rangeM, const BearingEstimate &estimate)
{
    if (!estimate.hasBearing())
        return Eigen::Vector3d::Zero();
    return rangeM * estimate.direction;
}

} // namespace reloki
