#pragma once

// Parsing a JSON text whose nesting is bounded: the parser itself is
// iterative, but printing or walking a parsed value recurses once per
// level, so a file of 500,000 '[' would overflow the stack later. Private
// to model/ (nlohmann_json is not part of its interface).

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace reloki {

/// Deepest nesting of lists and objects a file may have (a config file
/// needs 4).
inline constexpr int kMaxJsonDepth = 64;

/// Thrown by parseJsonBounded for a text nested deeper than kMaxJsonDepth.
struct JsonTooDeep {
    std::string message() const { return "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels"; }
};

/// nlohmann::json::parse, refusing (JsonTooDeep) any nesting deeper than
/// kMaxJsonDepth before the value is built.
inline nlohmann::json parseJsonBounded(std::string_view text)
{
    return nlohmann::json::parse(text.begin(), text.end(),
                                 [](int depth, nlohmann::json::parse_event_t, nlohmann::json &) {
                                     if (depth > kMaxJsonDepth)
                                         throw JsonTooDeep{};
                                     return true;
                                 });
}

} // namespace reloki
