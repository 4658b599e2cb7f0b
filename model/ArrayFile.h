#pragma once

#include "ArrayGeometry.h"
#include "Result.h"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace reloki {

/// Largest array or config file read (they are a few hundred bytes).
inline constexpr std::size_t kMaxConfigFileBytes = 1 << 20;

/// Reads `{"positions_m": [[x,y,z],[x,y,z],[x,y,z],[x,y,z]]}` (board
/// frame, metres), or the same key inside "array" as a board config file
/// carries it. Other keys are allowed and ignored. The error names what
/// was wrong and where.
Result<ArrayGeometry::Positions> parsePositionsJson(std::string_view text);

/// The array a command line names: "rta" or "orthogonal" built at
/// `spacingFactor`, else the array file at `nameOrPath` (its positions
/// as parsePositionsJson reads them). A file's errors start with its path.
Result<ArrayGeometry> arrayFromNameOrFile(const std::string &nameOrPath, const Carrier &carrier, double spacingFactor);

/// The whole of a small text file, refusing files over `maxBytes`.
Result<std::string> readTextFile(const std::string &path, std::size_t maxBytes = kMaxConfigFileBytes);

} // namespace reloki
