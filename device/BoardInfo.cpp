#include "BoardInfo.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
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

std::string boardInfoMessageJson(const proto::BoardInfo &info, std::int64_t hostUs, std::int64_t deviceUs)
{
    Json object{{"host_time_us", hostUs}, {"device_time_us", deviceUs}};
    appendBoardInfo(object, info, shortestDecimal);
    return object.dump();
}

} // namespace reloki
