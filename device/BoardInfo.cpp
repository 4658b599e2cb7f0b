#include "BoardInfo.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <system_error>

namespace reloki {

namespace {

using Json = nlohmann::ordered_json;

/// A float from the wire as the shortest decimal that reads back as it
/// (0.1f as 0.1, not 0.10000000149011612).
Json shortestDecimal(float value)
{
    if (!std::isfinite(value))
        return nullptr;
    char text[32];
    const auto [end, error] = std::to_chars(text, text + sizeof text, value);
    if (error != std::errc())
        return static_cast<double>(value);
    double widened = 0.0;
    std::from_chars(text, end, widened);
    return widened;
}

Json exactValue(float value) { return static_cast<double>(value); }

/// The one description of a board_info as JSON, in the schema's order,
/// after whatever `object` already holds.
void appendBoardInfo(Json &object, const proto::BoardInfo &info, Json (*number)(float))
{
    Json positions = Json::array();
    for (const auto &antenna : info.antennaPositionsMm)
        positions.push_back(Json::array({number(antenna[0]), number(antenna[1]), number(antenna[2])}));
    object["board_id"] = info.boardId;
    object["usb_serial"] = info.usbSerial;
    object["firmware"] = firmwareText(info);
    object["protocol_version"] = proto::protocolVersionText(info.protocolVersion);
    object["array_kind"] = std::string(proto::arrayKindName(info.arrayKind));
    object["antenna_positions_mm"] = std::move(positions);
    object["channel"] = info.channel;
}

/// Recordings have always held Qt's JSON (keys sorted, numbers as Qt
/// writes them); the same values through QJsonValue keep every byte.
QJsonValue qtValue(const Json &value)
{
    switch (value.type()) {
    case Json::value_t::object: {
        QJsonObject object;
        for (const auto &[key, member] : value.items())
            object.insert(QString::fromStdString(key), qtValue(member));
        return object;
    }
    case Json::value_t::array: {
        QJsonArray array;
        for (const Json &element : value)
            array.append(qtValue(element));
        return array;
    }
    case Json::value_t::string:
        return QString::fromStdString(value.get_ref<const std::string &>());
    case Json::value_t::boolean:
        return value.get<bool>();
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
        return value.get<qint64>();
    case Json::value_t::number_float:
        return value.get<double>();
    case Json::value_t::null:
    case Json::value_t::binary:
    case Json::value_t::discarded:
        break;
    }
    return QJsonValue::Null;
}

} // namespace

std::string firmwareText(const proto::BoardInfo &info)
{
    return std::to_string(info.firmwareVersion[0]) + '.' + std::to_string(info.firmwareVersion[1]) + '.' +
           std::to_string(info.firmwareVersion[2]);
}

ArrayKind arrayKindOf(proto::ArrayKindCode code)
{
    switch (code) {
    case proto::ArrayKindCode::Rta:
        return ArrayKind::Rta;
    case proto::ArrayKindCode::Orthogonal:
        return ArrayKind::Orthogonal;
    case proto::ArrayKindCode::Custom:
        break;
    }
    return ArrayKind::Custom;
}

proto::ArrayKindCode arrayKindCodeOf(ArrayKind kind)
{
    switch (kind) {
    case ArrayKind::Rta:
        return proto::ArrayKindCode::Rta;
    case ArrayKind::Orthogonal:
        return proto::ArrayKindCode::Orthogonal;
    case ArrayKind::Custom:
        break;
    }
    return proto::ArrayKindCode::Custom;
}

Result<Carrier> boardCarrier(const proto::BoardInfo &info)
{
    const std::optional<Carrier> carrier = Carrier::forChannel(info.channel);
    if (!carrier)
        return Error{"channel " + std::to_string(info.channel) + " is not a UWB channel the station knows"};
    return *carrier;
}

Result<std::int32_t> radioChannelIndex(const proto::BoardInfo &info)
{
    const Result<Carrier> carrier = boardCarrier(info);
    if (!carrier)
        return Error{carrier.error()};
    return std::int32_t{carrier->channel == 9 ? 1 : 0};
}

ArrayGeometry::Positions boardPositions(const proto::BoardInfo &info)
{
    ArrayGeometry::Positions positions;
    for (std::size_t n = 0; n < positions.size(); ++n)
        for (std::size_t axis = 0; axis < 3; ++axis)
            positions[n](static_cast<Eigen::Index>(axis)) = info.antennaPositionsMm[n][axis] / 1000.0;
    return positions;
}

Result<ArrayGeometry> boardArray(const proto::BoardInfo &info)
{
    const Result<Carrier> carrier = boardCarrier(info);
    if (!carrier)
        return Error{carrier.error()};
    return ArrayGeometry::fromPositions(boardPositions(info), *carrier, arrayKindOf(info.arrayKind));
}

std::string boardInfoRecordingJson(const proto::BoardInfo &info)
{
    Json object = Json::object();
    appendBoardInfo(object, info, exactValue);
    return QJsonDocument(qtValue(object).toObject()).toJson(QJsonDocument::Compact).toStdString();
}

Result<proto::BoardInfo> boardInfoFromRecordingJson(const std::string &json)
{
    const Json object = Json::parse(json, nullptr, false);
    if (!object.is_object())
        return Error{"a board_info row is not a JSON object"};
    const auto wrong = [](const char *key, const char *what) {
        return Error{std::string("a board_info row's ") + key + " is not " + what};
    };
    const auto integer = [&](const char *key, std::int64_t max) -> std::optional<std::int64_t> {
        const auto found = object.find(key);
        if (found == object.end() || !found->is_number_integer() || found->get<std::int64_t>() < 0 ||
            found->get<std::int64_t>() > max)
            return std::nullopt;
        return found->get<std::int64_t>();
    };
    const auto text = [&](const char *key) -> std::optional<std::string> {
        const auto found = object.find(key);
        if (found == object.end() || !found->is_string())
            return std::nullopt;
        return found->get<std::string>();
    };
    proto::BoardInfo info;
    const std::optional<std::int64_t> boardId = integer("board_id", 65535);
    if (!boardId)
        return wrong("board_id", "an id of 0..65535");
    info.boardId = static_cast<std::uint16_t>(*boardId);
    const std::optional<std::int64_t> channel = integer("channel", 255);
    if (!channel)
        return wrong("channel", "a channel number");
    info.channel = static_cast<std::uint8_t>(*channel);
    const std::optional<std::string> serial = text("usb_serial");
    if (!serial)
        return wrong("usb_serial", "a string");
    info.usbSerial = *serial;
    const std::optional<std::string> firmware = text("firmware");
    unsigned major = 0, minor = 0, patch = 0;
    char rest = 0;
    if (!firmware || std::sscanf(firmware->c_str(), "%u.%u.%u%c", &major, &minor, &patch, &rest) != 3 || major > 255 ||
        minor > 255 || patch > 255)
        return wrong("firmware", "major.minor.patch");
    info.firmwareVersion = {static_cast<std::uint8_t>(major), static_cast<std::uint8_t>(minor),
                            static_cast<std::uint8_t>(patch)};
    const std::optional<std::string> protocol = text("protocol_version");
    if (!protocol || std::sscanf(protocol->c_str(), "%u.%u%c", &major, &minor, &rest) != 2 || major > 255 ||
        minor > 255)
        return wrong("protocol_version", "major.minor");
    info.protocolVersion = static_cast<std::uint16_t>(major << 8 | minor);
    const std::optional<std::string> kindName = text("array_kind");
    const std::optional<ArrayKind> kind = kindName ? arrayKindFromName(*kindName) : std::nullopt;
    if (!kind)
        return wrong("array_kind", "rta, orthogonal or custom");
    info.arrayKind = arrayKindCodeOf(*kind);
    const auto positions = object.find("antenna_positions_mm");
    if (positions == object.end() || !positions->is_array() || positions->size() != info.antennaPositionsMm.size())
        return wrong("antenna_positions_mm", "four [x, y, z]");
    for (std::size_t n = 0; n < info.antennaPositionsMm.size(); ++n) {
        const Json &antenna = (*positions)[n];
        if (!antenna.is_array() || antenna.size() != 3)
            return wrong("antenna_positions_mm", "four [x, y, z]");
        for (std::size_t axis = 0; axis < 3; ++axis) {
            const Json &value = antenna[axis];
            if (!value.is_number() && !value.is_null())
                return wrong("antenna_positions_mm", "four [x, y, z]");
            info.antennaPositionsMm[n][axis] =
                value.is_null() ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(value.get<double>());
        }
    }
    return info;
}

std::string boardInfoMessageJson(const proto::BoardInfo &info, std::int64_t hostUs, std::int64_t deviceUs)
{
    Json object{{"host_time_us", hostUs}, {"device_time_us", deviceUs}};
    appendBoardInfo(object, info, shortestDecimal);
    return object.dump();
}

} // namespace reloki
