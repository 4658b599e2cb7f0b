#pragma once

#include "NeighbourSample.h"
#include "NeighbourTracker.h"
#include "SwarmEstimator.h"

#include <optional>
#include <vector>

namespace reloki {

/// How the boards' estimates become swarm poses.
struct SwarmFeedSettings {
    SwarmEstimatorConfig estimator;
    /// Host time between pose updates, seconds.
    double updateIntervalS = 0.2;
    /// The noise each estimate is taken to have (as the neighbour tracks take it).
    double rangeSigmaM = kDefaultRangeSigmaM;
    double bearingSigmaRad = kDefaultBearingSigmaRad;
};

/// A station estimate as the swarm estimator takes it: the neighbour's
/// position in the receiving board's frame with its covariance from the
/// range, the bearing and the estimator's own covariance; nullopt without
/// a range and a bearing, or before the board said its id.
std::optional<SwarmObservation> swarmObservationOf(const NeighbourSample &sample, double rangeSigmaM,
                                                   double bearingSigmaRad);

/// Every board's estimates, in host-time order, into one SwarmEstimator,
/// solved every updateIntervalS of host time.
class SwarmFeed {
public:
    explicit SwarmFeed(const SwarmFeedSettings &settings);

    /// Takes a sample; the poses of the update it completes, else none.
    std::vector<SwarmPose> add(const NeighbourSample &sample);

    /// At the end of the estimates: the update of those after the last
    /// update (at the last one's time), else none.
    std::vector<SwarmPose> finish();

    const SwarmFeedSettings &settings() const { return m_settings; }
    const SwarmEstimator &estimator() const { return m_estimator; }
    std::size_t observations() const { return m_observations; }
    /// The reference board reported an estimate or was seen by a board.
    bool referenceSeen() const { return m_referenceSeen; }

private:
    SwarmFeedSettings m_settings;
    SwarmEstimator m_estimator;
    std::optional<double> m_nextUpdateS;
    std::optional<double> m_lastUnsolvedS; ///< the newest estimate no update has covered
    std::size_t m_observations = 0;
    bool m_referenceSeen = false;
};

} // namespace reloki
