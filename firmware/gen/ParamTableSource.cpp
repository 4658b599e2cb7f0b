#include "ParamTableSource.h"

#include "ParameterSchema.h"

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <variant>

namespace reloki {

namespace {

std::string cString(const std::string &text)
{
    std::string out = "\"";
    for (const char c : text) {
        const auto byte = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (byte < 0x20 || byte >= 0x7F) {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\%03o", byte);
            out += escaped;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

// The shortest text that reads back as the same double, always a double
// literal: the table's limits must be the schema's to the last bit.
std::string cDouble(double value)
{
    char text[32];
    const auto result = std::to_chars(text, text + sizeof text, value);
    std::string out(text, result.ptr);
    if (out.find_first_of(".e") == std::string::npos)
        out += ".0";
    return out;
}

std::string int32Value(double value) { return "I32(" + std::to_string(static_cast<std::int32_t>(value)) + ")"; }

std::string limit(const ParameterSpec &spec, double value)
{
    switch (spec.type) {
    case ParameterType::Real:
        return "F64(" + cDouble(value) + ")";
    case ParameterType::Bool:
        return "BOOL(" + std::to_string(static_cast<int>(value)) + ")";
    case ParameterType::Int:
    case ParameterType::Enum:
        break;
    }
    return int32Value(value);
}

std::string wireValue(const ParameterValue &value)
{
    if (const auto *i = std::get_if<std::int32_t>(&value))
        return "I32(" + std::to_string(*i) + ")";
    if (const auto *d = std::get_if<double>(&value))
        return "F64(" + cDouble(*d) + ")";
    return std::string("BOOL(") + (std::get<bool>(value) ? "1" : "0") + ")";
}

std::string typeConstant(ParameterType type)
{
    switch (type) {
    case ParameterType::Int:
        return "RELOKI_PARAM_INT";
    case ParameterType::Real:
        return "RELOKI_PARAM_REAL";
    case ParameterType::Bool:
        return "RELOKI_PARAM_BOOL";
    case ParameterType::Enum:
        break;
    }
    return "RELOKI_PARAM_ENUM";
}

// "radio.prf_mhz" -> "radio_prf_mhz_values": the C name of its enum list.
std::string enumArrayName(const std::string &name)
{
    std::string out;
    for (const char c : name)
        out += (c == '.') ? '_' : c;
    return out + "_values";
}

} // namespace

std::string parameterTableSource(const ParameterSchema &schema)
{
    std::string out;
    out += "/* The board's parameter catalogue, generated from model/ParameterSchema.cpp by\n"
           " * firmware/gen/param_table_main.cpp. Do not edit: regenerate with\n"
           " *   build/dev/firmware/gen/reloki-param-table > firmware/src/reloki_param_table.c\n"
           " * (tests/firmware fails while this file differs from what it prints). */\n"
           "#include \"reloki_params.h\"\n\n"
           "#define I32(v) {RELOKI_VALUE_I32, {.i32 = (v)}}\n"
           "#define F64(v) {RELOKI_VALUE_F64, {.f64 = (v)}}\n"
           "#define BOOL(v) {RELOKI_VALUE_BOOL, {.boolean = (v)}}\n\n";
    for (const ParameterSpec &spec : schema.parameters()) {
        if (spec.type != ParameterType::Enum)
            continue;
        out += "static const char *const " + enumArrayName(spec.name) + "[] = {";
        for (std::size_t i = 0; i < spec.enumValues.size(); ++i)
            out += (i ? ", " : "") + cString(spec.enumValues[i]);
        out += "};\n";
    }
    out += "\n/* name, type, unit, minimum, maximum, step, enum values, enum count, default, read-only,\n"
           " * reboot required */\n"
           "const reloki_param_spec reloki_param_table[] = {\n";
    for (const ParameterSpec &spec : schema.parameters()) {
        const bool isEnum = spec.type == ParameterType::Enum;
        out += "    {" + cString(spec.name) + ", " + typeConstant(spec.type) + ", " + cString(spec.unit) + ", " +
               limit(spec, spec.minimum) + ", " + limit(spec, spec.maximum) + ", " + limit(spec, spec.step) + ", " +
               (isEnum ? enumArrayName(spec.name) : std::string("0")) + ", " + std::to_string(spec.enumValues.size()) +
               ", " + wireValue(spec.defaultValue) + ", " + (spec.readOnly ? "1" : "0") + ", " +
               (spec.rebootRequired ? "1" : "0") + "},\n";
    }
    out += "};\n\n"
           "const uint16_t reloki_param_count = " +
           std::to_string(schema.size()) +
           ";\n"
           "const int32_t reloki_param_schema_version = " +
           std::to_string(ParameterSchema::kVersion) + ";\n";
    return out;
}

} // namespace reloki
