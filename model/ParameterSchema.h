#pragma once

#include "Result.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace reloki {

/// A parameter value as the board stores it and the wire carries it: the
/// same alternatives as proto::ParamWireValue (int32, double, bool), so the
/// two convert without a copy. Enums travel as their int32 index.
using ParameterValue = std::variant<std::int32_t, double, bool>;

enum class ParameterType : std::uint8_t { Int, Real, Bool, Enum };

std::string_view parameterTypeName(ParameterType type);

/// Why a value was refused; maps one to one onto the protocol's Ack codes.
enum class ParameterErrorKind : std::uint8_t { UnknownParameter, WrongType, OutOfRange, ReadOnly };

struct ParameterError {
    ParameterErrorKind kind = ParameterErrorKind::OutOfRange;
    /// Names the parameter, its limits (or the allowed values) and the value.
    std::string message;
};

/// Everything known about one board parameter: enough for an editor to
/// show, validate and explain it without knowing the parameter.
struct ParameterSpec {
    std::string name; ///< dotted, e.g. "pdoa.threshold_deg"
    ParameterType type = ParameterType::Real;
    std::string unit;                    ///< unit of the stored value ("" when unitless)
    std::string displayUnit;             ///< unit an editor shows
    double displayScale = 1.0;           ///< displayed = stored * displayScale
    double minimum = 0.0;                ///< Int and Real; Enum: 0
    double maximum = 0.0;                ///< Int and Real; Enum: count - 1
    double step = 1.0;                   ///< editor increment (Int values must be whole)
    std::vector<std::string> enumValues; ///< Enum only, index = wire value
    ParameterValue defaultValue = 0.0;
    std::string description;
    bool rebootRequired = false; ///< a new value takes effect after a reboot
    bool readOnly = false;
    std::string group; ///< the dotted prefix, e.g. "pdoa"

    /// The wire alternative this parameter uses (Enum: int32).
    std::size_t wireIndex() const;
};

/// The board's parameter set: the single source of truth for names, types,
/// limits and defaults, shared by the simulated board, the config editor,
/// config files and the command line.
class ParameterSchema {
public:
    /// The ReLoki board schema (docs/simulator.md lists it).
    static const ParameterSchema &board();

    /// Bumped whenever a parameter is added, removed or changes meaning.
    static constexpr std::int32_t kVersion = 1;

    std::span<const ParameterSpec> parameters() const { return m_specs; }
    std::size_t size() const { return m_specs.size(); }
    const ParameterSpec &at(std::size_t index) const { return m_specs[index]; }
    const ParameterSpec *find(std::string_view name) const;
    std::optional<std::size_t> indexOf(std::string_view name) const;

    /// Nullopt when `value` may be written to `name`; otherwise why not.
    /// Read-only parameters are refused.
    std::optional<ParameterError> validate(std::string_view name, const ParameterValue &value) const;
    /// The same check against one spec, without the read-only refusal
    /// (a board loading its own defaults or flash).
    static std::optional<ParameterError> validateValue(const ParameterSpec &spec, const ParameterValue &value);

    /// "165 deg", "true", "paper" (enum name): the value as a user reads it,
    /// in the display unit.
    static std::string formatValue(const ParameterSpec &spec, const ParameterValue &value);
    /// Parses what a user typed in the display unit: numbers, true/false,
    /// on/off, 1/0, enum names or indices. Does not check the limits.
    static Result<ParameterValue> parseValue(const ParameterSpec &spec, std::string_view input);

    /// The defaults in schema order.
    std::vector<ParameterValue> defaultValues() const;

private:
    explicit ParameterSchema(std::vector<ParameterSpec> specs);

    std::vector<ParameterSpec> m_specs;
};

/// The names of the six per-pair bias parameters, in pair order.
std::string biasParameterName(std::size_t pair);
/// "array.a1_x_mm" .. "array.a4_z_mm": antenna 0..3, axis 0..2.
std::string antennaPositionParameterName(std::size_t antenna, std::size_t axis);

} // namespace reloki
