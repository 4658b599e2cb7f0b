#pragma once

#include "BiasCalibration.h"
#include "CalibrationCollector.h"
#include "EstimationSettings.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace reloki {

/// The per-pair biases a calibration found and what they do to the
/// bearing error on the readings they came from.
struct BiasCalibrationResult {
    std::array<double, kPairCount> nowRad{};        ///< the biases in force while the readings were taken
    std::array<double, kPairCount> calibratedRad{}; ///< the circular-mean biases
    BearingErrorSummary before;                     ///< with nowRad
    BearingErrorSummary after;                      ///< with calibratedRad, same readings
};

/// Everything one calibration computed from a complete collector: what the
/// command line prints and the station's wizard shows.
struct CalibrationResult {
    std::uint16_t neighbour = 0;
    bool fromSweep = false;    ///< poses from cell markers (else a fixed pose)
    std::size_t readings = 0;  ///< kept
    std::size_t cellsUsed = 0; ///< sweep cells that gave a kept reading
    std::size_t warmUpDiscarded = 0;
    std::size_t withoutMeasurement = 0; ///< skipped: a phase or the range missing
    std::optional<BiasCalibrationResult> biases;
    std::optional<RangeOffsetCalibration> range;
    double rangeOffsetNowM = 0.0; ///< twr.range_offset_m while the readings were taken
};

/// Computes the biases (when the poses give directions), the bearing error
/// before and after on the same readings, and the range offset (when they
/// give distances). `settings`: the board's array and estimator with the
/// biases in force; `boardValues`: its parameters (twr.range_offset_m).
CalibrationResult computeCalibration(const CalibrationCollector &collector, const EstimationSettings &settings,
                                     const ParameterValues &boardValues);

/// The parameters to write for `result`, in pair order then the range
/// offset, rounded finer than any calibration can tell apart yet short
/// enough to read: 0.01 deg for the biases (pdoa.bias_*_deg), 0.1 mm for
/// twr.range_offset_m.
std::vector<std::pair<std::string, ParameterValue>> calibrationWrites(const CalibrationResult &result);

} // namespace reloki
