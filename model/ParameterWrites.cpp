#include "ParameterWrites.h"

#include <set>

namespace reloki {

namespace {

/// "limits 90 deg to 180 deg": the limits in the display unit.
std::string displayRange(const ParameterSpec &spec)
{
    return "limits " + ParameterSchema::formatValue(spec, ParameterValue{spec.minimum}) + " to " +
           ParameterSchema::formatValue(spec, ParameterValue{spec.maximum});
}

} // namespace

TypedParameterWrites parseParameterWrites(const std::vector<std::pair<std::string, std::string>> &typed)
{
    const ParameterSchema &schema = ParameterSchema::board();
    TypedParameterWrites result;
    std::set<std::string> seen;
    for (const auto &[name, text] : typed) {
        const ParameterSpec *spec = schema.find(name);
        if (!spec) {
            result.problems.push_back("unknown parameter '" + name + "'");
            continue;
        }
        if (!seen.insert(name).second) {
            result.problems.push_back(name + " is given more than once");
            continue;
        }
        if (spec->readOnly) {
            result.problems.push_back(name + " is read-only");
            continue;
        }
        Result<ParameterValue> value = ParameterSchema::parseValue(*spec, text);
        if (!value) {
            // Booleans and enums: the message already lists what is allowed.
            const bool ranged = spec->type != ParameterType::Bool && spec->type != ParameterType::Enum;
            result.problems.push_back(value.error() + (ranged ? " (" + displayRange(*spec) + ")" : std::string()));
            continue;
        }
        if (const std::optional<ParameterError> refused = schema.validate(name, *value)) {
            std::string message = refused->message;
            // The schema names the limits in the stored unit; say them in
            // the unit the user typed too when the two differ.
            if (spec->displayScale != 1.0)
                message += " (" + displayRange(*spec) + ", got " + ParameterSchema::formatValue(*spec, *value) + ")";
            result.problems.push_back(message);
            continue;
        }
        result.writes.push_back(ParameterWrite{spec, *value});
    }
    return result;
}

std::vector<ParameterWrite> changedParameterWrites(const ConfigDiff &diff)
{
    std::vector<ParameterWrite> writes;
    for (const ConfigDiffEntry &entry : diff.entries) {
        if (entry.state == ConfigDiffState::Changed && entry.target)
            writes.push_back(ParameterWrite{ParameterSchema::board().find(entry.name), *entry.target});
    }
    return writes;
}

Result<std::vector<ParameterWrite>>
checkedParameterWrites(const std::vector<std::pair<std::string, ParameterValue>> &values)
{
    const ParameterSchema &schema = ParameterSchema::board();
    std::vector<ParameterWrite> writes;
    for (const auto &[name, value] : values) {
        if (const std::optional<ParameterError> refused = schema.validate(name, value))
            return Error{refused->message};
        writes.push_back(ParameterWrite{schema.find(name), value});
    }
    return writes;
}

} // namespace reloki
