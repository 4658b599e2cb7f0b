#pragma once

#include "SwarmPose.h"

#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace reloki {

/// One board's RPP estimate of a neighbour: where the observer saw the
/// target, in the observer's board frame, and how sure it is.
struct SwarmObservation {
    double hostTimeS = 0.0; ///< host time the observer's port read it
    std::uint16_t observerId = 0;
    std::uint16_t targetId = 0;
    /// The target's origin in the observer's board frame (range times the
    /// unit bearing), metres.
    Eigen::Vector3d positionM = Eigen::Vector3d::Zero();
    /// Covariance of positionM, m^2 (positionCovariance() in
    /// NeighbourTracker.h gives it from the range and the bearing).
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
};

/// How the swarm is solved; the defaults are the ones docs/swarm.md measures.
struct SwarmEstimatorConfig {
    std::uint16_t referenceBoardId = 0;
    /// Every board is upright (roll and pitch zero, robots on a floor): a
    /// constraint the solve imposes, which leaves each board one rotation
    /// (its yaw) to find instead of three.
    bool upright = false;
    /// Observations older than this before the solve's time are dropped:
    /// boards move, and boards' clocks reach the host at different delays,
    /// so the observations of one pose are those within this window.
    double windowS = 0.6;
    /// A board none of whose observations is newer than this is forgotten
    /// (it left); until then it is reported, unplaced when the window holds
    /// nothing of it.
    double forgetAfterS = 3.0;
    /// Huber's threshold on an observation's Mahalanobis distance: beyond
    /// it the observation's weight falls as 1/distance.
    double huberThreshold = 1.5;
    /// An observation farther than this (Mahalanobis distance) from the
    /// solution is left out of it: a gross bearing error or a multipath
    /// range. The gate applies once the solve with Huber's loss alone has
    /// converged, so that a start far off gates nothing.
    double gateDistance = 5.0;
    /// Per stage: Huber alone, then with the gate.
    int maxIterations = 12;
};

/// A board's current solution in the swarm: the estimator's state, kept
/// from one solve to the next as the next one's start.
struct SwarmBoardState {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity(); ///< board -> reference
    bool initialised = false;
    double lastSeenS = 0.0;
};

/// Relative poses of every board in the frame of a reference board, from
/// all boards' RPP estimates of each other (docs/swarm.md).
///
/// Unknowns: each board's position and rotation (board -> reference), the
/// reference board fixed at the origin unturned. An observation of target
/// B by observer A measures R_A^T (p_B - p_A). The solve is Gauss-Newton
/// with a Levenberg-Marquardt damping, iteratively reweighted by Huber's
/// loss on each observation's Mahalanobis distance, with a gate.
///
/// What is observable: A's estimate of B fixes B's position; B's estimate
/// of A then fixes two of B's three rotation angles, the rotation about
/// the line A-B staying free. A third board that both see, or the upright
/// constraint, fixes it. The solve finds this from the information
/// matrix: a board that a direction of (near) zero information touches is
/// Underdetermined; a board no chain of observations links to the
/// reference is Unplaced.
class SwarmEstimator {
public:
    explicit SwarmEstimator(const SwarmEstimatorConfig &config);

    const SwarmEstimatorConfig &config() const { return m_config; }

    /// Takes an observation in (any order of boards and times: each board's
    /// own stream is expected in time order). A board's observation of
    /// itself and one with a non-finite value or a covariance that is not
    /// positive definite is refused (false).
    bool add(const SwarmObservation &observation);

    /// The poses at `hostTimeS` from the observations of the window before
    /// it, one per board known (the reference first, then by board id).
    std::vector<SwarmPose> solve(double hostTimeS);

    /// The boards known: every board observed or observing within
    /// forgetAfterS of the last solve (and the reference).
    std::vector<std::uint16_t> boards() const;
    /// Observations the last solve left out by its gate.
    std::size_t gatedInLastSolve() const { return m_gatedInLastSolve; }

private:
    void forget(double hostTimeS);
    /// Starting values for boards not solved before, reached from the
    /// reference through observations.
    void initialise(const std::vector<const SwarmObservation *> &window, const std::vector<std::uint16_t> &linked);
    std::vector<std::uint16_t> linkedToReference(const std::vector<const SwarmObservation *> &window) const;

    SwarmEstimatorConfig m_config;
    std::map<std::pair<std::uint16_t, std::uint16_t>, std::deque<SwarmObservation>> m_observations;
    std::map<std::uint16_t, SwarmBoardState> m_boards;
    std::size_t m_gatedInLastSolve = 0;
};

} // namespace reloki
