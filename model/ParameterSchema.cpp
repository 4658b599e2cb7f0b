#include "ParameterSchema.h"

#include "AntennaPairs.h"
#include "ArrayGeometry.h"
#include "Carrier.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>
#include <utility>

namespace reloki {

namespace {

// One DW1000 device time unit: 1 / (128 * 499.2 MHz), in nanoseconds.
constexpr double kDtuNs = 1.0e9 / (128.0 * 499.2e6);

// Pair (n, o) in the one-based numbering users see, as the name suffix.
constexpr const char *kPairSuffix[kPairCount] = {"21", "32", "13", "41", "42", "43"};
constexpr const char kAxisName[3] = {'x', 'y', 'z'};

std::string formatNumber(double value)
{
    if (std::isnan(value))
        return "nan";
    if (std::isinf(value))
        return value > 0 ? "inf" : "-inf";
    char text[32];
    const auto result = std::to_chars(text, text + sizeof text, value);
    return std::string(text, result.ptr);
}

std::string withUnit(const std::string &number, const std::string &unit)
{
    return unit.empty() ? number : number + " " + unit;
}

std::string describeWireValue(const ParameterValue &value)
{
    if (const auto *i = std::get_if<std::int32_t>(&value))
        return "int32 " + std::to_string(*i);
    if (const auto *d = std::get_if<double>(&value))
        return "real " + formatNumber(*d);
    return std::string("bool ") + (std::get<bool>(value) ? "true" : "false");
}

std::string expectedKind(const ParameterSpec &spec)
{
    switch (spec.type) {
    case ParameterType::Int:
        return "an integer (int32)";
    case ParameterType::Real:
        return "a real number";
    case ParameterType::Bool:
        return "a boolean";
    case ParameterType::Enum:
        break;
    }
    return "an enum index (int32)";
}

std::string enumChoices(const ParameterSpec &spec)
{
    std::string text;
    for (std::size_t i = 0; i < spec.enumValues.size(); ++i) {
        if (i > 0)
            text += ", ";
        text += std::to_string(i) + "=" + spec.enumValues[i];
    }
    return text;
}

// The limits in the stored unit: what the wire carries and what the error
// message must name so that a caller can see why its value was refused.
std::string limitsText(const ParameterSpec &spec)
{
    return formatNumber(spec.minimum) + ".." + withUnit(formatNumber(spec.maximum), spec.unit);
}

std::string lowercase(std::string_view text)
{
    std::string out(text);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

std::string_view trim(std::string_view text)
{
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())))
        text.remove_prefix(1);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
        text.remove_suffix(1);
    return text;
}

std::optional<double> parseNumber(std::string_view text)
{
    text = trim(text);
    if (!text.empty() && text.front() == '+')
        text.remove_prefix(1);
    double value = 0.0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (result.ec != std::errc{} || result.ptr != text.data() + text.size())
        return std::nullopt;
    return value;
}

// The schema, written out once. Helpers keep each row to one readable call.
class SchemaBuilder {
public:
    ParameterSpec &add(std::string name, ParameterType type, ParameterValue defaultValue, std::string description)
    {
        ParameterSpec spec;
        spec.group = name.substr(0, name.find('.'));
        spec.name = std::move(name);
        spec.type = type;
        spec.defaultValue = defaultValue;
        spec.description = std::move(description);
        m_specs.push_back(std::move(spec));
        return m_specs.back();
    }
    ParameterSpec &addInt(std::string name, std::int32_t minimum, std::int32_t maximum, std::int32_t defaultValue,
                          std::string unit, std::string description)
    {
        ParameterSpec &spec = add(std::move(name), ParameterType::Int, defaultValue, std::move(description));
        spec.minimum = minimum;
        spec.maximum = maximum;
        spec.step = 1.0;
        spec.unit = unit;
        spec.displayUnit = std::move(unit);
        return spec;
    }
    ParameterSpec &addReal(std::string name, double minimum, double maximum, double step, double defaultValue,
                           std::string unit, std::string description)
    {
        ParameterSpec &spec = add(std::move(name), ParameterType::Real, defaultValue, std::move(description));
        spec.minimum = minimum;
        spec.maximum = maximum;
        spec.step = step;
        spec.unit = unit;
        spec.displayUnit = std::move(unit);
        return spec;
    }
    ParameterSpec &addBool(std::string name, bool defaultValue, std::string description)
    {
        ParameterSpec &spec = add(std::move(name), ParameterType::Bool, defaultValue, std::move(description));
        spec.minimum = 0;
        spec.maximum = 1;
        return spec;
    }
    ParameterSpec &addEnum(std::string name, std::vector<std::string> values, std::int32_t defaultIndex,
                           std::string description)
    {
        ParameterSpec &spec = add(std::move(name), ParameterType::Enum, defaultIndex, std::move(description));
        spec.minimum = 0;
        spec.maximum = static_cast<double>(values.size()) - 1.0;
        spec.enumValues = std::move(values);
        return spec;
    }

    std::vector<ParameterSpec> take() { return std::move(m_specs); }

private:
    std::vector<ParameterSpec> m_specs;
};

std::vector<ParameterSpec> buildBoardSchema()
{
    SchemaBuilder b;

    b.addInt("board.node_id", 1, 65534, 1, "",
             "Board id: reported in board info and used as the source id of this board's RPPs.")
        .rebootRequired = true;
    {
        ParameterSpec &version = b.addInt("board.schema_version", ParameterSchema::kVersion, ParameterSchema::kVersion,
                                          ParameterSchema::kVersion, "",
                                          "Version of this parameter schema; a station refuses files of another.");
        version.readOnly = true;
    }
    b.addInt("board.health_interval_ms", 100, 10000, 1000, "ms", "Interval between health reports.").step = 100;

    b.addEnum("radio.channel", {"5", "9"}, 0,
              "UWB channel: 5 (6489.6 MHz, DW1000) or 9 (7987.2 MHz, DW3000 class). Sets the carrier wavelength "
              "the bearing is computed with.")
        .rebootRequired = true;
    b.addEnum("radio.prf_mhz", {"16", "64"}, 1, "Pulse repetition frequency in MHz.").rebootRequired = true;
    b.addEnum("radio.data_rate", {"110k", "850k", "6.8M"}, 2, "Data rate in bit/s.").rebootRequired = true;
    b.addEnum("radio.preamble_length", {"64", "128", "256", "512", "1024", "1536", "2048", "4096"}, 1,
              "Preamble length in symbols: longer gives more range and less phase noise, and longer RPPs.")
        .rebootRequired = true;

    b.addEnum("array.kind", {"rta", "orthogonal", "custom"}, 0,
              "Antenna array: rta and orthogonal derive the positions from the spacing factor and the channel; "
              "custom uses array.a1_x_mm .. array.a4_z_mm.");
    b.addReal("array.spacing_factor", 0.5, 1.5, 0.01, kDefaultSpacingFactor, "",
              "Edge length as a fraction of lambda/2 for the rta and orthogonal arrays (the paper: 0.95).");
    {
        const Carrier channel5 = *Carrier::forChannel(5);
        const ArrayGeometry::Positions rta =
            ArrayGeometry::rtaPositions(kDefaultSpacingFactor * channel5.wavelength() / 2.0);
        for (std::size_t antenna = 0; antenna < kAntennaCount; ++antenna) {
            for (std::size_t axis = 0; axis < 3; ++axis) {
                b.addReal(antennaPositionParameterName(antenna, axis), -200.0, 200.0, 0.1,
                          rta[antenna](static_cast<Eigen::Index>(axis)) * 1000.0, "mm",
                          std::string("Antenna A") + std::to_string(antenna + 1) + " " + kAxisName[axis] +
                              " in the board frame (x forward, y left, z up); used when array.kind is custom. "
                              "Defaults: the channel-5 RTA.");
            }
        }
    }
    b.addEnum("array.tx_antenna", {"A1", "A2", "A3", "A4"}, 3,
              "Antenna (and module) used to transmit and for the message and ranging phases.");

    b.addReal("pdoa.threshold_deg", 90.0, 180.0, 1.0, 165.0, "deg",
              "Mask a pair whose |phase difference| exceeds this (the paper: 165 deg).");
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        b.addReal(biasParameterName(pair), -180.0, 180.0, 0.1, 0.0, "deg",
                  "Bias added to the phase difference of pair " + pairLabel(pair) + " before wrapping.");
    b.addEnum("pdoa.incidence_model", {"exact", "paper"}, 0,
              "exact: sin(alpha) = dPhi / (k d); paper: alpha = asin(dPhi / pi) / 0.95 (assumes spacing 0.95).");
    b.addBool("pdoa.sfd_correction", true,
              "Subtract each module's SFD angle from its first-path phase before the board's own bearing.");

    {
        ParameterSpec &delay = b.addInt("twr.antenna_delay", 0, 65535, 16436, "dtu",
                                        "Antenna delay of the ranging module in DW1000 device time units "
                                        "(15.65 ps); each unit too small adds 4.69 mm to the range.");
        delay.displayUnit = "ns";
        delay.displayScale = kDtuNs;
    }
    {
        ParameterSpec &offset =
            b.addReal("twr.range_offset_m", -2.0, 2.0, 0.01, 0.0, "m", "Added to every measured range.");
        offset.displayUnit = "cm";
        offset.displayScale = 100.0;
    }

    b.addInt("rpp.packet_size_bytes", 16, 120, 120, "bytes",
             "Application data per radio packet (802.15.4a: 127-byte payload less header and CRC).");
    b.addInt("rpp.timeout_ms", 5, 1000, 50, "ms",
             "Longest wait for the next phase of an RPP before the transaction is dropped.");

    b.addInt("csma.backoff_min_ms", 0, 100, 2, "ms", "Shortest random backoff when the air is busy.");
    b.addInt("csma.backoff_max_ms", 1, 200, 12, "ms", "Longest random backoff when the air is busy.");

    b.addBool("report.raw_iq", true,
              "Report per-antenna I/Q, SFD angle and first-path data with every RPP (needed to re-estimate "
              "on the station); off sends zeros.");
    b.addBool("report.cir_snapshots", true, "Answer CIR snapshot requests.");

    b.addReal("filter.lowpass_alpha", 0.01, 1.0, 0.01, 1.0, "",
              "Weight of a new bearing in the board's per-neighbour low-pass filter (1: no filtering).");

    return b.take();
}

} // namespace

std::string_view parameterTypeName(ParameterType type)
{
    switch (type) {
    case ParameterType::Int:
        return "int";
    case ParameterType::Real:
        return "real";
    case ParameterType::Bool:
        return "bool";
    case ParameterType::Enum:
        break;
    }
    return "enum";
}

std::size_t ParameterSpec::wireIndex() const
{
    switch (type) {
    case ParameterType::Real:
        return 1;
    case ParameterType::Bool:
        return 2;
    case ParameterType::Int:
    case ParameterType::Enum:
        break;
    }
    return 0;
}

std::string biasParameterName(std::size_t pair) { return std::string("pdoa.bias_") + kPairSuffix[pair] + "_deg"; }

std::string antennaPositionParameterName(std::size_t antenna, std::size_t axis)
{
    return "array.a" + std::to_string(antenna + 1) + "_" + kAxisName[axis] + "_mm";
}

ParameterSchema::ParameterSchema(std::vector<ParameterSpec> specs) : m_specs(std::move(specs)) {}

const ParameterSchema &ParameterSchema::board()
{
    // Immutable once built: a constant table, not shared mutable state.
    static const ParameterSchema schema(buildBoardSchema());
    return schema;
}

const ParameterSpec *ParameterSchema::find(std::string_view name) const
{
    const std::optional<std::size_t> index = indexOf(name);
    return index ? &m_specs[*index] : nullptr;
}

std::optional<std::size_t> ParameterSchema::indexOf(std::string_view name) const
{
    for (std::size_t i = 0; i < m_specs.size(); ++i) {
        if (m_specs[i].name == name)
            return i;
    }
    return std::nullopt;
}

std::optional<ParameterError> ParameterSchema::validate(std::string_view name, const ParameterValue &value) const
{
    const ParameterSpec *spec = find(name);
    if (!spec)
        return ParameterError{ParameterErrorKind::UnknownParameter, "unknown parameter '" + std::string(name) + "'"};
    if (spec->readOnly)
        return ParameterError{ParameterErrorKind::ReadOnly, spec->name + " is read-only"};
    return validateValue(*spec, value);
}

std::optional<ParameterError> ParameterSchema::validateValue(const ParameterSpec &spec, const ParameterValue &value)
{
    if (value.index() != spec.wireIndex()) {
        return ParameterError{ParameterErrorKind::WrongType,
                              spec.name + " takes " + expectedKind(spec) + ", got " + describeWireValue(value)};
    }
    switch (spec.type) {
    case ParameterType::Bool:
        return std::nullopt;
    case ParameterType::Enum: {
        const std::int32_t index = std::get<std::int32_t>(value);
        if (index < 0 || static_cast<std::size_t>(index) >= spec.enumValues.size())
            return ParameterError{ParameterErrorKind::OutOfRange, spec.name + " must be one of " + enumChoices(spec) +
                                                                      ", got " + std::to_string(index)};
        return std::nullopt;
    }
    case ParameterType::Int: {
        const std::int32_t v = std::get<std::int32_t>(value);
        if (v < spec.minimum || v > spec.maximum)
            return ParameterError{ParameterErrorKind::OutOfRange, spec.name + " must be within " + limitsText(spec) +
                                                                      ", got " +
                                                                      withUnit(std::to_string(v), spec.unit)};
        return std::nullopt;
    }
    case ParameterType::Real: {
        const double v = std::get<double>(value);
        // Written as a negated range test so that NaN is refused too.
        if (!std::isfinite(v) || !(v >= spec.minimum && v <= spec.maximum))
            return ParameterError{ParameterErrorKind::OutOfRange, spec.name + " must be within " + limitsText(spec) +
                                                                      ", got " + withUnit(formatNumber(v), spec.unit)};
        return std::nullopt;
    }
    }
    return std::nullopt;
}

std::string ParameterSchema::formatValue(const ParameterSpec &spec, const ParameterValue &value)
{
    if (const auto *b = std::get_if<bool>(&value))
        return *b ? "true" : "false";
    if (spec.type == ParameterType::Enum) {
        const auto *index = std::get_if<std::int32_t>(&value);
        if (index && *index >= 0 && static_cast<std::size_t>(*index) < spec.enumValues.size())
            return spec.enumValues[static_cast<std::size_t>(*index)];
    }
    const double stored =
        std::holds_alternative<double>(value) ? std::get<double>(value) : std::get<std::int32_t>(value);
    if (spec.displayScale == 1.0)
        return withUnit(formatNumber(stored), spec.displayUnit);
    // A scaled value has no short exact form; six digits are what a user reads.
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", stored * spec.displayScale);
    return withUnit(text, spec.displayUnit);
}

Result<ParameterValue> ParameterSchema::parseValue(const ParameterSpec &spec, std::string_view input)
{
    std::string_view text = trim(input);
    const std::string original(text);
    if (!spec.displayUnit.empty() && text.size() > spec.displayUnit.size() &&
        text.substr(text.size() - spec.displayUnit.size()) == spec.displayUnit)
        text = trim(text.substr(0, text.size() - spec.displayUnit.size()));

    switch (spec.type) {
    case ParameterType::Bool: {
        const std::string word = lowercase(text);
        if (word == "true" || word == "on" || word == "1" || word == "yes")
            return ParameterValue{true};
        if (word == "false" || word == "off" || word == "0" || word == "no")
            return ParameterValue{false};
        return Error{spec.name + " takes true or false, got '" + original + "'"};
    }
    case ParameterType::Enum: {
        for (std::size_t i = 0; i < spec.enumValues.size(); ++i) {
            if (lowercase(spec.enumValues[i]) == lowercase(text))
                return ParameterValue{static_cast<std::int32_t>(i)};
        }
        const std::optional<double> number = parseNumber(text);
        if (number && *number >= 0 && *number < static_cast<double>(spec.enumValues.size()) &&
            *number == std::floor(*number))
            return ParameterValue{static_cast<std::int32_t>(*number)};
        return Error{spec.name + " must be one of " + enumChoices(spec) + ", got '" + original + "'"};
    }
    case ParameterType::Int:
    case ParameterType::Real:
        break;
    }
    const std::optional<double> number = parseNumber(text);
    if (!number || !std::isfinite(*number))
        return Error{spec.name + " takes a number in " + spec.displayUnit + ", got '" + original + "'"};
    const double stored = *number / spec.displayScale;
    if (spec.type == ParameterType::Real)
        return ParameterValue{stored};
    const double rounded = std::round(stored);
    // A scaled integer (ns shown for device time units) rounds to the nearest
    // unit; an unscaled one must already be whole.
    if (spec.displayScale == 1.0 && rounded != stored)
        return Error{spec.name + " takes a whole number, got '" + original + "'"};
    if (rounded < -2147483648.0 || rounded > 2147483647.0)
        return Error{spec.name + " must be within " + limitsText(spec) + ", got '" + original + "'"};
    return ParameterValue{static_cast<std::int32_t>(rounded)};
}

std::vector<ParameterValue> ParameterSchema::defaultValues() const
{
    std::vector<ParameterValue> values;
    values.reserve(m_specs.size());
    for (const ParameterSpec &spec : m_specs)
        values.push_back(spec.defaultValue);
    return values;
}

} // namespace reloki
