#include "SwarmFeed.h"

namespace reloki {

std::optional<SwarmObservation> swarmObservationOf(const NeighbourSample &sample, double rangeSigmaM,
                                                   double bearingSigmaRad)
{
    if (!sample.hasBearing() || sample.boardId == 0 || !(sample.rangeM > 0.0))
        return std::nullopt;
    SwarmObservation observation;
    observation.hostTimeS = static_cast<double>(sample.hostTimeUs) / 1e6;
    observation.observerId = sample.boardId;
    observation.targetId = sample.neighbourId;
    observation.positionM = sample.rangeM * sample.station.direction;
    observation.covariance = positionCovariance(sample.rangeM, rangeSigmaM, sample.station.direction,
                                                sample.station.covariance, bearingSigmaRad);
    return observation;
}

SwarmFeed::SwarmFeed(const SwarmFeedSettings &settings) : m_settings(settings), m_estimator(settings.estimator) {}

std::vector<SwarmPose> SwarmFeed::add(const NeighbourSample &sample)
{
    const double timeS = static_cast<double>(sample.hostTimeUs) / 1e6;
    std::vector<SwarmPose> poses;
    // Samples of every board come interleaved; an update covers those before it.
    if (m_nextUpdateS && timeS >= *m_nextUpdateS) {
        poses = m_estimator.solve(*m_nextUpdateS);
        m_lastUnsolvedS.reset();
        while (*m_nextUpdateS <= timeS)
            *m_nextUpdateS += m_settings.updateIntervalS;
    }
    const std::uint16_t reference = m_settings.estimator.referenceBoardId;
    if (const std::optional<SwarmObservation> observation =
            swarmObservationOf(sample, m_settings.rangeSigmaM, m_settings.bearingSigmaRad);
        observation && m_estimator.add(*observation)) {
        ++m_observations;
        m_lastUnsolvedS = timeS;
        m_referenceSeen = m_referenceSeen || observation->observerId == reference || observation->targetId == reference;
        if (!m_nextUpdateS)
            m_nextUpdateS = timeS + m_settings.updateIntervalS;
    }
    return poses;
}

std::vector<SwarmPose> SwarmFeed::finish()
{
    if (!m_lastUnsolvedS)
        return {};
    const double timeS = *m_lastUnsolvedS;
    m_lastUnsolvedS.reset();
    return m_estimator.solve(timeS);
}

} // namespace reloki
