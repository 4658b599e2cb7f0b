#pragma once

#include "ArrayGeometry.h"
#include "BearingEstimator.h"
#include "ParameterSchema.h"
#include "Result.h"

#include <map>
#include <string>

namespace reloki {

/// Parameter values by name; names missing from the map take the schema
/// default.
using ParameterValues = std::map<std::string, ParameterValue, std::less<>>;

/// What a board's parameters decide about its bearing estimate: the
/// carrier, the array and the estimator settings. The simulated board and
/// the station's recomputation both derive it here, so they agree.
struct EstimationSettings {
    ArrayGeometry geometry;
    EstimatorConfig estimator;
};

/// From parameter values (radio.channel, array.*, pdoa.*). Errors name the
/// parameter when a value does not fit or the geometry is refused.
Result<EstimationSettings> estimationSettingsFromParameters(const ParameterValues &values);

/// The value of `name` in `values`, or its schema default (nullopt for a
/// name the schema does not know).
std::optional<ParameterValue> parameterOrDefault(const ParameterValues &values, std::string_view name);

} // namespace reloki
