#include "CalibrationResult.h"

#include "Angles.h"
#include "ParameterSchema.h"

#include <cmath>

namespace reloki {

namespace {

// Dividing by the power of ten gives the double nearest the decimal, which
// prints as written.
double roundToDecimals(double value, int decimals)
{
    const double scale = std::pow(10.0, decimals);
    return std::round(value * scale) / scale;
}

} // namespace

CalibrationResult computeCalibration(const CalibrationCollector &collector, const EstimationSettings &settings,
                                     const ParameterValues &boardValues)
{
    using Outcome = CalibrationCollector::Outcome;
    CalibrationResult result;
    result.neighbour = collector.neighbour().value_or(0);
    result.fromSweep = !collector.options().fixedPose.has_value();
    result.readings = collector.kept();
    result.cellsUsed = collector.cellsUsed();
    result.warmUpDiscarded = collector.count(Outcome::WarmUp);
    result.withoutMeasurement = collector.count(Outcome::NoMeasurement);
    if (collector.calibratesBiases()) {
        const std::vector<CalibrationReading> &readings = collector.directionReadings();
        BiasCalibrationResult biases;
        biases.nowRad = settings.estimator.biasRad;
        EstimatorConfig calibrated = settings.estimator;
        calibrated.biasRad = calibrateBiases(settings.geometry, readings);
        biases.calibratedRad = calibrated.biasRad;
        biases.before = bearingErrors(settings.geometry, settings.estimator, readings);
        biases.after = bearingErrors(settings.geometry, calibrated, readings);
        result.biases = biases;
    }
    if (collector.calibratesRange()) {
        const std::optional<ParameterValue> current = parameterOrDefault(boardValues, "twr.range_offset_m");
        result.rangeOffsetNowM = current && std::holds_alternative<double>(*current) ? std::get<double>(*current) : 0.0;
        result.range = calibrateRangeOffset(collector.rangeReadings(), result.rangeOffsetNowM);
    }
    return result;
}

std::vector<std::pair<std::string, ParameterValue>> calibrationWrites(const CalibrationResult &result)
{
    std::vector<std::pair<std::string, ParameterValue>> writes;
    if (result.biases) {
        for (std::size_t pair = 0; pair < kPairCount; ++pair)
            writes.emplace_back(biasParameterName(pair),
                                roundToDecimals(radToDeg(result.biases->calibratedRad[pair]), 2));
    }
    if (result.range)
        writes.emplace_back("twr.range_offset_m", roundToDecimals(result.range->offsetM, 4));
    return writes;
}

} // namespace reloki
