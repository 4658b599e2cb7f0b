#pragma once

#include "Angles.h"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace reloki {

/// Bearing error the tracker assumes beyond the estimator's own covariance
/// (all of it when the estimator gives none): 4 deg, about the median
/// great-circle error of the station's exact estimator on the paper
/// scenario's circling agent (docs/tracking.md).
/// The paper's own figure, 15 deg on average, also holds the distortion's
/// repeatable part and the wrong solutions, which are no noise: the gate
/// deals with the latter.
inline constexpr double kDefaultBearingSigmaRad = degToRad(4.0);
/// Range noise the tracker assumes by default (m): the simulator's TWR
/// noise at the paper scenario's ranges (about 0.1 m at 1 to 5 m).
inline constexpr double kDefaultRangeSigmaM = 0.1;

/// Covariance (m^2) of a position measured as q = r u(az, el): the range
/// noise along u; an isotropic bearing error of `bearingSigmaRad`, which
/// gives r^2 sigma^2 across u and stays defined at the poles; and the
/// estimator's own bearing covariance (az, el in rad^2), zero when it gives
/// none, mapped through the Jacobian of r u with respect to (az, el). The
/// isotropic part is always there: an estimator's covariance holds only the
/// phase noise it assumes, not the board's repeatable distortion and
/// multipath, and a filter that trusted it alone would follow those
/// (docs/tracking.md).
Eigen::Matrix3d positionCovariance(double rangeM, double rangeSigmaM, const Eigen::Vector3d &unitDirection,
                                   const Eigen::Matrix2d &bearingCovAzEl,
                                   double bearingSigmaRad = kDefaultBearingSigmaRad);

/// The x with P(chi-square with 3 degrees of freedom <= x) = probability,
/// for probability in (0, 1) (16.27 at 0.999).
double chiSquare3Quantile(double probability);

/// The filter's settings; the defaults are the ones docs/tracking.md
/// measures on the paper scenario.
struct TrackerConfig {
    /// Spectral density of the white acceleration, per axis (m^2/s^3).
    /// The circling agent's centripetal acceleration is 0.15 m/s^2, the
    /// curved path turns back at its ends; 0.1 lets the velocity change by
    /// sqrt(q T) = 0.1 m/s over one RPP period (about 0.1 s), enough to turn
    /// with them and still average about ten measurements.
    double accelerationPsd = 0.1;
    /// A measurement whose squared Mahalanobis distance from the
    /// prediction exceeds the chi-square (3 dof) quantile of this is gated out.
    double gateProbability = 0.999;
    /// This many gated measurements in a row start the track afresh at the
    /// last of them, so a wrong lock does not last.
    int reinitialiseAfterRejections = 5;
    /// A track is tentative until this many measurements have updated it
    /// since it started: a gated measurement then starts it afresh at
    /// once, since the one it started from may have been the outlier.
    int confirmAfterUpdates = 3;
    /// A gap longer than this (seconds) starts the track afresh; shorter
    /// gaps only grow the covariance with the process noise. 3 s is when
    /// a board reports a neighbour lost.
    double maxGapS = 3.0;
    /// Velocity standard deviation per axis of a new track (m/s): the
    /// first measurement says nothing about the velocity.
    double initialSpeedSigmaMps = 1.0;

    /// Nullopt when usable, else what is wrong (names the field).
    std::optional<std::string> problem() const;
};

/// What one measurement did to the track.
enum class TrackOutcome : std::uint8_t {
    Started,   ///< the first measurement, or the first after a long gap
    Updated,   ///< predicted and corrected
    Gated,     ///< predicted; the measurement was an outlier and not used
    Restarted, ///< gated by a tentative track, or a run of gated ones: the track starts afresh at this one
    Rejected,  ///< bad input: nothing changed (see TrackUpdate::reason)
};
std::string_view trackOutcomeName(TrackOutcome outcome);

enum class TrackReject : std::uint8_t {
    None,
    NonFiniteMeasurement, ///< a coordinate is NaN or infinite
    BadCovariance,        ///< not finite, not symmetric or not positive definite
    TimeWentBack,         ///< earlier than the track's last time
};
std::string_view trackRejectName(TrackReject reason);

/// Position, velocity and the position's covariance at one time.
struct TrackState {
    std::int64_t timeUs = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Matrix3d positionCovariance = Eigen::Matrix3d::Zero();
};

struct TrackUpdate {
    TrackOutcome outcome = TrackOutcome::Rejected;
    TrackReject reason = TrackReject::None;
    /// Squared Mahalanobis distance of the measurement from the
    /// prediction (0 when the track started here).
    double mahalanobisSquared = 0.0;
    /// The track after this measurement (for Gated, the prediction; for
    /// Rejected, the track as it was, if any).
    TrackState state;

    bool gated() const { return outcome == TrackOutcome::Gated; }
};

struct TrackCounters {
    std::uint64_t updates = 0;   ///< measurements used (Updated)
    std::uint64_t gated = 0;     ///< measurements gated out
    std::uint64_t restarts = 0;  ///< restarts of a tentative track or after a run of gated measurements
    std::uint64_t gapStarts = 0; ///< starts after a gap longer than maxGapS
    std::uint64_t rejected = 0;  ///< bad input
};

/// One neighbour's track: a constant-velocity Kalman filter in 3D (state:
/// position and velocity; white-acceleration process noise), predicted to
/// each measurement's time, with chi-square gating of outliers. The
/// measurement is a position with its 3x3 covariance (positionCovariance()).
/// Fixed-size matrices throughout: an update allocates nothing.
class NeighbourTracker {
public:
    explicit NeighbourTracker(const TrackerConfig &config = {});

    /// A measured position at `timeUs` (monotonic, microseconds).
    TrackUpdate update(std::int64_t timeUs, const Eigen::Vector3d &positionM, const Eigen::Matrix3d &covarianceM2);

    /// The track predicted to `timeUs` without a measurement (the last
    /// state when `timeUs` is not later); nullopt before the first measurement.
    std::optional<TrackState> predict(std::int64_t timeUs) const;
    bool hasTrack() const { return m_hasTrack; }
    /// Updated by confirmAfterUpdates measurements since it started.
    bool confirmed() const { return m_hasTrack && m_updatesSinceStart >= m_config.confirmAfterUpdates; }
    /// Forgets the track (a board reboot: its time starts again).
    void reset();

    const TrackerConfig &config() const { return m_config; }
    const TrackCounters &counters() const { return m_counters; }
    double gateThreshold() const { return m_gate; }

    using StateVector = Eigen::Matrix<double, 6, 1>;
    using StateCovariance = Eigen::Matrix<double, 6, 6>;

private:
    void start(std::int64_t timeUs, const Eigen::Vector3d &positionM, const Eigen::Matrix3d &covarianceM2);
    void predictInPlace(double dtS, StateVector &x, StateCovariance &p) const;
    TrackState stateOf(std::int64_t timeUs, const StateVector &x, const StateCovariance &p) const;

    TrackerConfig m_config;
    double m_gate;
    bool m_hasTrack = false;
    std::int64_t m_timeUs = 0;
    StateVector m_x = StateVector::Zero();
    StateCovariance m_p = StateCovariance::Zero();
    int m_gatedInRow = 0;
    int m_updatesSinceStart = 0;
    TrackCounters m_counters;
};

} // namespace reloki
