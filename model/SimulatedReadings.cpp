#include "SimulatedReadings.h"

#include "Angles.h"
#include "Direction.h"
#include "MeasurementModel.h"

#include <algorithm>
#include <cmath>

namespace reloki {

double PortableRandom::normal()
{
    if (m_haveSpare) {
        m_haveSpare = false;
        return m_spare;
    }
    const double radius = std::sqrt(-2.0 * std::log(1.0 - uniform())); // 1 - u: never log(0)
    const double angle = 2.0 * kPi * uniform();
    m_spare = radius * std::sin(angle);
    m_haveSpare = true;
    return radius * std::cos(angle);
}

std::vector<PhaseReading> simulatePhaseReadings(const ArrayGeometry &geometry, std::size_t count, double phaseNoiseRad,
                                                PortableRandom &random)
{
    std::vector<PhaseReading> readings(count);
    for (PhaseReading &reading : readings) {
        // Uniform on the sphere: z uniform in [-1, 1], azimuth uniform.
        const double z = random.uniform(-1.0, 1.0);
        const double azimuth = random.uniform(-kPi, kPi);
        const double horizontal = std::sqrt(std::max(0.0, 1.0 - z * z));
        reading.truth = Eigen::Vector3d(horizontal * std::cos(azimuth), horizontal * std::sin(azimuth), z);
        reading.phases = idealPhasesOfArrival(geometry, reading.truth, random.uniform(-kPi, kPi));
        for (double &phase : reading.phases)
            phase += phaseNoiseRad * random.normal();
    }
    return readings;
}

std::vector<SweepReading> simulateSweepReadings(const std::vector<SweepCellTruth> &cells, int readingsPerCell,
                                                double directionNoiseDeg, double rangeNoiseM, PortableRandom &random)
{
    std::vector<SweepReading> readings;
    readings.reserve(cells.size() * static_cast<std::size_t>(std::max(0, readingsPerCell)));
    for (const SweepCellTruth &cell : cells)
        for (int k = 0; k < readingsPerCell; ++k) {
            if (k % 20 == 19) {
                readings.push_back({cell, std::nullopt});
                continue;
            }
            const Eigen::Vector3d u = directionFromAzEl(degToRad(cell.panDeg + directionNoiseDeg * random.normal()),
                                                        degToRad(cell.tiltDeg + directionNoiseDeg * random.normal()));
            readings.push_back({cell, (cell.rangeM + rangeNoiseM * random.normal()) * u});
        }
    return readings;
}

} // namespace reloki
