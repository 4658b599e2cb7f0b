#include "Messages.h"

#include "BoardInfo.h"
#include "ByteIo.h"

#include <cstdio>

namespace reloki::proto {

namespace {

constexpr std::size_t kMaxAppData = 960; // 8 radio packets of 120 bytes

enum class WireValueTag : std::uint8_t { Int32 = 0, Float64 = 1, Bool = 2 };

void writeValue(ByteWriter &w, const ParamWireValue &value)
{
    if (const auto *i = std::get_if<std::int32_t>(&value)) {
        w.u8(static_cast<std::uint8_t>(WireValueTag::Int32));
        w.i32(*i);
    } else if (const auto *d = std::get_if<double>(&value)) {
        w.u8(static_cast<std::uint8_t>(WireValueTag::Float64));
        w.f64(*d);
    } else {
        w.u8(static_cast<std::uint8_t>(WireValueTag::Bool));
        w.u8(std::get<bool>(value) ? 1 : 0);
    }
}

std::optional<ParamWireValue> readValue(ByteReader &r)
{
    switch (static_cast<WireValueTag>(r.u8())) {
    case WireValueTag::Int32:
        return ParamWireValue{r.i32()};
    case WireValueTag::Float64:
        return ParamWireValue{r.f64()};
    case WireValueTag::Bool: {
        const std::uint8_t b = r.u8();
        if (b > 1)
            return std::nullopt;
        return ParamWireValue{b == 1};
    }
    }
    return std::nullopt;
}

struct Encoder {
    ByteWriter &w;

    void operator()(const BoardInfo &m)
    {
        w.u16(m.boardId);
        w.shortString(m.usbSerial);
        for (std::uint8_t v : m.firmwareVersion)
            w.u8(v);
        w.u16(m.protocolVersion);
        w.u8(static_cast<std::uint8_t>(m.arrayKind));
        for (const auto &p : m.antennaPositionsMm)
            for (float c : p)
                w.f32(c);
        w.u8(m.channel);
    }
    void operator()(const RppReport &m)
    {
        w.u16(m.sourceId);
        w.u16(m.rppSeq);
        w.u8(m.twrOk ? 1 : 0);
        w.f32(m.rangeM);
        for (const AntennaSample &a : m.antennas) {
            w.i16(a.i);
            w.i16(a.q);
            w.f32(a.sfdAngleRad);
            w.u16(a.firstPathIndex);
            w.f32(a.firstPathPowerDbm);
            w.f32(a.rxPowerDbm);
        }
        w.u8(static_cast<std::uint8_t>(m.boardStatus));
        w.u8(m.boardMask);
        w.f32(m.boardAzimuthRad);
        w.f32(m.boardElevationRad);
    }
    void operator()(const AppMessage &m)
    {
        w.u16(m.sourceId);
        w.u16(m.messageId);
        w.u8(m.packetCount);
        w.u16(static_cast<std::uint16_t>(m.data.size()));
        w.bytes(m.data);
    }
    void operator()(const Health &m)
    {
        for (std::uint32_t v : {m.uptimeS, m.rppAttempts, m.failuresInit, m.failuresData, m.failuresRanging,
                                m.failuresBearing, m.csmaBackoffs})
            w.u32(v);
        w.u16(m.queueDepth);
    }
    void operator()(const LogLine &m)
    {
        w.u8(static_cast<std::uint8_t>(m.severity));
        w.shortString(m.text);
    }
    void operator()(const BoardInfoRequest &) {}
    void operator()(const ParamListRequest &) {}
    void operator()(const ParamGet &m) { w.shortString(m.name); }
    void operator()(const ParamSet &m)
    {
        w.shortString(m.name);
        writeValue(w, m.value);
    }
    void operator()(const ParamValue &m)
    {
        w.u16(m.index);
        w.u16(m.count);
        w.shortString(m.name);
        writeValue(w, m.value);
    }
    void operator()(const ParamSave &) {}
    void operator()(const ParamReset &) {}
    void operator()(const Reboot &) {}
    void operator()(const Ack &m)
    {
        w.u8(m.requestType);
        w.u16(m.requestSeq);
        w.u8(static_cast<std::uint8_t>(m.code));
        w.shortString(m.detail);
    }
    void operator()(const CirRequest &m)
    {
        w.u8(m.tapsBefore);
        w.u8(m.tapsAfter);
    }
    void operator()(const CirReply &m)
    {
        w.u16(m.sourceId);
        w.u16(m.rppSeq);
        w.u16(m.firstTapIndex);
        w.u8(static_cast<std::uint8_t>(m.taps[0].size()));
        for (const auto &antenna : m.taps) {
            for (std::size_t t = 0; t < m.taps[0].size(); ++t) {
                const CirTap tap = t < antenna.size() ? antenna[t] : CirTap{};
                w.i16(tap.i);
                w.i16(tap.q);
            }
        }
    }
    void operator()(const CellMarker &m)
    {
        w.u32(m.cellIndex);
        w.f32(m.trueRangeM);
        w.f32(m.panRad);
        w.f32(m.tiltRad);
        w.u16(m.readings);
    }
};

template <typename T>
std::optional<Message> finish(const ByteReader &r, T &&message)
{
    if (r.failed())
        return std::nullopt;
    return Message{std::forward<T>(message)};
}

// One decoder per message type with a body; each is nullopt for a payload
// that is not one of its kind (short, long, or a value out of range).

std::optional<Message> decodeBoardInfo(ByteReader &r)
{
    BoardInfo m;
    m.boardId = r.u16();
    m.usbSerial = r.shortString();
    for (std::uint8_t &v : m.firmwareVersion)
        v = r.u8();
    m.protocolVersion = r.u16();
    const std::uint8_t kind = r.u8();
    if (kind > static_cast<std::uint8_t>(ArrayKindCode::Custom))
        return std::nullopt;
    m.arrayKind = static_cast<ArrayKindCode>(kind);
    for (auto &p : m.antennaPositionsMm)
        for (float &c : p)
            c = r.f32();
    m.channel = r.u8();
    return finish(r, std::move(m));
}

std::optional<Message> decodeRppReport(ByteReader &r)
{
    RppReport m;
    m.sourceId = r.u16();
    m.rppSeq = r.u16();
    m.twrOk = r.u8() != 0;
    m.rangeM = r.f32();
    for (AntennaSample &a : m.antennas) {
        a.i = r.i16();
        a.q = r.i16();
        a.sfdAngleRad = r.f32();
        a.firstPathIndex = r.u16();
        a.firstPathPowerDbm = r.f32();
        a.rxPowerDbm = r.f32();
    }
    const std::uint8_t status = r.u8();
    if (status > static_cast<std::uint8_t>(BoardBearingStatus::NoMeasurement))
        return std::nullopt;
    m.boardStatus = static_cast<BoardBearingStatus>(status);
    m.boardMask = r.u8();
    m.boardAzimuthRad = r.f32();
    m.boardElevationRad = r.f32();
    return finish(r, std::move(m));
}

std::optional<Message> decodeAppMessage(ByteReader &r)
{
    AppMessage m;
    m.sourceId = r.u16();
    m.messageId = r.u16();
    m.packetCount = r.u8();
    const std::size_t length = r.u16();
    if (r.failed() || length > kMaxAppData || length > r.remaining())
        return std::nullopt;
    m.data.resize(length);
    for (std::uint8_t &b : m.data)
        b = r.u8();
    return finish(r, std::move(m));
}

std::optional<Message> decodeHealth(ByteReader &r)
{
    Health m;
    for (std::uint32_t *v : {&m.uptimeS, &m.rppAttempts, &m.failuresInit, &m.failuresData, &m.failuresRanging,
                             &m.failuresBearing, &m.csmaBackoffs})
        *v = r.u32();
    m.queueDepth = r.u16();
    return finish(r, std::move(m));
}

std::optional<Message> decodeLogLine(ByteReader &r)
{
    LogLine m;
    const std::uint8_t severity = r.u8();
    if (severity > static_cast<std::uint8_t>(Severity::Error))
        return std::nullopt;
    m.severity = static_cast<Severity>(severity);
    m.text = r.shortString();
    return finish(r, std::move(m));
}

std::optional<Message> decodeParamGet(ByteReader &r)
{
    ParamGet m;
    m.name = r.shortString();
    return finish(r, std::move(m));
}

// The name and value that param_set and param_value both end with.
template <typename T>
std::optional<Message> finishNamedValue(ByteReader &r, T &&message)
{
    message.name = r.shortString();
    const auto value = readValue(r);
    if (!value)
        return std::nullopt;
    message.value = *value;
    return finish(r, std::forward<T>(message));
}

std::optional<Message> decodeParamSet(ByteReader &r) { return finishNamedValue(r, ParamSet{}); }

std::optional<Message> decodeParamValue(ByteReader &r)
{
    ParamValue m;
    m.index = r.u16();
    m.count = r.u16();
    return finishNamedValue(r, std::move(m));
}

std::optional<Message> decodeAck(ByteReader &r)
{
    Ack m;
    m.requestType = r.u8();
    m.requestSeq = r.u16();
    const std::uint8_t code = r.u8();
    if (code > static_cast<std::uint8_t>(AckCode::BadRequest))
        return std::nullopt;
    m.code = static_cast<AckCode>(code);
    m.detail = r.shortString();
    return finish(r, std::move(m));
}

std::optional<Message> decodeCirRequest(ByteReader &r)
{
    CirRequest m;
    m.tapsBefore = r.u8();
    m.tapsAfter = r.u8();
    return finish(r, std::move(m));
}

std::optional<Message> decodeCirReply(ByteReader &r)
{
    CirReply m;
    m.sourceId = r.u16();
    m.rppSeq = r.u16();
    m.firstTapIndex = r.u16();
    const std::size_t count = r.u8();
    if (r.failed() || count > kMaxCirTaps || r.remaining() < count * 4 * 4)
        return std::nullopt;
    for (auto &antenna : m.taps) {
        antenna.resize(count);
        for (CirTap &tap : antenna) {
            tap.i = r.i16();
            tap.q = r.i16();
        }
    }
    return finish(r, std::move(m));
}

std::optional<Message> decodeCellMarker(ByteReader &r)
{
    CellMarker m;
    m.cellIndex = r.u32();
    m.trueRangeM = r.f32();
    m.panRad = r.f32();
    m.tiltRad = r.f32();
    m.readings = r.u16();
    return finish(r, std::move(m));
}

} // namespace

std::string protocolVersionText(std::uint16_t version)
{
    char text[16];
    std::snprintf(text, sizeof text, "%u.%u", version >> 8, version & 0xFFu);
    return text;
}

std::string_view messageTypeName(std::uint8_t type)
{
    switch (static_cast<MessageType>(type)) {
    case MessageType::BoardInfo:
        return "board_info";
    case MessageType::RppReport:
        return "rpp_report";
    case MessageType::AppMessage:
        return "app_message";
    case MessageType::Health:
        return "health";
    case MessageType::LogLine:
        return "log_line";
    case MessageType::BoardInfoRequest:
        return "board_info_request";
    case MessageType::ParamListRequest:
        return "param_list_request";
    case MessageType::ParamGet:
        return "param_get";
    case MessageType::ParamSet:
        return "param_set";
    case MessageType::ParamValue:
        return "param_value";
    case MessageType::ParamSave:
        return "param_save";
    case MessageType::ParamReset:
        return "param_reset";
    case MessageType::Reboot:
        return "reboot";
    case MessageType::Ack:
        return "ack";
    case MessageType::CirRequest:
        return "cir_request";
    case MessageType::CirReply:
        return "cir_reply";
    case MessageType::CellMarker:
        return "cell_marker";
    }
    return "unknown";
}

bool isKnownMessageType(std::uint8_t type) { return messageTypeName(type) != "unknown"; }

std::string_view arrayKindName(ArrayKindCode kind)
{
    switch (kind) {
    case ArrayKindCode::Rta:
        return "rta";
    case ArrayKindCode::Orthogonal:
        return "orthogonal";
    case ArrayKindCode::Custom:
        break;
    }
    return "custom";
}

std::string_view ackCodeName(AckCode code)
{
    switch (code) {
    case AckCode::Ok:
        return "ok";
    case AckCode::UnknownParameter:
        return "unknown parameter";
    case AckCode::OutOfRange:
        return "out of range";
    case AckCode::WrongType:
        return "wrong type";
    case AckCode::ReadOnly:
        return "read-only";
    case AckCode::FlashError:
        return "flash error";
    case AckCode::Busy:
        return "busy";
    case AckCode::BadRequest:
        return "bad request";
    }
    return "unknown error";
}

MessageType messageType(const Message &message)
{
    static constexpr MessageType kTypes[] = {
        MessageType::BoardInfo,        MessageType::RppReport,  MessageType::AppMessage,
        MessageType::Health,           MessageType::LogLine,    MessageType::BoardInfoRequest,
        MessageType::ParamListRequest, MessageType::ParamGet,   MessageType::ParamSet,
        MessageType::ParamValue,       MessageType::ParamSave,  MessageType::ParamReset,
        MessageType::Reboot,           MessageType::Ack,        MessageType::CirRequest,
        MessageType::CirReply,         MessageType::CellMarker,
    };
    static_assert(std::size(kTypes) == std::variant_size_v<Message>);
    return kTypes[message.index()];
}

void encodePayload(const Message &message, std::vector<std::uint8_t> &out)
{
    ByteWriter writer(out);
    std::visit(Encoder{writer}, message);
}

std::optional<Message> decodePayload(std::uint8_t type, std::span<const std::uint8_t> payload)
{
    ByteReader r(payload);
    switch (static_cast<MessageType>(type)) {
    case MessageType::BoardInfo:
        return decodeBoardInfo(r);
    case MessageType::RppReport:
        return decodeRppReport(r);
    case MessageType::AppMessage:
        return decodeAppMessage(r);
    case MessageType::Health:
        return decodeHealth(r);
    case MessageType::LogLine:
        return decodeLogLine(r);
    case MessageType::BoardInfoRequest:
        return Message{BoardInfoRequest{}};
    case MessageType::ParamListRequest:
        return Message{ParamListRequest{}};
    case MessageType::ParamGet:
        return decodeParamGet(r);
    case MessageType::ParamSet:
        return decodeParamSet(r);
    case MessageType::ParamValue:
        return decodeParamValue(r);
    case MessageType::ParamSave:
        return Message{ParamSave{}};
    case MessageType::ParamReset:
        return Message{ParamReset{}};
    case MessageType::Reboot:
        return Message{Reboot{}};
    case MessageType::Ack:
        return decodeAck(r);
    case MessageType::CirRequest:
        return decodeCirRequest(r);
    case MessageType::CirReply:
        return decodeCirReply(r);
    case MessageType::CellMarker:
        return decodeCellMarker(r);
    }
    return std::nullopt;
}

} // namespace reloki::proto

namespace reloki::proto {

namespace {

std::string number(double v)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", v);
    return text;
}

std::string valueText(const ParamWireValue &value)
{
    if (const auto *i = std::get_if<std::int32_t>(&value))
        return std::to_string(*i);
    if (const auto *d = std::get_if<double>(&value))
        return number(*d);
    return std::get<bool>(value) ? "true" : "false";
}

struct Describer {
    std::string operator()(const BoardInfo &m) const
    {
        return "board_info id=" + std::to_string(m.boardId) + " serial=" + m.usbSerial +
               " firmware=" + firmwareText(m) + " protocol=" + protocolVersionText(m.protocolVersion) +
               " array=" + std::to_string(static_cast<int>(m.arrayKind)) + " channel=" + std::to_string(m.channel);
    }
    std::string operator()(const RppReport &m) const
    {
        std::string text = "rpp_report source=" + std::to_string(m.sourceId) + " seq=" + std::to_string(m.rppSeq) +
                           " range=" + number(m.rangeM) + " m twr=" + (m.twrOk ? "ok" : "failed") + " iq=";
        for (const AntennaSample &a : m.antennas)
            text += "(" + std::to_string(a.i) + "," + std::to_string(a.q) + ")";
        text += " board_status=" + std::to_string(static_cast<int>(m.boardStatus)) +
                " board_mask=" + std::to_string(m.boardMask) + " az=" + number(m.boardAzimuthRad) +
                " el=" + number(m.boardElevationRad);
        return text;
    }
    std::string operator()(const AppMessage &m) const
    {
        return "app_message source=" + std::to_string(m.sourceId) + " id=" + std::to_string(m.messageId) +
               " packets=" + std::to_string(m.packetCount) + " bytes=" + std::to_string(m.data.size());
    }
    std::string operator()(const Health &m) const
    {
        return "health uptime=" + std::to_string(m.uptimeS) + " s attempts=" + std::to_string(m.rppAttempts) +
               " fail init/data/ranging/bearing=" + std::to_string(m.failuresInit) + "/" +
               std::to_string(m.failuresData) + "/" + std::to_string(m.failuresRanging) + "/" +
               std::to_string(m.failuresBearing) + " backoffs=" + std::to_string(m.csmaBackoffs) +
               " queue=" + std::to_string(m.queueDepth);
    }
    std::string operator()(const LogLine &m) const
    {
        return "log_line severity=" + std::to_string(static_cast<int>(m.severity)) + " " + m.text;
    }
    std::string operator()(const BoardInfoRequest &) const { return "board_info_request"; }
    std::string operator()(const ParamListRequest &) const { return "param_list_request"; }
    std::string operator()(const ParamGet &m) const { return "param_get " + m.name; }
    std::string operator()(const ParamSet &m) const { return "param_set " + m.name + "=" + valueText(m.value); }
    std::string operator()(const ParamValue &m) const
    {
        return "param_value " + std::to_string(m.index + 1) + "/" + std::to_string(m.count) + " " + m.name + "=" +
               valueText(m.value);
    }
    std::string operator()(const ParamSave &) const { return "param_save"; }
    std::string operator()(const ParamReset &) const { return "param_reset"; }
    std::string operator()(const Reboot &) const { return "reboot"; }
    std::string operator()(const Ack &m) const
    {
        return "ack request=" + std::string(messageTypeName(m.requestType)) + " seq=" + std::to_string(m.requestSeq) +
               " " + std::string(ackCodeName(m.code)) + (m.detail.empty() ? "" : ": " + m.detail);
    }
    std::string operator()(const CirRequest &m) const
    {
        return "cir_request before=" + std::to_string(m.tapsBefore) + " after=" + std::to_string(m.tapsAfter);
    }
    std::string operator()(const CirReply &m) const
    {
        return "cir_reply source=" + std::to_string(m.sourceId) + " seq=" + std::to_string(m.rppSeq) +
               " first_tap=" + std::to_string(m.firstTapIndex) + " taps=" + std::to_string(m.taps[0].size());
    }
    std::string operator()(const CellMarker &m) const
    {
        return "cell_marker cell=" + std::to_string(m.cellIndex) + " range=" + number(m.trueRangeM) +
               " m pan=" + number(m.panRad) + " tilt=" + number(m.tiltRad) + " readings=" + std::to_string(m.readings);
    }
};

} // namespace

std::string describeMessage(const Message &message) { return std::visit(Describer{}, message); }

} // namespace reloki::proto
