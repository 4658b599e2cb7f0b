#include "NeighbourTracks.h"

namespace reloki {

NeighbourTracks::NeighbourTracks(const TrackerConfig &config, double rangeSigmaM, double bearingSigmaRad)
    : m_config(config), m_rangeSigmaM(rangeSigmaM), m_bearingSigmaRad(bearingSigmaRad)
{}

void NeighbourTracks::apply(NeighbourSample &sample)
{
    if (sample.newSegment)
        reset(); // the board's clock starts again
    auto [it, added] = m_trackers.try_emplace(sample.neighbourId, m_config);
    NeighbourTracker &tracker = it->second;
    const auto timeUs = static_cast<std::int64_t>(sample.deviceTimeUs);
    if (!sample.hasBearing()) {
        sample.track = tracker.predict(timeUs);
        sample.trackOutcome = TrackOutcome::Rejected;
        return;
    }
    // The default bearing error, plus the ML estimate's own covariance (zero from the others).
    const Eigen::Matrix3d covariance = positionCovariance(sample.rangeM, m_rangeSigmaM, sample.station.direction,
                                                          sample.station.covariance, m_bearingSigmaRad);
    const TrackUpdate update = tracker.update(timeUs, sample.position, covariance);
    sample.trackOutcome = update.outcome;
    if (update.outcome == TrackOutcome::Rejected)
        sample.track = tracker.predict(timeUs);
    else
        sample.track = update.state;
}

void NeighbourTracks::reset() { m_trackers.clear(); }

} // namespace reloki
