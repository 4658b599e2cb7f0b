#pragma once

#include "ArrayGeometry.h"
#include "Result.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace reloki {

/// The estimators `reloki accuracy` compares.
enum class AccuracyMethod { Paper, Exact, Ml };

/// "paper", "exact", "ml": the names of the command line and the JSON keys.
std::string_view accuracyMethodName(AccuracyMethod method);
std::optional<AccuracyMethod> accuracyMethodFromName(std::string_view name);

struct AccuracyRequest {
    std::vector<AccuracyMethod> methods{AccuracyMethod::Paper, AccuracyMethod::Exact, AccuracyMethod::Ml};
    double phaseNoiseRad = 0.0; ///< per antenna, standard deviation
    std::size_t directions = 10000;
    std::uint64_t seed = 1;
};

/// One method's figures over the same simulated readings as the others.
struct MethodAccuracy {
    AccuracyMethod method = AccuracyMethod::Paper;
    std::size_t readings = 0;
    std::size_t withBearing = 0;
    /// Great-circle error over the readings with a bearing (status Ok),
    /// degrees; NaN when none has one. Percentiles interpolate linearly
    /// between order statistics.
    double medianDeg = 0.0;
    double p90Deg = 0.0;
    double p99Deg = 0.0;
    /// Readings with any status but Ok (Ambiguous included) over all.
    double noBearingRate = 0.0;
    /// Median over the readings of the bound's median error (BearingBound).
    double crlbMedianDeg = 0.0;
    /// The 90th and 99th percentiles of the error an efficient unbiased
    /// estimator would make over these readings: of the mixture of the
    /// readings' bound Gaussians (the same for every method).
    double crlbP90Deg = 0.0;
    double crlbP99Deg = 0.0;
};

/// N directions uniform on the sphere; per antenna the ideal phase, a
/// common phase uniform in [-pi, pi) and independent Gaussian noise; no
/// distortion, no biases. Each method estimates the same readings (the ML
/// assumes the true noise). Deterministic for a seed on any platform: a
/// mt19937_64 with its own uniform and normal transforms.
Result<std::vector<MethodAccuracy>> computeAccuracy(const ArrayGeometry &geometry, const AccuracyRequest &request);

/// One line of the report's JSON: {"paper": {"median_deg": ..., ...}, ...}
/// with median_deg, p90_deg, p99_deg, no_bearing_rate, crlb_median_deg,
/// crlb_p90_deg and crlb_p99_deg per method; a NaN figure is null.
std::string accuracyJson(const std::vector<MethodAccuracy> &figures);

} // namespace reloki
