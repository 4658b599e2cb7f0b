#include "CalibrationCollector.h"

#include "Direction.h"

#include <algorithm>
#include <cmath>

namespace reloki {

CalibrationCollector::CalibrationCollector(CalibrationCollectorOptions options)
    : m_options(std::move(options)), m_pose(m_options.fixedPose), m_neighbour(m_options.neighbour)
{
    m_directionReadings.reserve(m_options.readings);
    m_rangeReadings.reserve(m_options.readings);
}

bool CalibrationCollector::calibratesBiases() const
{
    return m_options.fixedPose ? m_options.fixedPose->direction.has_value() : true;
}

bool CalibrationCollector::calibratesRange() const
{
    return m_options.fixedPose ? m_options.fixedPose->distanceM.has_value() : true;
}

bool CalibrationCollector::cellMarker(double panRad, double tiltRad, double trueRangeM)
{
    if (m_options.fixedPose)
        return false;
    m_pose = CalibrationPose{directionFromAzEl(panRad, tiltRad), trueRangeM};
    ++m_cells;
    m_cellUsed = false;
    return true;
}

CalibrationCollector::Outcome CalibrationCollector::reading(std::uint16_t sourceId,
                                                            const std::array<double, kAntennaCount> &phaseOfArrivalRad,
                                                            std::optional<double> rangeM)
{
    const Outcome outcome = classify(sourceId, phaseOfArrivalRad, rangeM);
    ++m_counts[static_cast<std::size_t>(outcome)];
    return outcome;
}

CalibrationCollector::Outcome CalibrationCollector::classify(std::uint16_t sourceId,
                                                             const std::array<double, kAntennaCount> &phases,
                                                             std::optional<double> rangeM)
{
    if (complete())
        return Outcome::Complete;
    if (!m_pose)
        return Outcome::NoPose;
    if (m_neighbour && sourceId != *m_neighbour)
        return m_options.neighbour ? Outcome::OtherNeighbour : Outcome::SecondNeighbour;

    const bool needsPhases = m_pose->direction.has_value();
    const bool needsRange = m_pose->distanceM.has_value();
    const bool havePhases = std::all_of(phases.begin(), phases.end(), [](double p) { return std::isfinite(p); });
    const bool haveRange = rangeM && std::isfinite(*rangeM);
    if ((needsPhases && !havePhases) || (needsRange && !haveRange))
        return Outcome::NoMeasurement;

    // The first neighbour heard at a known pose is the one placed there.
    m_neighbour = sourceId;
    if (m_warmedUp < m_options.warmUp) {
        ++m_warmedUp;
        return Outcome::WarmUp;
    }
    if (needsPhases)
        m_directionReadings.push_back(CalibrationReading{phases, *m_pose->direction, std::nullopt});
    if (needsRange)
        m_rangeReadings.push_back(RangeReading{*rangeM, *m_pose->distanceM});
    ++m_kept;
    if (!m_cellUsed) {
        m_cellUsed = true;
        ++m_cellsUsed;
    }
    return Outcome::Kept;
}

} // namespace reloki
