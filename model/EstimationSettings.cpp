#include "EstimationSettings.h"

#include "Angles.h"

namespace reloki {

namespace {

std::optional<double> numberOf(const ParameterValues &values, std::string_view name)
{
    const std::optional<ParameterValue> value = parameterOrDefault(values, name);
    if (!value)
        return std::nullopt;
    if (const auto *d = std::get_if<double>(&*value))
        return *d;
    if (const auto *i = std::get_if<std::int32_t>(&*value))
        return static_cast<double>(*i);
    return std::nullopt;
}

std::optional<std::int32_t> indexOf(const ParameterValues &values, std::string_view name)
{
    const std::optional<ParameterValue> value = parameterOrDefault(values, name);
    if (!value)
        return std::nullopt;
    if (const auto *i = std::get_if<std::int32_t>(&*value))
        return *i;
    return std::nullopt;
}

} // namespace

std::optional<ParameterValue> parameterOrDefault(const ParameterValues &values, std::string_view name)
{
    const auto found = values.find(name);
    if (found != values.end())
        return found->second;
    if (const ParameterSpec *spec = ParameterSchema::board().find(name))
        return spec->defaultValue;
    return std::nullopt;
}

Result<EstimationSettings> estimationSettingsFromParameters(const ParameterValues &values)
{
    const std::optional<std::int32_t> channelIndex = indexOf(values, "radio.channel");
    const std::optional<Carrier> carrier = channelIndex == 0   ? Carrier::forChannel(5)
                                           : channelIndex == 1 ? Carrier::forChannel(9)
                                                               : std::nullopt;
    if (!carrier)
        return Error{"radio.channel must be 5 or 9 (index 0 or 1)"};

    const std::optional<std::int32_t> kind = indexOf(values, "array.kind");
    const std::optional<double> spacing = numberOf(values, "array.spacing_factor");
    if (!kind || !spacing)
        return Error{"array.kind and array.spacing_factor must be set"};
    Result<ArrayGeometry> geometry = Error{"array.kind must be rta, orthogonal or custom"};
    if (*kind == 0) {
        geometry = ArrayGeometry::rta(*carrier, *spacing);
    } else if (*kind == 1) {
        geometry = ArrayGeometry::orthogonal(*carrier, *spacing);
    } else if (*kind == 2) {
        ArrayGeometry::Positions positions;
        for (std::size_t antenna = 0; antenna < kAntennaCount; ++antenna) {
            for (std::size_t axis = 0; axis < 3; ++axis) {
                const std::string name = antennaPositionParameterName(antenna, axis);
                const std::optional<double> mm = numberOf(values, name);
                if (!mm)
                    return Error{name + " must be a number"};
                positions[antenna](static_cast<Eigen::Index>(axis)) = *mm / 1000.0;
            }
        }
        geometry = ArrayGeometry::fromPositions(positions, *carrier);
    }
    if (!geometry)
        return Error{"array: " + geometry.error()};

    EstimatorConfig estimator;
    const std::optional<double> threshold = numberOf(values, "pdoa.threshold_deg");
    if (!threshold)
        return Error{"pdoa.threshold_deg must be a number"};
    estimator.thresholdRad = degToRad(*threshold);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const std::string name = biasParameterName(pair);
        const std::optional<double> bias = numberOf(values, name);
        if (!bias)
            return Error{name + " must be a number"};
        estimator.biasRad[pair] = degToRad(*bias);
    }
    const std::optional<std::int32_t> model = indexOf(values, "pdoa.incidence_model");
    if (model != 0 && model != 1)
        return Error{"pdoa.incidence_model must be exact or paper"};
    estimator.incidence = *model == 0 ? IncidenceModel::Exact : IncidenceModel::Paper;
    return EstimationSettings{std::move(geometry).value(), estimator};
}

} // namespace reloki
