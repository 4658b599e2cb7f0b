#pragma once

#include "EstimationSettings.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace reloki {

enum class ConfigIssueSeverity : std::uint8_t {
    Error,   ///< the board cannot work this way: refuse the configuration
    Warning, ///< it works, but probably not as meant
};

/// One finding of checkConfig: what is wrong, and which parameters take
/// part, so that an editor can mark them and a command can tell whether
/// its request touched them.
struct ConfigIssue {
    ConfigIssueSeverity severity = ConfigIssueSeverity::Error;
    /// The parameters involved, in schema order.
    std::vector<std::string> parameters;
    /// One sentence for people; it names the parameters (and the pairs or
    /// antennas) it is about.
    std::string message;

    bool involves(std::string_view name) const;
};

struct ConfigCheckResult {
    std::vector<ConfigIssue> errors;
    std::vector<ConfigIssue> warnings;

    bool hasErrors() const { return !errors.empty(); }
};

/// The checks a whole parameter set must pass beyond each value's own
/// limits, and those limits too. `values` is a full set; a schema name it
/// lacks takes the default. Errors: a value the schema refuses (type,
/// range, e.g. pdoa.threshold_deg outside 90..180 deg); custom antenna
/// positions that coincide or whose baselines do not span 3D (rank < 3);
/// an array whose unambiguous pairs cannot give a bearing at all.
/// Warnings: pairs longer than lambda/2 (ambiguous, never used; the
/// warning names them), a parameter the schema does not know, the paper
/// incidence model on an array it does not describe, a CSMA backoff
/// minimum above the maximum, SFD correction or raw I/Q reporting off,
/// custom positions that would be invalid while array.kind does not use
/// them.
ConfigCheckResult checkConfig(const ParameterValues &values);

} // namespace reloki
