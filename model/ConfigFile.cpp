#include "ConfigFile.h"

#include "ArrayFile.h"
#include "EstimateCsv.h"
#include "JsonDepth.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <system_error>

namespace reloki {

namespace {

constexpr std::string_view kTopLevelKeys[] = {"array",    "array_kind", "board_id",
                                              "firmware", "parameters", "schema_version"};

std::string jsonString(const std::string &text) { return nlohmann::json(text).dump(); }

// A wire value as JSON, by its own type (for values the schema cannot name).
std::string wireJson(const ParameterValue &value)
{
    if (const auto *i = std::get_if<std::int32_t>(&value))
        return std::to_string(*i);
    if (const auto *d = std::get_if<double>(&value))
        return formatNumber(*d);
    return std::get<bool>(value) ? "true" : "false";
}

// Enums by name; everything else as its wire value, in the stored unit, so
// that a file reads back to exactly what the board holds.
std::string valueJson(const ParameterSpec &spec, const ParameterValue &value)
{
    if (spec.type == ParameterType::Enum) {
        const auto *index = std::get_if<std::int32_t>(&value);
        if (index && *index >= 0 && static_cast<std::size_t>(*index) < spec.enumValues.size())
            return jsonString(spec.enumValues[static_cast<std::size_t>(*index)]);
    }
    return wireJson(value);
}

std::string limitsText(const ParameterSpec &spec)
{
    std::string text = formatNumber(spec.minimum) + ".." + formatNumber(spec.maximum);
    return spec.unit.empty() ? text : text + " " + spec.unit;
}

std::string enumNames(const ParameterSpec &spec)
{
    std::string text;
    for (const std::string &name : spec.enumValues)
        text += (text.empty() ? "\"" : ", \"") + name + "\"";
    return text;
}

std::string jsonKind(const nlohmann::json &value)
{
    if (value.is_string())
        return "a string";
    if (value.is_boolean())
        return "a boolean";
    if (value.is_number_integer())
        return "an integer";
    if (value.is_number())
        return "a real number";
    if (value.is_null())
        return "null";
    if (value.is_array())
        return "a list";
    return "an object";
}

// One file value as the spec's wire value, or why it does not fit.
Result<ParameterValue> fileValue(const ParameterSpec &spec, const nlohmann::json &json)
{
    const std::string got = ", got " + jsonKind(json) + " (" + json.dump() + ")";
    switch (spec.type) {
    case ParameterType::Bool:
        if (!json.is_boolean())
            return Error{spec.name + ": wrong type: takes true or false" + got};
        return ParameterValue{json.get<bool>()};
    case ParameterType::Enum: {
        // Names only: an enum such as radio.channel has names that look like
        // numbers ("5", "9"), so an index would be ambiguous.
        if (!json.is_string())
            return Error{spec.name + ": wrong type: takes one of " + enumNames(spec) + got};
        const std::string name = json.get<std::string>();
        for (std::size_t i = 0; i < spec.enumValues.size(); ++i) {
            if (spec.enumValues[i] == name)
                return ParameterValue{static_cast<std::int32_t>(i)};
        }
        return Error{spec.name + ": out of range: must be one of " + enumNames(spec) + ", got \"" + name + "\""};
    }
    case ParameterType::Int: {
        if (!json.is_number_integer())
            return Error{spec.name + ": wrong type: takes an integer" + got};
        // Out of int32 is out of range before it can be a wire value.
        if (json.is_number_unsigned() ? json.get<std::uint64_t>() > std::numeric_limits<std::int32_t>::max()
                                      : (json.get<std::int64_t>() > std::numeric_limits<std::int32_t>::max() ||
                                         json.get<std::int64_t>() < std::numeric_limits<std::int32_t>::min()))
            return Error{spec.name + ": out of range: must be within " + limitsText(spec) + ", got " + json.dump()};
        return ParameterValue{static_cast<std::int32_t>(json.get<std::int64_t>())};
    }
    case ParameterType::Real:
        break;
    }
    if (!json.is_number())
        return Error{spec.name + ": wrong type: takes a number in " + (spec.unit.empty() ? "no unit" : spec.unit) +
                     got};
    return ParameterValue{json.get<double>()};
}

std::string joinLines(const std::vector<std::string> &lines)
{
    std::string text;
    for (const std::string &line : lines)
        text += (text.empty() ? "" : "\n") + line;
    return text;
}

// Equal as the board keeps them: reals within the precision of a 32-bit
// float (the tolerance of ParameterClient's read-back verification, so a
// value that verified does not show as changed).
bool sameValue(const ParameterValue &a, const ParameterValue &b)
{
    if (a.index() != b.index())
        return false;
    if (const auto *x = std::get_if<double>(&a)) {
        const double y = std::get<double>(b);
        return std::abs(*x - y) <= 1e-6 * std::max(1.0, std::abs(*x));
    }
    return a == b;
}

std::string displayText(const ParameterSpec &spec, const ParameterValue &value)
{
    return ParameterSchema::formatValue(spec, value);
}

// What one side holds for `name`, as a user reads it ("" when absent).
std::string sideText(const ParameterSpec *spec, const ParameterValues &known,
                     const std::map<std::string, std::string, std::less<>> &unknown, const std::string &name)
{
    if (const auto found = known.find(name); found != known.end())
        return spec ? displayText(*spec, found->second) : wireJson(found->second);
    if (const auto found = unknown.find(name); found != unknown.end())
        return found->second;
    return {};
}

void count(ConfigDiff &diff, ConfigDiffState state)
{
    switch (state) {
    case ConfigDiffState::Unchanged:
        ++diff.unchanged;
        break;
    case ConfigDiffState::Changed:
        ++diff.changed;
        break;
    case ConfigDiffState::ReadOnly:
        ++diff.readOnly;
        break;
    case ConfigDiffState::Unknown:
        ++diff.unknown;
        break;
    case ConfigDiffState::Missing:
        ++diff.missing;
        break;
    }
}

// The one comparison behind both diffs. `currentIsBoard`: a schema
// parameter the current side lacks is one the board does not know.
ConfigDiff diffSides(const ParameterValues &current,
                     const std::map<std::string, std::string, std::less<>> &currentUnknown, const ConfigFile &target,
                     bool currentIsBoard)
{
    const ParameterSchema &schema = ParameterSchema::board();
    std::set<std::string, std::less<>> names;
    for (const auto &[name, value] : current)
        names.insert(name);
    for (const auto &[name, text] : currentUnknown)
        names.insert(name);
    for (const auto &[name, value] : target.parameters)
        names.insert(name);
    for (const auto &[name, text] : target.unknownParameters)
        names.insert(name);

    ConfigDiff diff;
    for (const std::string &name : names) {
        const ParameterSpec *spec = schema.find(name);
        ConfigDiffEntry entry;
        entry.name = name;
        entry.currentText = sideText(spec, current, currentUnknown, name);
        entry.targetText = sideText(spec, target.parameters, target.unknownParameters, name);
        const auto currentValue = current.find(name);
        const auto targetValue = target.parameters.find(name);
        const bool inCurrent = currentValue != current.end() || currentUnknown.contains(name);
        const bool inTarget = targetValue != target.parameters.end() || target.unknownParameters.contains(name);
        if (!inTarget) {
            entry.state = ConfigDiffState::Missing;
        } else if (!spec || (currentIsBoard && currentValue == current.end())) {
            entry.state = ConfigDiffState::Unknown;
            entry.differs = entry.currentText != entry.targetText || !inCurrent;
        } else {
            entry.target = targetValue->second;
            if (currentValue != current.end() && sameValue(currentValue->second, targetValue->second))
                entry.state = ConfigDiffState::Unchanged;
            else
                entry.state = spec->readOnly ? ConfigDiffState::ReadOnly : ConfigDiffState::Changed;
        }
        count(diff, entry.state);
        diff.entries.push_back(std::move(entry));
    }
    return diff;
}

} // namespace

ConfigFile makeConfigFile(const ParameterValues &values, std::optional<std::int32_t> boardId, std::string firmware)
{
    const ParameterSchema &schema = ParameterSchema::board();
    ConfigFile file;
    file.boardId = boardId;
    file.firmware = std::move(firmware);
    for (const auto &[name, value] : values) {
        if (schema.find(name))
            file.parameters[name] = value;
        else
            file.unknownParameters[name] = wireJson(value);
    }
    if (const ParameterSpec *kind = schema.find("array.kind")) {
        if (const auto found = values.find("array.kind"); found != values.end())
            file.arrayKind = ParameterSchema::formatValue(*kind, found->second);
    }
    const Result<EstimationSettings> settings = estimationSettingsFromParameters(file.parameters);
    if (settings)
        file.array = settings->geometry.positions();
    return file;
}

std::string formatConfigJson(const ConfigFile &file)
{
    const ParameterSchema &schema = ParameterSchema::board();
    // Every name, known or not, in one sorted list: the file diffs cleanly.
    std::map<std::string, std::string, std::less<>> parameters = file.unknownParameters;
    for (const auto &[name, value] : file.parameters) {
        const ParameterSpec *spec = schema.find(name);
        parameters[name] = spec ? valueJson(*spec, value) : wireJson(value);
    }

    std::string out = "{\n";
    if (file.array) {
        out += "  \"array\": {\n    \"positions_m\": [\n";
        for (std::size_t antenna = 0; antenna < kAntennaCount; ++antenna) {
            const Eigen::Vector3d &p = (*file.array)[antenna];
            out += "      [" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ", " + formatNumber(p.z()) + "]";
            out += antenna + 1 < kAntennaCount ? ",\n" : "\n";
        }
        out += "    ]\n  },\n";
    }
    if (!file.arrayKind.empty())
        out += "  \"array_kind\": " + jsonString(file.arrayKind) + ",\n";
    out += "  \"board_id\": " + (file.boardId ? std::to_string(*file.boardId) : std::string("null")) + ",\n";
    if (!file.firmware.empty())
        out += "  \"firmware\": " + jsonString(file.firmware) + ",\n";
    out += "  \"parameters\": {";
    bool first = true;
    for (const auto &[name, json] : parameters) {
        out += first ? "\n" : ",\n";
        out += "    " + jsonString(name) + ": " + json;
        first = false;
    }
    out += parameters.empty() ? "},\n" : "\n  },\n";
    out += "  \"schema_version\": " + std::to_string(file.schemaVersion) + "\n}\n";
    return out;
}

Result<ConfigFile> parseConfigJson(std::string_view text)
{
    Result<nlohmann::json> parsed = parseJsonDocument(text, "config file");
    if (!parsed)
        return Error{parsed.error()};
    const nlohmann::json document = std::move(parsed).value();
    if (!document.is_object())
        return Error{"expected a JSON object with \"schema_version\" and \"parameters\", got " + jsonKind(document)};

    ConfigFile file;
    std::vector<std::string> problems;

    // The version first: a file of another schema is refused as a whole,
    // since its names and limits may mean something else.
    const auto version = document.find("schema_version");
    if (version == document.end())
        return Error{"missing \"schema_version\" (this station reads schema version " +
                     std::to_string(ParameterSchema::kVersion) + ")"};
    if (!version->is_number_integer())
        return Error{"\"schema_version\" must be an integer, got " + version->dump()};
    if (version->get<std::int64_t>() != ParameterSchema::kVersion)
        return Error{"the file is for parameter schema version " + version->dump() + "; this station reads version " +
                     std::to_string(ParameterSchema::kVersion)};

    for (const auto &[key, value] : document.items()) {
        bool known = false;
        for (const std::string_view k : kTopLevelKeys)
            known = known || key == k;
        if (!known)
            file.warnings.push_back("ignored the unknown key \"" + key + "\"");
    }

    if (const auto id = document.find("board_id"); id != document.end() && !id->is_null()) {
        if (!id->is_number_integer() || id->get<std::int64_t>() < 0 || id->get<std::int64_t>() > 65535)
            problems.push_back("\"board_id\" must be an integer 0..65535 or null, got " + id->dump());
        else
            file.boardId = static_cast<std::int32_t>(id->get<std::int64_t>());
    }
    if (const auto firmware = document.find("firmware"); firmware != document.end()) {
        if (!firmware->is_string())
            problems.push_back("\"firmware\" must be a string such as \"1.2.0\", got " + firmware->dump());
        else
            file.firmware = firmware->get<std::string>();
    }
    if (const auto kind = document.find("array_kind"); kind != document.end()) {
        if (!kind->is_string())
            problems.push_back("\"array_kind\" must be a string, got " + kind->dump());
        else
            file.arrayKind = kind->get<std::string>();
    }

    const ParameterSchema &schema = ParameterSchema::board();
    const auto parameters = document.find("parameters");
    if (parameters == document.end()) {
        problems.push_back("missing \"parameters\"");
    } else if (!parameters->is_object()) {
        problems.push_back("\"parameters\" must be an object of name: value, got " + jsonKind(*parameters));
    } else {
        for (const auto &[name, json] : parameters->items()) {
            const ParameterSpec *spec = schema.find(name);
            if (!spec) {
                file.unknownParameters[name] = json.dump();
                continue;
            }
            Result<ParameterValue> value = fileValue(*spec, json);
            if (!value) {
                problems.push_back(value.error());
                continue;
            }
            if (const std::optional<ParameterError> refused = ParameterSchema::validateValue(*spec, *value)) {
                // The schema's message starts with the name; keep one.
                std::string detail = refused->message;
                if (detail.rfind(spec->name + " ", 0) == 0)
                    detail = detail.substr(spec->name.size() + 1);
                problems.push_back(spec->name + ": out of range: " + detail);
                continue;
            }
            file.parameters[name] = *value;
        }
    }
    if (!file.unknownParameters.empty()) {
        std::string names;
        for (const auto &[name, json] : file.unknownParameters)
            names += (names.empty() ? "" : ", ") + name;
        file.warnings.push_back(std::to_string(file.unknownParameters.size()) +
                                " parameter(s) not in the schema, kept aside and never written: " + names);
    }

    if (const auto array = document.find("array"); array != document.end()) {
        // The same reader as `reloki estimate --array`, so both agree.
        Result<ArrayGeometry::Positions> positions = parsePositionsJson(array->dump());
        if (!positions)
            problems.push_back("\"array\": " + positions.error());
        else
            file.array = *positions;
    }
    if (!file.arrayKind.empty()) {
        if (const auto kind = file.parameters.find("array.kind"); kind != file.parameters.end()) {
            const std::string named = ParameterSchema::formatValue(*schema.find("array.kind"), kind->second);
            if (named != file.arrayKind)
                file.warnings.push_back("\"array_kind\" is \"" + file.arrayKind + "\" but array.kind is \"" + named +
                                        "\"; the parameter is what is applied");
        }
    }

    if (!problems.empty())
        return Error{joinLines(problems)};
    return file;
}

Result<ConfigFile> loadConfigFile(const std::string &path)
{
    Result<std::string> text = readTextFile(path);
    if (!text)
        return Error{text.error()};
    Result<ConfigFile> file = parseConfigJson(*text);
    if (!file)
        return Error{path + ": " + file.error()};
    return file;
}

std::optional<Error> saveConfigFile(const ConfigFile &file, const std::string &path, const OutputRules &rules)
{
    return writeWholeFile(path, formatConfigJson(file), rules);
}

std::string_view configDiffStateName(ConfigDiffState state)
{
    switch (state) {
    case ConfigDiffState::Unchanged:
        return "unchanged";
    case ConfigDiffState::Changed:
        return "changed";
    case ConfigDiffState::ReadOnly:
        return "read-only";
    case ConfigDiffState::Unknown:
        return "unknown";
    case ConfigDiffState::Missing:
        break;
    }
    return "missing";
}

bool ConfigDiff::anyDifference() const
{
    for (const ConfigDiffEntry &entry : entries) {
        if (entry.state == ConfigDiffState::Changed || entry.state == ConfigDiffState::ReadOnly ||
            entry.state == ConfigDiffState::Missing || (entry.state == ConfigDiffState::Unknown && entry.differs))
            return true;
    }
    return false;
}

ConfigDiff diffConfig(const ParameterValues &board, const ConfigFile &file) { return diffSides(board, {}, file, true); }

ConfigDiff diffConfigFiles(const ConfigFile &a, const ConfigFile &b)
{
    return diffSides(a.parameters, a.unknownParameters, b, false);
}

std::vector<std::string> schemaMisfits(const ParameterValues &values)
{
    std::vector<std::string> misfits;
    for (const auto &[name, value] : values) {
        if (const ParameterSpec *spec = ParameterSchema::board().find(name)) {
            if (const std::optional<ParameterError> refused = ParameterSchema::validateValue(*spec, value))
                misfits.push_back(refused->message);
        }
    }
    return misfits;
}

std::vector<std::string> configFileMismatches(const ConfigFile &file, const std::string &name,
                                              std::optional<std::int32_t> boardId,
                                              const std::optional<std::string> &firmware,
                                              const ParameterValues &boardValues)
{
    std::vector<std::string> found;
    if (boardId && file.boardId && *file.boardId != *boardId)
        found.push_back(name + " is for board " + std::to_string(*file.boardId) + "; this is board " +
                        std::to_string(*boardId));
    if (firmware && !file.firmware.empty() && file.firmware != *firmware)
        found.push_back(name + " is from firmware " + file.firmware + "; the board runs " + *firmware);
    if (const auto version = boardValues.find("board.schema_version");
        version != boardValues.end() && version->second != ParameterValue{file.schemaVersion})
        found.push_back("the board reports another parameter schema version than the file's " +
                        std::to_string(file.schemaVersion));
    return found;
}

std::vector<std::string> configFilesMismatches(const ConfigFile &a, const ConfigFile &b)
{
    const auto boardText = [](const std::optional<std::int32_t> &id) {
        return id ? std::to_string(*id) : std::string("none");
    };
    const auto firmwareText = [](const std::string &firmware) {
        return firmware.empty() ? std::string("(absent)") : firmware;
    };
    std::vector<std::string> found;
    if (a.boardId != b.boardId)
        found.push_back("the files are for different boards (" + boardText(a.boardId) + " and " + boardText(b.boardId) +
                        ")");
    if (a.firmware != b.firmware)
        found.push_back("the files are from different firmware (" + firmwareText(a.firmware) + " and " +
                        firmwareText(b.firmware) + ")");
    return found;
}

} // namespace reloki
