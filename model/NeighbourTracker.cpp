#include "NeighbourTracker.h"

#include "Direction.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>

namespace reloki {

namespace {

constexpr double kUsPerS = 1e6;
// Relative asymmetry a covariance may show from rounding.
constexpr double kSymmetryTolerance = 1e-9;

bool finite(const Eigen::Vector3d &v) { return v.allFinite(); }

bool usableCovariance(const Eigen::Matrix3d &c)
{
    if (!c.allFinite())
        return false;
    const double scale = c.cwiseAbs().maxCoeff();
    if (!(scale > 0.0) || (c - c.transpose()).cwiseAbs().maxCoeff() > kSymmetryTolerance * scale)
        return false;
    const Eigen::LLT<Eigen::Matrix3d> llt(c);
    return llt.info() == Eigen::Success;
}

// P(chi-square, 3 dof <= x) = erf(sqrt(x/2)) - sqrt(2x/pi) exp(-x/2).
double chiSquare3Cdf(double x) { return std::erf(std::sqrt(x / 2.0)) - std::sqrt(2.0 * x / kPi) * std::exp(-x / 2.0); }

} // namespace

Eigen::Matrix3d positionCovariance(double rangeM, double rangeSigmaM, const Eigen::Vector3d &unitDirection,
                                   const Eigen::Matrix2d &bearingCovAzEl, double bearingSigmaRad)
{
    const Eigen::Vector3d &u = unitDirection;
    Eigen::Matrix3d covariance = rangeSigmaM * rangeSigmaM * (u * u.transpose());
    const double across = rangeM * bearingSigmaRad;
    covariance += across * across * (Eigen::Matrix3d::Identity() - u * u.transpose());
    if (bearingCovAzEl.isZero(0.0))
        return covariance;
    const AzEl azEl = azElFromDirection(u);
    const double ca = std::cos(azEl.azimuth);
    const double sa = std::sin(azEl.azimuth);
    const double ce = std::cos(azEl.elevation);
    const double se = std::sin(azEl.elevation);
    Eigen::Matrix<double, 3, 2> jacobian;
    jacobian.col(0) = rangeM * Eigen::Vector3d(-ce * sa, ce * ca, 0.0);
    jacobian.col(1) = rangeM * Eigen::Vector3d(-se * ca, -se * sa, ce);
    covariance += jacobian * bearingCovAzEl * jacobian.transpose();
    return covariance;
}

double chiSquare3Quantile(double probability)
{
    if (!(probability > 0.0 && probability < 1.0))
        return std::numeric_limits<double>::quiet_NaN();
    // The CDF is monotonic: bisection to double precision is enough and simple.
    double lo = 0.0;
    double hi = 1.0;
    while (chiSquare3Cdf(hi) < probability)
        hi *= 2.0;
    for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
        const double mid = 0.5 * (lo + hi);
        (chiSquare3Cdf(mid) < probability ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

std::optional<std::string> TrackerConfig::problem() const
{
    if (!(std::isfinite(accelerationPsd) && accelerationPsd > 0.0))
        return "accelerationPsd must be a positive number (m^2/s^3)";
    if (!(gateProbability > 0.0 && gateProbability < 1.0))
        return "gateProbability must be within (0, 1)";
    if (reinitialiseAfterRejections < 1)
        return "reinitialiseAfterRejections must be at least 1";
    if (confirmAfterUpdates < 0)
        return "confirmAfterUpdates must not be negative";
    if (!(std::isfinite(maxGapS) && maxGapS > 0.0))
        return "maxGapS must be a positive number of seconds";
    if (!(std::isfinite(initialSpeedSigmaMps) && initialSpeedSigmaMps > 0.0))
        return "initialSpeedSigmaMps must be a positive number (m/s)";
    return std::nullopt;
}

std::string_view trackOutcomeName(TrackOutcome outcome)
{
    switch (outcome) {
    case TrackOutcome::Started:
        return "started";
    case TrackOutcome::Updated:
        return "updated";
    case TrackOutcome::Gated:
        return "gated";
    case TrackOutcome::Restarted:
        return "restarted";
    case TrackOutcome::Rejected:
        return "rejected";
    }
    return "unknown";
}

std::string_view trackRejectName(TrackReject reason)
{
    switch (reason) {
    case TrackReject::None:
        return "none";
    case TrackReject::NonFiniteMeasurement:
        return "the measured position is not finite";
    case TrackReject::BadCovariance:
        return "the measurement covariance is not finite, symmetric and positive definite";
    case TrackReject::TimeWentBack:
        return "the measurement is older than the track";
    }
    return "unknown";
}

NeighbourTracker::NeighbourTracker(const TrackerConfig &config)
    : m_config(config), m_gate(chiSquare3Quantile(config.gateProbability))
{}

void NeighbourTracker::reset()
{
    m_hasTrack = false;
    m_gatedInRow = 0;
}

void NeighbourTracker::start(std::int64_t timeUs, const Eigen::Vector3d &positionM, const Eigen::Matrix3d &covarianceM2)
{
    m_hasTrack = true;
    m_timeUs = timeUs;
    m_gatedInRow = 0;
    m_updatesSinceStart = 0;
    m_x.head<3>() = positionM;
    m_x.tail<3>().setZero();
    m_p.setZero();
    m_p.topLeftCorner<3, 3>() = covarianceM2;
    m_p.bottomRightCorner<3, 3>().diagonal().setConstant(m_config.initialSpeedSigmaMps * m_config.initialSpeedSigmaMps);
}

void NeighbourTracker::predictInPlace(double dtS, StateVector &x, StateCovariance &p) const
{
    if (dtS <= 0.0)
        return;
    x.head<3>() += dtS * x.tail<3>();
    // P = F P F' + Q with F = [I dt I; 0 I] and, for white acceleration of
    // density q, Q = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I] (per axis).
    const Eigen::Matrix3d ppos = p.topLeftCorner<3, 3>();
    const Eigen::Matrix3d pcross = p.topRightCorner<3, 3>();
    const Eigen::Matrix3d pvel = p.bottomRightCorner<3, 3>();
    const double q = m_config.accelerationPsd;
    const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d newCross = pcross + dtS * pvel + (q * dtS * dtS / 2.0) * identity;
    p.topLeftCorner<3, 3>() =
        ppos + dtS * (pcross + pcross.transpose()) + dtS * dtS * pvel + (q * dtS * dtS * dtS / 3.0) * identity;
    p.topRightCorner<3, 3>() = newCross;
    p.bottomLeftCorner<3, 3>() = newCross.transpose();
    p.bottomRightCorner<3, 3>() = pvel + (q * dtS) * identity;
}

TrackState NeighbourTracker::stateOf(std::int64_t timeUs, const StateVector &x, const StateCovariance &p) const
{
    TrackState state;
    state.timeUs = timeUs;
    state.position = x.head<3>();
    state.velocity = x.tail<3>();
    state.positionCovariance = p.topLeftCorner<3, 3>();
    return state;
}

std::optional<TrackState> NeighbourTracker::predict(std::int64_t timeUs) const
{
    if (!m_hasTrack)
        return std::nullopt;
    StateVector x = m_x;
    StateCovariance p = m_p;
    const std::int64_t at = std::max(timeUs, m_timeUs);
    predictInPlace(static_cast<double>(at - m_timeUs) / kUsPerS, x, p);
    return stateOf(at, x, p);
}

TrackUpdate NeighbourTracker::update(std::int64_t timeUs, const Eigen::Vector3d &positionM,
                                     const Eigen::Matrix3d &covarianceM2)
{
    TrackUpdate result;
    auto reject = [&](TrackReject reason) {
        ++m_counters.rejected;
        result.outcome = TrackOutcome::Rejected;
        result.reason = reason;
        if (m_hasTrack)
            result.state = stateOf(m_timeUs, m_x, m_p);
        return result;
    };
    if (!finite(positionM))
        return reject(TrackReject::NonFiniteMeasurement);
    if (!usableCovariance(covarianceM2))
        return reject(TrackReject::BadCovariance);
    if (m_hasTrack && timeUs < m_timeUs)
        return reject(TrackReject::TimeWentBack);

    const double dtS = m_hasTrack ? static_cast<double>(timeUs - m_timeUs) / kUsPerS : 0.0;
    if (!m_hasTrack || dtS > m_config.maxGapS) {
        if (m_hasTrack)
            ++m_counters.gapStarts;
        start(timeUs, positionM, covarianceM2);
        result.outcome = TrackOutcome::Started;
        result.state = stateOf(m_timeUs, m_x, m_p);
        return result;
    }

    predictInPlace(dtS, m_x, m_p);
    m_timeUs = timeUs;

    const Eigen::Vector3d innovation = positionM - m_x.head<3>();
    const Eigen::Matrix3d innovationCov = m_p.topLeftCorner<3, 3>() + covarianceM2;
    const Eigen::LLT<Eigen::Matrix3d> llt(innovationCov);
    result.mahalanobisSquared = innovation.dot(llt.solve(innovation));

    if (!(result.mahalanobisSquared <= m_gate)) {
        ++m_counters.gated;
        if (!confirmed() || ++m_gatedInRow >= m_config.reinitialiseAfterRejections) {
            // A tentative track may have started from an outlier; a
            // confirmed one has lost the neighbour (or locked onto a wrong
            // solution): believe the measurements again.
            ++m_counters.restarts;
            start(timeUs, positionM, covarianceM2);
            result.outcome = TrackOutcome::Restarted;
        } else {
            result.outcome = TrackOutcome::Gated;
        }
        result.state = stateOf(m_timeUs, m_x, m_p);
        return result;
    }

    // K = P H' S^-1 with H = [I 0]; Joseph form keeps P symmetric and
    // positive definite under rounding.
    const Eigen::Matrix<double, 6, 3> gain = llt.solve(m_p.leftCols<3>().transpose()).transpose();
    m_x += gain * innovation;
    StateCovariance iMinusKh = StateCovariance::Identity();
    iMinusKh.leftCols<3>() -= gain;
    m_p = iMinusKh * m_p * iMinusKh.transpose() + gain * covarianceM2 * gain.transpose();
    m_gatedInRow = 0;
    ++m_updatesSinceStart;
    ++m_counters.updates;
    result.outcome = TrackOutcome::Updated;
    result.state = stateOf(m_timeUs, m_x, m_p);
    return result;
}

} // namespace reloki
