#pragma once

#include "ArrayGeometry.h"
#include "EstimationSettings.h"
#include "OutputFile.h"
#include "ParameterSchema.h"
#include "Result.h"

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace reloki {

/// A board configuration file (docs/file-formats.md): the parameters in
/// their stored units, which board and firmware they came from, and the
/// array they describe.
struct ConfigFile {
    std::int32_t schemaVersion = ParameterSchema::kVersion;
    std::optional<std::int32_t> boardId; ///< nullopt: written offline
    std::string firmware;                ///< "1.2.0"; empty when unknown
    std::string arrayKind;               ///< the name of array.kind; empty when unknown
    /// Schema parameters, each validated against its spec. A file may hold
    /// only some of them.
    ParameterValues parameters;
    /// Parameters the schema does not know, kept aside as their JSON text
    /// (a newer firmware's file): reported and never written.
    std::map<std::string, std::string, std::less<>> unknownParameters;
    /// The antenna positions in metres, as `reloki estimate` reads them.
    /// Derived from the parameters; informative, never applied.
    std::optional<ArrayGeometry::Positions> array;
    /// Non-fatal findings of loading (unknown parameters, unknown keys).
    std::vector<std::string> warnings;
};

/// A file for the given board values: metadata as given, the array section
/// derived from the values (omitted when they do not make a valid array).
/// Values of names the schema does not know go to unknownParameters.
ConfigFile makeConfigFile(const ParameterValues &values, std::optional<std::int32_t> boardId, std::string firmware);
/// Why each of a board's values that its schema parameter's type or limits
/// refuse does not fit, in name order (names the schema does not know
/// are makeConfigFile's unknownParameters).
std::vector<std::string> schemaMisfits(const ParameterValues &values);

/// The file's JSON text: keys sorted, one parameter per line, reals as the
/// shortest text that reads back as the same double, enums by name.
std::string formatConfigJson(const ConfigFile &file);

/// Parses and validates a config file's text. The error lists every
/// problem, one per line: malformed or truncated JSON (with its position),
/// another schema version, a missing schema_version, values of the wrong
/// type or out of range (naming the parameter, its limits and the value).
/// Unknown parameters are not an error: they land in unknownParameters.
Result<ConfigFile> parseConfigJson(std::string_view text);

/// readTextFile (size-bounded) then parseConfigJson; errors name the path.
Result<ConfigFile> loadConfigFile(const std::string &path);
/// Writes formatConfigJson to `path` as an OutputFile under `rules` (a
/// temporary file renamed into place). Nullopt on success.
std::optional<Error> saveConfigFile(const ConfigFile &file, const std::string &path, const OutputRules &rules = {});

enum class ConfigDiffState : std::uint8_t {
    Unchanged, ///< same value on both sides
    Changed,   ///< differs and is writable: apply writes it
    ReadOnly,  ///< differs but the parameter is read-only: never written
    Unknown,   ///< the schema (or the board) does not know it: never written
    Missing,   ///< on the current side only; the target leaves it alone
};

std::string_view configDiffStateName(ConfigDiffState state);

struct ConfigDiffEntry {
    std::string name;
    ConfigDiffState state = ConfigDiffState::Unchanged;
    /// As a user reads them (display units, enum names); empty when absent.
    std::string currentText;
    std::string targetText;
    /// The target's value for a schema parameter (what apply writes).
    std::optional<ParameterValue> target;
    /// Unknown entries: whether the two sides hold different text.
    bool differs = false;
};

/// A comparison of what is (the board, or file A) with what is wanted (a
/// file, or file B), one entry per parameter in name order.
struct ConfigDiff {
    std::vector<ConfigDiffEntry> entries;
    std::size_t changed = 0;
    std::size_t unchanged = 0;
    std::size_t readOnly = 0;
    std::size_t unknown = 0;
    std::size_t missing = 0;

    /// True when anything differs (changed, read-only, missing, or an
    /// unknown parameter whose text differs).
    bool anyDifference() const;
};

/// The board's values against a file: a file parameter the board does not
/// report is Unknown, a board parameter the file omits is Missing.
ConfigDiff diffConfig(const ParameterValues &board, const ConfigFile &file);
/// File A against file B, both ways (a parameter only in A is Missing,
/// only in B is Changed or Unknown).
ConfigDiff diffConfigFiles(const ConfigFile &a, const ConfigFile &b);

/// What says that a file was made on another board than the one it goes
/// to, one sentence each naming the file as `name`: another board id or
/// firmware than the board's (nullopt: the board did not say), another
/// parameter schema version than the board's board.schema_version.
std::vector<std::string> configFileMismatches(const ConfigFile &file, const std::string &name,
                                              std::optional<std::int32_t> boardId,
                                              const std::optional<std::string> &firmware,
                                              const ParameterValues &boardValues);
/// Two files of different boards or firmware, one sentence each.
std::vector<std::string> configFilesMismatches(const ConfigFile &a, const ConfigFile &b);

} // namespace reloki
