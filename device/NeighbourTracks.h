#pragma once

#include "NeighbourSample.h"
#include "NeighbourTracker.h"

#include <cstdint>
#include <map>

namespace reloki {

/// The filtered tracks of one board's neighbours, in the pipeline thread:
/// a NeighbourTracker per neighbour fed with each sample's position and
/// its covariance (the range noise, the default bearing error, and the
/// estimator's own bearing covariance on top when it gives one: ML), timed
/// by the board's clock. A board that rebooted starts every track afresh.
class NeighbourTracks {
public:
    explicit NeighbourTracks(const TrackerConfig &config = {}, double rangeSigmaM = kDefaultRangeSigmaM,
                             double bearingSigmaRad = kDefaultBearingSigmaRad);

    /// Fills `sample.track` and `sample.trackOutcome`. A sample without a
    /// position leaves the track as it was (predicted to the sample's time
    /// when there is one); a sample whose time went back is rejected.
    void apply(NeighbourSample &sample);
    void reset();

    std::size_t trackCount() const { return m_trackers.size(); }
    /// The tracker's counters of one neighbour (zero for one never tracked).
    TrackCounters counters(std::uint16_t neighbourId) const
    {
        const auto found = m_trackers.find(neighbourId);
        return found == m_trackers.end() ? TrackCounters{} : found->second.counters();
    }

private:
    TrackerConfig m_config;
    double m_rangeSigmaM;
    double m_bearingSigmaRad;
    std::map<std::uint16_t, NeighbourTracker> m_trackers;
};

} // namespace reloki
