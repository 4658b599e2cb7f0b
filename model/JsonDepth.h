#pragma once

// Parsing a JSON text whose nesting is bounded: the parser itself is
// iterative, but printing or walking a parsed value recurses once per
// level, so a file of 500,000 '[' would overflow the stack later. Every
// JSON file the station reads comes through here, which also refuses a
// key given twice in one object. Private to model/ (nlohmann_json is not
// part of its interface).

#include "Result.h"

#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace reloki {

/// Deepest nesting of lists and objects a file may have (a config file
/// needs 4).
inline constexpr int kMaxJsonDepth = 64;

/// Thrown by parseJsonBounded for a text it refuses although the library
/// would take it: nested deeper than kMaxJsonDepth, or an object naming a
/// key twice (the library keeps the last one silently, so a file saying
/// "schema_version" twice would be read as whichever came last).
struct JsonRefused {
    std::string reason;
    const std::string &message() const { return reason; }
};

/// nlohmann::json::parse, refusing (JsonRefused) any nesting deeper than
/// kMaxJsonDepth and any duplicate key before the value is built.
inline nlohmann::json parseJsonBounded(std::string_view text)
{
    std::vector<std::set<std::string>> keysOfOpenObjects;
    return nlohmann::json::parse(
        text.begin(), text.end(),
        [&keysOfOpenObjects](int depth, nlohmann::json::parse_event_t event, nlohmann::json &parsed) {
            if (depth > kMaxJsonDepth)
                throw JsonRefused{"nested deeper than " + std::to_string(kMaxJsonDepth) + " levels"};
            switch (event) {
            case nlohmann::json::parse_event_t::object_start:
                keysOfOpenObjects.emplace_back();
                break;
            case nlohmann::json::parse_event_t::object_end:
                keysOfOpenObjects.pop_back();
                break;
            case nlohmann::json::parse_event_t::key:
                if (!keysOfOpenObjects.back().insert(parsed.get<std::string>()).second)
                    throw JsonRefused{"the key \"" + parsed.get<std::string>() + "\" appears twice in one object"};
                break;
            default:
                break;
            }
            return true;
        });
}

/// The library's message without its "[json.exception.parse_error.101] " tag.
inline std::string jsonLibraryMessage(const nlohmann::json::exception &error)
{
    std::string what = error.what();
    if (const std::size_t end = what.find("] "); what.rfind("[json.exception", 0) == 0 && end != std::string::npos)
        what = what.substr(end + 2);
    return what;
}

/// parseJsonBounded with every failure as one sentence: truncated or
/// malformed JSON (with its byte), nesting too deep for a `kindOfFile`
/// ("config file"), a number beyond a double.
inline Result<nlohmann::json> parseJsonDocument(std::string_view text, std::string_view kindOfFile)
{
    try {
        return parseJsonBounded(text);
    } catch (const nlohmann::json::parse_error &error) {
        const std::string what = jsonLibraryMessage(error);
        if (error.byte >= text.size())
            return Error{"truncated JSON: the text ends at byte " + std::to_string(text.size()) + " (" + what + ")"};
        return Error{"malformed JSON at byte " + std::to_string(error.byte) + ": " + what};
    } catch (const JsonRefused &refused) {
        return Error{"malformed " + std::string(kindOfFile) + ": " + refused.message()};
    } catch (const nlohmann::json::exception &error) {
        // Not a parse_error: a number beyond a double (1e400) is out_of_range.
        return Error{"malformed JSON: " + jsonLibraryMessage(error)};
    }
}

} // namespace reloki
