#include "AccuracyReport.h"

#include "Angles.h"
#include "BearingBound.h"
#include "BearingEstimator.h"
#include "Direction.h"
#include "MeasurementModel.h"
#include "MlBearingEstimator.h"
#include "SimulatedReadings.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace reloki {

namespace {

double percentile(const std::vector<double> &sorted, double fraction)
{
    if (sorted.empty())
        return std::numeric_limits<double>::quiet_NaN();
    const double position = fraction * static_cast<double>(sorted.size() - 1);
    const auto below = static_cast<std::size_t>(std::floor(position));
    const std::size_t above = std::min(below + 1, sorted.size() - 1);
    const double weight = position - static_cast<double>(below);
    return sorted[below] + weight * (sorted[above] - sorted[below]);
}

// The radius within which a fraction of the mixture of N(0, C_i) falls,
// by bisection on the mixture's distribution function.
double mixtureQuantile(const std::vector<Eigen::Matrix2d> &covariances, double fraction)
{
    double high = 0.0;
    for (const Eigen::Matrix2d &covariance : covariances)
        high = std::max(high, std::sqrt(covariance.trace()));
    high *= 5.0; // P(|x| > 5 sqrt(trace)) < exp(-12.5): beyond any quantile asked for
    double low = 0.0;
    for (int iteration = 0; iteration < 50 && high - low > 1e-9 * high; ++iteration) {
        const double middle = 0.5 * (low + high);
        double within = 0.0;
        for (const Eigen::Matrix2d &covariance : covariances)
            within += probabilityWithin(covariance, middle);
        if (within / static_cast<double>(covariances.size()) < fraction)
            low = middle;
        else
            high = middle;
    }
    return 0.5 * (low + high);
}

struct BoundFigures {
    double medianDeg = 0.0;
    double p90Deg = 0.0;
    double p99Deg = 0.0;
};

template <typename Estimator>
MethodAccuracy measure(AccuracyMethod method, const Estimator &estimator, const std::vector<PhaseReading> &readings,
                       const BoundFigures &bound)
{
    std::vector<double> errorsDeg;
    errorsDeg.reserve(readings.size());
    for (const PhaseReading &reading : readings) {
        const BearingEstimate estimate = estimator.estimate(reading.phases);
        if (estimate.hasBearing())
            errorsDeg.push_back(radToDeg(greatCircleAngle(estimate.direction, reading.truth)));
    }
    std::sort(errorsDeg.begin(), errorsDeg.end());
    MethodAccuracy figures;
    figures.method = method;
    figures.readings = readings.size();
    figures.withBearing = errorsDeg.size();
    figures.medianDeg = percentile(errorsDeg, 0.5);
    figures.p90Deg = percentile(errorsDeg, 0.9);
    figures.p99Deg = percentile(errorsDeg, 0.99);
    figures.noBearingRate =
        static_cast<double>(readings.size() - errorsDeg.size()) / static_cast<double>(readings.size());
    figures.crlbMedianDeg = bound.medianDeg;
    figures.crlbP90Deg = bound.p90Deg;
    figures.crlbP99Deg = bound.p99Deg;
    return figures;
}

nlohmann::json number(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr); }

} // namespace

std::string_view accuracyMethodName(AccuracyMethod method)
{
    switch (method) {
    case AccuracyMethod::Paper:
        return "paper";
    case AccuracyMethod::Exact:
        return "exact";
    case AccuracyMethod::Ml:
        break;
    }
    return "ml";
}

std::optional<AccuracyMethod> accuracyMethodFromName(std::string_view name)
{
    for (const AccuracyMethod method : {AccuracyMethod::Paper, AccuracyMethod::Exact, AccuracyMethod::Ml}) {
        if (accuracyMethodName(method) == name)
            return method;
    }
    return std::nullopt;
}

Result<std::vector<MethodAccuracy>> computeAccuracy(const ArrayGeometry &geometry, const AccuracyRequest &request)
{
    if (!std::isfinite(request.phaseNoiseRad) || request.phaseNoiseRad < 0.0)
        return Error{"the phase noise must be a finite number >= 0"};
    if (request.directions == 0)
        return Error{"the number of directions must be at least 1"};
    if (request.methods.empty())
        return Error{"no method to measure"};

    PortableRandom random(request.seed);
    const std::vector<PhaseReading> readings =
        simulatePhaseReadings(geometry, request.directions, request.phaseNoiseRad, random);
    std::vector<double> boundMediansDeg(request.directions);
    std::vector<Eigen::Matrix2d> boundCovariances(request.directions);
    for (std::size_t i = 0; i < readings.size(); ++i) {
        const BearingBound bound = bearingBound(geometry, readings[i].truth, request.phaseNoiseRad);
        boundMediansDeg[i] = radToDeg(bound.medianErrorRad);
        boundCovariances[i] = bound.tangentCovariance;
    }
    std::sort(boundMediansDeg.begin(), boundMediansDeg.end());
    BoundFigures bound;
    bound.medianDeg = percentile(boundMediansDeg, 0.5);
    bound.p90Deg = radToDeg(mixtureQuantile(boundCovariances, 0.9));
    bound.p99Deg = radToDeg(mixtureQuantile(boundCovariances, 0.99));

    std::vector<MethodAccuracy> figures;
    for (const AccuracyMethod method : request.methods) {
        EstimatorConfig config;
        if (method == AccuracyMethod::Ml) {
            MlOptions options;
            if (request.phaseNoiseRad > 0.0)
                options.phaseNoiseRad = request.phaseNoiseRad;
            figures.push_back(measure(method, MlBearingEstimator(geometry, config, options), readings, bound));
        } else {
            config.incidence = method == AccuracyMethod::Paper ? IncidenceModel::Paper : IncidenceModel::Exact;
            figures.push_back(measure(method, BearingEstimator(geometry, config), readings, bound));
        }
    }
    return figures;
}

std::string accuracyJson(const std::vector<MethodAccuracy> &figures)
{
    nlohmann::json object = nlohmann::json::object();
    for (const MethodAccuracy &method : figures) {
        object[std::string(accuracyMethodName(method.method))] = {
            {"median_deg", number(method.medianDeg)},
            {"p90_deg", number(method.p90Deg)},
            {"p99_deg", number(method.p99Deg)},
            {"no_bearing_rate", number(method.noBearingRate)},
            {"crlb_median_deg", number(method.crlbMedianDeg)},
            {"crlb_p90_deg", number(method.crlbP90Deg)},
            {"crlb_p99_deg", number(method.crlbP99Deg)},
        };
    }
    return object.dump();
}

} // namespace reloki
