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

/// What a finding means for a request to write some parameters to a board.
enum class ConfigRequestFinding : std::uint8_t {
    Refusing,    ///< an error involving a requested parameter: write nothing
    PreExisting, ///< an error the board has already and the request does not touch
    Warning,     ///< a warning involving a requested parameter
};

struct ConfigRequestIssue {
    ConfigRequestFinding finding = ConfigRequestFinding::Refusing;
    ConfigIssue issue;
};

struct ConfigRequestCheck {
    /// The errors in checkConfig's order, then the warnings that involve a
    /// requested parameter; a warning the request does not touch is left
    /// out (it is the board's, not this request's).
    std::vector<ConfigRequestIssue> issues;

    bool refused() const;
};

/// checkConfig of the board's values with `requested` written over them,
/// each finding classified against the requested names: a request is
/// refused only for an error it takes part in, so a board that already
/// has a problem can still be repaired one parameter at a time.
ConfigRequestCheck checkConfigRequest(const ParameterValues &board, const ParameterValues &requested);

} // namespace reloki
