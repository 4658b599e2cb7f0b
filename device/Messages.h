#pragma once

// The messages of the ReLoki board protocol (docs/protocol.md): plain value
// types, Qt-free so the simulator, the decoder and fuzzers share them.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace reloki::proto {

/// Major in the high byte, minor in the low byte. A station talks to any
/// board of the same major version (minor versions only add fields at the
/// end of payloads or new message types).
inline constexpr std::uint16_t kProtocolVersion = 0x0100;
inline constexpr std::uint8_t protocolMajor(std::uint16_t version) { return static_cast<std::uint8_t>(version >> 8); }
std::string protocolVersionText(std::uint16_t version);

enum class MessageType : std::uint8_t {
    BoardInfo = 0x01,
    RppReport = 0x02,
    AppMessage = 0x03,
    Health = 0x04,
    LogLine = 0x05,
    BoardInfoRequest = 0x06,
    ParamListRequest = 0x10,
    ParamGet = 0x11,
    ParamSet = 0x12,
    ParamValue = 0x13,
    ParamSave = 0x14,
    ParamReset = 0x15,
    Reboot = 0x16,
    Ack = 0x17,
    CirRequest = 0x20,
    CirReply = 0x21,
    CellMarker = 0x30,
};

std::string_view messageTypeName(std::uint8_t type);
bool isKnownMessageType(std::uint8_t type);

enum class ArrayKindCode : std::uint8_t { Rta = 0, Orthogonal = 1, Custom = 2 };
/// "rta", "orthogonal", "custom": the word files and exports use.
std::string_view arrayKindName(ArrayKindCode kind);

/// Sent by the board at boot and on BoardInfoRequest.
struct BoardInfo {
    std::uint16_t boardId = 0;
    std::string usbSerial;
    std::array<std::uint8_t, 3> firmwareVersion{}; ///< major, minor, patch
    std::uint16_t protocolVersion = kProtocolVersion;
    ArrayKindCode arrayKind = ArrayKindCode::Rta;
    std::array<std::array<float, 3>, 4> antennaPositionsMm{};
    std::uint8_t channel = 5;
    bool operator==(const BoardInfo &) const = default;
};

/// What one module measured at the first path.
struct AntennaSample {
    std::int16_t i = 0;               ///< CIR real part at the first path
    std::int16_t q = 0;               ///< CIR imaginary part at the first path
    float sfdAngleRad = 0.0f;         ///< the module's SFD angle correction beta
    std::uint16_t firstPathIndex = 0; ///< DW1000 FP_INDEX, 10.6 fixed point
    float firstPathPowerDbm = 0.0f;
    float rxPowerDbm = 0.0f;
    bool operator==(const AntennaSample &) const = default;
};

enum class BoardBearingStatus : std::uint8_t { Ok = 0, TooFewRows = 1, RankDeficient = 2, NoMeasurement = 3 };

/// One relative position ping received from a neighbour.
struct RppReport {
    std::uint16_t sourceId = 0;
    std::uint16_t rppSeq = 0;
    bool twrOk = false;
    float rangeM = 0.0f;
    std::array<AntennaSample, 4> antennas{};
    BoardBearingStatus boardStatus = BoardBearingStatus::NoMeasurement;
    std::uint8_t boardMask = 0; ///< bit i: pair i used by the board
    float boardAzimuthRad = 0.0f;
    float boardElevationRad = 0.0f;
    bool operator==(const RppReport &) const = default;
};

/// Application data an agent sent, reassembled by the board from its
/// 120-byte radio packets.
struct AppMessage {
    std::uint16_t sourceId = 0;
    std::uint16_t messageId = 0;
    std::uint8_t packetCount = 0;
    std::vector<std::uint8_t> data;
    bool operator==(const AppMessage &) const = default;
};

struct Health {
    std::uint32_t uptimeS = 0;
    std::uint32_t rppAttempts = 0;
    std::uint32_t failuresInit = 0;
    std::uint32_t failuresData = 0;
    std::uint32_t failuresRanging = 0;
    std::uint32_t failuresBearing = 0;
    std::uint32_t csmaBackoffs = 0;
    std::uint16_t queueDepth = 0;
    bool operator==(const Health &) const = default;
};

enum class Severity : std::uint8_t { Debug = 0, Info = 1, Warning = 2, Error = 3 };

struct LogLine {
    Severity severity = Severity::Info;
    std::string text;
    bool operator==(const LogLine &) const = default;
};

struct BoardInfoRequest {
    bool operator==(const BoardInfoRequest &) const = default;
};
struct ParamListRequest {
    bool operator==(const ParamListRequest &) const = default;
};
struct ParamGet {
    std::string name;
    bool operator==(const ParamGet &) const = default;
};

/// A parameter value on the wire: integer, real or boolean.
using ParamWireValue = std::variant<std::int32_t, double, bool>;

struct ParamSet {
    std::string name;
    ParamWireValue value;
    bool operator==(const ParamSet &) const = default;
};

/// The board's echo of one parameter (reply to list, get and set).
struct ParamValue {
    std::uint16_t index = 0;
    std::uint16_t count = 0;
    std::string name;
    ParamWireValue value;
    bool operator==(const ParamValue &) const = default;
};

struct ParamSave {
    bool operator==(const ParamSave &) const = default;
};
struct ParamReset {
    bool operator==(const ParamReset &) const = default;
};
struct Reboot {
    bool operator==(const Reboot &) const = default;
};

enum class AckCode : std::uint8_t {
    Ok = 0,
    UnknownParameter = 1,
    OutOfRange = 2,
    WrongType = 3,
    ReadOnly = 4,
    FlashError = 5,
    Busy = 6,
    BadRequest = 7,
};
std::string_view ackCodeName(AckCode code);

/// The board's answer to a host request: which request (type and the
/// frame sequence number it came in) and how it went.
struct Ack {
    std::uint8_t requestType = 0;
    std::uint16_t requestSeq = 0;
    AckCode code = AckCode::Ok;
    std::string detail;
    bool operator==(const Ack &) const = default;
};

struct CirRequest {
    std::uint8_t tapsBefore = 8;
    std::uint8_t tapsAfter = 8;
    bool operator==(const CirRequest &) const = default;
};

struct CirTap {
    std::int16_t i = 0;
    std::int16_t q = 0;
    bool operator==(const CirTap &) const = default;
};

/// The most taps per antenna a cir_reply carries: its 7 header bytes and
/// 4 antennas x count x 4 bytes must fit a frame's 1,024-byte payload, so
/// (1024 - 7) / 16 = 63. A board refuses a cir_request for more.
inline constexpr std::size_t kMaxCirTaps = (1024 - 7) / 16; // Frame.h checks it against kMaxPayloadBytes

/// Taps around the first path of each antenna for one RPP.
struct CirReply {
    std::uint16_t sourceId = 0;
    std::uint16_t rppSeq = 0;
    std::uint16_t firstTapIndex = 0;
    std::array<std::vector<CirTap>, 4> taps; ///< the same count per antenna
    bool operator==(const CirReply &) const = default;
};

/// A pan/tilt sweep announces each cell before its readings.
struct CellMarker {
    std::uint32_t cellIndex = 0;
    float trueRangeM = 0.0f;
    float panRad = 0.0f;
    float tiltRad = 0.0f;
    std::uint16_t readings = 0;
    bool operator==(const CellMarker &) const = default;
};

using Message =
    std::variant<BoardInfo, RppReport, AppMessage, Health, LogLine, BoardInfoRequest, ParamListRequest, ParamGet,
                 ParamSet, ParamValue, ParamSave, ParamReset, Reboot, Ack, CirRequest, CirReply, CellMarker>;

MessageType messageType(const Message &message);

/// One line for people: the message's type and fields
/// ("rpp_report source=1 seq=42 range=2.5 m twr=ok ...").
std::string describeMessage(const Message &message);

/// Appends the payload of `message` (no frame header).
void encodePayload(const Message &message, std::vector<std::uint8_t> &out);

/// Decodes a payload of a known type; nullopt when it is malformed
/// (truncated, counts over their bounds, bad enum values). Trailing bytes
/// are ignored: a newer minor version may append fields.
std::optional<Message> decodePayload(std::uint8_t type, std::span<const std::uint8_t> payload);

} // namespace reloki::proto
