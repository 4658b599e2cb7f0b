#pragma once

#include "ArrayGeometry.h"
#include "BearingEstimator.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace reloki {

/// One calibration reading: the phase of arrival per antenna (radians, SFD
/// removed) and the known true direction of the source (unit vector, board
/// frame); where the powers were reported, the reading's first-path gap
/// (firstPathGapDb in CorrectionTable.h), which the correction table learns.
struct CalibrationReading {
    std::array<double, kAntennaCount> phaseOfArrivalRad{};
    Eigen::Vector3d trueDirection = Eigen::Vector3d::UnitX();
    std::optional<double> firstPathGapDb;
};

/// Per-pair biases (radians, pair order) that minimise the wrapped squared
/// error against the ideal differences k b_no . u: the circular mean
/// bias_no = -arg(sum_m exp(i (raw_no(m) - k b_no . u_m))), wrapped to
/// (-pi, pi]. Zero for an empty set of readings.
std::array<double, kPairCount> calibrateBiases(const ArrayGeometry &geometry,
                                               std::span<const CalibrationReading> readings);

/// The `fraction` (0..1) quantile of `values`, interpolating linearly
/// between neighbouring order statistics (0.5: the median). NaN for none.
double quantile(std::vector<double> values, double fraction);

/// How far the bearings of a set of readings are from their true
/// directions (great-circle angle). A reading without a bearing counts as
/// 180 deg, so that a setting which loses bearings cannot look better.
struct BearingErrorSummary {
    std::size_t readings = 0;
    std::size_t withoutBearing = 0;
    double medianDeg = 0.0; ///< NaN for no readings
    double p90Deg = 0.0;    ///< NaN for no readings
};

/// The bearing error of `readings` estimated with `config` on `geometry`:
/// run once with the board's biases and once with calibrated ones to show
/// the before and after of a calibration on the same readings.
BearingErrorSummary bearingErrors(const ArrayGeometry &geometry, const EstimatorConfig &config,
                                  std::span<const CalibrationReading> readings);

/// One TWR range measured at a known distance.
struct RangeReading {
    double measuredM = 0.0; ///< as reported: twr.range_offset_m already added
    double trueM = 0.0;
};

struct RangeOffsetCalibration {
    std::size_t readings = 0;
    /// The twr.range_offset_m that makes the median error zero.
    double offsetM = 0.0;
    double medianErrorBeforeM = 0.0; ///< measured - true, with the current offset
    double medianErrorAfterM = 0.0;  ///< with offsetM
    double p90AbsErrorBeforeM = 0.0; ///< 90th percentile of |measured - true|
    double p90AbsErrorAfterM = 0.0;
};

/// The range offset for readings taken with `currentOffsetM` in force:
/// currentOffsetM - median(measured - true). The median, not the mean,
/// because late-path detections add rare errors of a metre or more that
/// would drag a mean. Offset = current and NaN statistics for no readings.
RangeOffsetCalibration calibrateRangeOffset(std::span<const RangeReading> readings, double currentOffsetM);

} // namespace reloki
