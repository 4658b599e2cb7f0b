#include "BiasCalibration.h"

#include "Angles.h"

#include <cmath>

namespace reloki {

std::array<double, kPairCount> calibrateBiases(const ArrayGeometry &geometry,
                                               std::span<const CalibrationReading> readings)
{
    const double k = geometry.carrier().wavenumber();
    std::array<double, kPairCount> sumCos{};
    std::array<double, kPairCount> sumSin{};
    for (const CalibrationReading &reading : readings) {
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            const AntennaPair &ids = kAntennaPairs[pair];
            const double raw = reading.phaseOfArrivalRad[ids.n] - reading.phaseOfArrivalRad[ids.o];
            const double ideal =
                k * geometry.baselines().row(static_cast<Eigen::Index>(pair)).dot(reading.trueDirection);
            sumCos[pair] += std::cos(raw - ideal);
            sumSin[pair] += std::sin(raw - ideal);
        }
    }
    std::array<double, kPairCount> bias{};
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        if (sumCos[pair] != 0.0 || sumSin[pair] != 0.0)
            bias[pair] = wrapAngle(-std::atan2(sumSin[pair], sumCos[pair]));
    }
    return bias;
}

} // namespace reloki
