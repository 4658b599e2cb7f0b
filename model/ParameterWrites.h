#pragma once

#include "ConfigFile.h"
#include "ParameterSchema.h"

#include <string>
#include <utility>
#include <vector>

namespace reloki {

/// One value to write, already parsed and validated.
struct ParameterWrite {
    const ParameterSpec *spec = nullptr;
    ParameterValue value;
};

/// What a user asked to write, each NAME VALUE read against the board's
/// schema: the writes in the order given, or every problem found.
struct TypedParameterWrites {
    std::vector<ParameterWrite> writes;
    /// One sentence each: an unknown or repeated name, a read-only
    /// parameter, a value that does not parse or lies outside the limits
    /// (the limits in the unit the user typed).
    std::vector<std::string> problems;
};

/// Reads NAME VALUE pairs typed in display units (`reloki config set`).
/// Everything is checked before anything is written: a half-applied
/// request is worse than a refused one, so a caller writes only when no
/// problem was found.
TypedParameterWrites parseParameterWrites(const std::vector<std::pair<std::string, std::string>> &typed);

/// All or nothing: the writes of computed values (a calibration's), or
/// the first value the schema refuses. A value beyond the schema's limits
/// means the setup, not the board, is off.
Result<std::vector<ParameterWrite>>
checkedParameterWrites(const std::vector<std::pair<std::string, ParameterValue>> &values);

/// What applying a file writes: each changed writable parameter of the
/// diff, to the file's value, in the diff's (name) order.
std::vector<ParameterWrite> changedParameterWrites(const ConfigDiff &diff);

} // namespace reloki
