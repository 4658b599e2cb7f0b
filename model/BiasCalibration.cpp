#include "BiasCalibration.h"

#include "Angles.h"
#include "Direction.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

double quantile(std::vector<double> values, double fraction)
{
    if (values.empty())
        return std::numeric_limits<double>::quiet_NaN();
    std::sort(values.begin(), values.end());
    const double position = std::clamp(fraction, 0.0, 1.0) * static_cast<double>(values.size() - 1);
    const auto below = static_cast<std::size_t>(std::floor(position));
    const std::size_t above = std::min(below + 1, values.size() - 1);
    const double weight = position - static_cast<double>(below);
    return values[below] + weight * (values[above] - values[below]);
}

BearingErrorSummary bearingErrors(const ArrayGeometry &geometry, const EstimatorConfig &config,
                                  std::span<const CalibrationReading> readings)
{
    const BearingEstimator estimator(geometry, config);
    BearingErrorSummary summary;
    std::vector<double> errorsDeg;
    errorsDeg.reserve(readings.size());
    for (const CalibrationReading &reading : readings) {
        const BearingEstimate estimate = estimator.estimate(reading.phaseOfArrivalRad);
        if (estimate.hasBearing()) {
            errorsDeg.push_back(radToDeg(greatCircleAngle(estimate.direction, reading.trueDirection)));
        } else {
            errorsDeg.push_back(180.0);
            ++summary.withoutBearing;
        }
    }
    summary.readings = readings.size();
    summary.medianDeg = quantile(errorsDeg, 0.5);
    summary.p90Deg = quantile(std::move(errorsDeg), 0.9);
    return summary;
}

RangeOffsetCalibration calibrateRangeOffset(std::span<const RangeReading> readings, double currentOffsetM)
{
    std::vector<double> errors;
    errors.reserve(readings.size());
    for (const RangeReading &reading : readings)
        errors.push_back(reading.measuredM - reading.trueM);
    const double medianError = quantile(errors, 0.5);

    RangeOffsetCalibration result;
    result.readings = readings.size();
    result.offsetM = readings.empty() ? currentOffsetM : currentOffsetM - medianError;
    std::vector<double> absBefore;
    std::vector<double> after;
    std::vector<double> absAfter;
    for (double error : errors) {
        absBefore.push_back(std::abs(error));
        after.push_back(error - medianError);
        absAfter.push_back(std::abs(error - medianError));
    }
    result.medianErrorBeforeM = medianError;
    result.medianErrorAfterM = quantile(std::move(after), 0.5);
    result.p90AbsErrorBeforeM = quantile(std::move(absBefore), 0.9);
    result.p90AbsErrorAfterM = quantile(std::move(absAfter), 0.9);
    return result;
}

} // namespace reloki
