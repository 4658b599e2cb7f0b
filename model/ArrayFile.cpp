#include "ArrayFile.h"

#include "JsonDepth.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <system_error>

namespace reloki {

Result<ArrayGeometry::Positions> parsePositionsJson(std::string_view text)
{
    nlohmann::json document;
    try {
        document = parseJsonBounded(text);
    } catch (const nlohmann::json::parse_error &error) {
        return Error{"not valid JSON: " + std::string{error.what()}};
    } catch (const JsonRefused &refused) {
        return Error{"not an array file: " + refused.message()};
    } catch (const nlohmann::json::exception &error) {
        // Not a parse_error: a number beyond a double (1e400) is out_of_range.
        return Error{"not valid JSON: " + std::string{error.what()}};
    }
    if (!document.is_object())
        return Error{"expected a JSON object with the key \"positions_m\""};
    // A board config file holds the same key inside its "array" object.
    const auto array = document.find("array");
    const nlohmann::json &holder =
        !document.contains("positions_m") && array != document.end() && array->is_object() ? *array : document;
    const auto found = holder.find("positions_m");
    if (found == holder.end())
        return Error{"missing the key \"positions_m\" (at the top, or in \"array\" as a board config file has it)"};
    const nlohmann::json &list = *found;
    if (!list.is_array() || list.size() != kAntennaCount)
        return Error{"\"positions_m\" must be a list of 4 positions [x, y, z] in metres"};

    ArrayGeometry::Positions positions;
    for (std::size_t antenna = 0; antenna < kAntennaCount; ++antenna) {
        const nlohmann::json &point = list[antenna];
        const std::string where =
            "\"positions_m\"[" + std::to_string(antenna) + "] (antenna " + std::to_string(antenna + 1) + ")";
        if (!point.is_array() || point.size() != 3)
            return Error{where + " must be [x, y, z]"};
        for (std::size_t axis = 0; axis < 3; ++axis) {
            if (!point[axis].is_number())
                return Error{where + " holds a value that is not a number"};
            positions[antenna](static_cast<Eigen::Index>(axis)) = point[axis].get<double>();
        }
    }
    return positions;
}

Result<ArrayGeometry> arrayFromNameOrFile(const std::string &nameOrPath, const Carrier &carrier, double spacingFactor)
{
    if (const std::optional<ArrayKind> kind = builtInArrayKind(nameOrPath))
        return ArrayGeometry::builtIn(*kind, carrier, spacingFactor);
    const Result<std::string> text = readTextFile(nameOrPath);
    if (!text)
        return Error{text.error()};
    const Result<ArrayGeometry::Positions> positions = parsePositionsJson(*text);
    if (!positions)
        return Error{nameOrPath + ": " + positions.error()};
    Result<ArrayGeometry> geometry = ArrayGeometry::fromPositions(*positions, carrier);
    if (!geometry)
        return Error{nameOrPath + ": " + geometry.error()};
    return geometry;
}

Result<std::string> readTextFile(const std::string &path, std::size_t maxBytes)
{
    std::ifstream file(path, std::ios::binary);
    if (!file)
        return Error{"cannot open " + path};
    std::string text;
    char buffer[4096];
    while (file.read(buffer, sizeof buffer) || file.gcount() > 0) {
        text.append(buffer, static_cast<std::size_t>(file.gcount()));
        if (text.size() > maxBytes)
            return Error{path + " is larger than " + std::to_string(maxBytes) + " bytes"};
    }
    if (file.bad())
        return Error{"cannot read " + path};
    return text;
}

} // namespace reloki
