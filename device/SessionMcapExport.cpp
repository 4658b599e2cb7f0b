#include "SessionMcapExport.h"

#include "Angles.h"
#include "BoardInfo.h"
#include "FrameDecoder.h"
#include "McapWriter.h"
#include "Messages.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

namespace reloki {

namespace {

using Json = nlohmann::ordered_json;

// One JSON schema per message kind (draft 2020-12, the dialect Foxglove
// Studio reads); the field names follow the CSV exports.
constexpr const char *kEstimateSchema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "reloki.Estimate",
  "description": "One estimate of a neighbour's position: the board's own (source board) or the station's recomputation from the raw phases (source station).",
  "type": "object",
  "properties": {
    "host_time_us": {"type": "integer", "description": "station clock, microseconds since the Unix epoch"},
    "device_time_us": {"type": "integer", "description": "the board's clock, microseconds"},
    "board_id": {"type": "integer"},
    "neighbour_id": {"type": "integer"},
    "source": {"type": "string", "enum": ["board", "station"]},
    "range_m": {"type": ["number", "null"], "description": "null when the ranging failed"},
    "x_m": {"type": ["number", "null"], "description": "in the board's frame; null without a bearing or a range"},
    "y_m": {"type": ["number", "null"]},
    "z_m": {"type": ["number", "null"]},
    "az_deg": {"type": ["number", "null"], "description": "null without a bearing"},
    "el_deg": {"type": ["number", "null"]},
    "mask": {"type": "integer", "description": "bit i set: pair i used, pairs in the order (2,1),(3,2),(1,3),(4,1),(4,2),(4,3)"},
    "status": {"type": "string", "description": "ok, too_few_rows, rank_deficient, no_measurement, ..."}
  },
  "required": ["host_time_us", "device_time_us", "board_id", "neighbour_id", "source", "mask", "status"]
})json";

constexpr const char *kMeasurementSchema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "reloki.Measurement",
  "description": "What the board's four modules measured at the first path of one RPP from a neighbour.",
  "type": "object",
  "properties": {
    "host_time_us": {"type": "integer"},
    "device_time_us": {"type": "integer"},
    "board_id": {"type": ["integer", "null"]},
    "neighbour_id": {"type": ["integer", "null"]},
    "range_m": {"type": ["number", "null"], "description": "two-way ranging; null when it failed"},
    "antennas": {
      "type": "array",
      "items": {
        "type": "object",
        "properties": {
          "antenna": {"type": "integer", "description": "1 to 4"},
          "i": {"type": "integer", "description": "CIR real part at the first path"},
          "q": {"type": "integer", "description": "CIR imaginary part at the first path"},
          "sfd_angle_deg": {"type": ["number", "null"]},
          "phase_deg": {"type": ["number", "null"], "description": "phase of arrival; null without I/Q"},
          "first_path_index": {"type": "integer", "description": "DW1000 FP_INDEX, 10.6 fixed point"},
          "first_path_power_dbm": {"type": ["number", "null"]},
          "rx_power_dbm": {"type": ["number", "null"]}
        },
        "required": ["antenna", "i", "q", "first_path_index"]
      }
    }
  },
  "required": ["host_time_us", "device_time_us", "antennas"]
})json";

constexpr const char *kHealthSchema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "reloki.Health",
  "description": "A board's health counters (a health frame).",
  "type": "object",
  "properties": {
    "host_time_us": {"type": "integer"},
    "device_time_us": {"type": "integer"},
    "board_id": {"type": ["integer", "null"]},
    "uptime_s": {"type": "integer"},
    "rpp_attempts": {"type": "integer"},
    "failures_init": {"type": "integer"},
    "failures_data": {"type": "integer"},
    "failures_ranging": {"type": "integer"},
    "failures_bearing": {"type": "integer"},
    "csma_backoffs": {"type": "integer"},
    "queue_depth": {"type": "integer"}
  },
  "required": ["host_time_us", "device_time_us", "uptime_s", "rpp_attempts"]
})json";

constexpr const char *kBoardInfoSchema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "reloki.BoardInfo",
  "description": "A board's identity and antenna array (a board_info frame: at boot and on request).",
  "type": "object",
  "properties": {
    "host_time_us": {"type": "integer"},
    "device_time_us": {"type": "integer"},
    "board_id": {"type": "integer"},
    "usb_serial": {"type": "string"},
    "firmware": {"type": "string", "description": "major.minor.patch"},
    "protocol_version": {"type": "string"},
    "array_kind": {"type": "string", "enum": ["rta", "orthogonal", "custom"]},
    "antenna_positions_mm": {
      "type": "array",
      "items": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3}
    },
    "channel": {"type": "integer", "description": "UWB channel"}
  },
  "required": ["host_time_us", "device_time_us", "board_id", "firmware", "antenna_positions_mm"]
})json";

enum class Kind { Estimates, Measurements, Health, Info };

struct KindInfo {
    const char *topicSuffix;
    const char *schemaName;
    const char *schema;
};

constexpr KindInfo kinds[] = {
    {"estimates", "reloki.Estimate", kEstimateSchema},
    {"measurements", "reloki.Measurement", kMeasurementSchema},
    {"health", "reloki.Health", kHealthSchema},
    {"info", "reloki.BoardInfo", kBoardInfoSchema},
};

Json numberOrNull(const std::optional<double> &value)
{
    return value && std::isfinite(*value) ? Json(*value) : Json(nullptr);
}

Json degreesOrNull(const std::optional<double> &radians)
{
    return radians ? numberOrNull(radToDeg(*radians)) : Json(nullptr);
}

Json estimateJson(const SessionEstimate &row)
{
    return Json{{"host_time_us", row.hostUs},
                {"device_time_us", row.deviceUs},
                {"board_id", row.boardId},
                {"neighbour_id", row.neighbourId},
                {"source", row.source},
                {"range_m", numberOrNull(row.rangeM)},
                {"x_m", numberOrNull(row.xM)},
                {"y_m", numberOrNull(row.yM)},
                {"z_m", numberOrNull(row.zM)},
                {"az_deg", numberOrNull(row.azDeg)},
                {"el_deg", numberOrNull(row.elDeg)},
                {"mask", row.mask},
                {"status", row.status}};
}

Json optionalInt(const std::optional<int> &value) { return value ? Json(*value) : Json(nullptr); }

Json measurementJson(const SessionMeasurement &row)
{
    Json antennas = Json::array();
    for (std::size_t n = 0; n < row.antennas.size(); ++n) {
        const SessionAntenna &a = row.antennas[n];
        antennas.push_back(Json{{"antenna", n + 1},
                                {"i", a.i},
                                {"q", a.q},
                                {"sfd_angle_deg", degreesOrNull(a.sfdAngleRad)},
                                {"phase_deg", degreesOrNull(a.phaseRad)},
                                {"first_path_index", a.firstPathIndex},
                                {"first_path_power_dbm", numberOrNull(a.firstPathPowerDbm)},
                                {"rx_power_dbm", numberOrNull(a.rxPowerDbm)}});
    }
    return Json{{"host_time_us", row.hostUs},           {"device_time_us", row.deviceUs},
                {"board_id", optionalInt(row.boardId)}, {"neighbour_id", optionalInt(row.neighbourId)},
                {"range_m", numberOrNull(row.rangeM)},  {"antennas", std::move(antennas)}};
}

Json healthJson(const SessionFrame &frame, std::optional<int> boardId, const proto::Health &health)
{
    return Json{{"host_time_us", frame.hostUs},
                {"device_time_us", frame.deviceUs},
                {"board_id", optionalInt(boardId)},
                {"uptime_s", health.uptimeS},
                {"rpp_attempts", health.rppAttempts},
                {"failures_init", health.failuresInit},
                {"failures_data", health.failuresData},
                {"failures_ranging", health.failuresRanging},
                {"failures_bearing", health.failuresBearing},
                {"csma_backoffs", health.csmaBackoffs},
                {"queue_depth", health.queueDepth}};
}

/// The channels of one export, made as boards appear.
class ChannelSet {
public:
    explicit ChannelSet(mcap::McapWriter &writer) : m_writer(writer)
    {
        for (const KindInfo &kind : kinds)
            m_schemaIds.push_back(m_writer.addSchema(kind.schemaName, "jsonschema", kind.schema));
    }

    /// "/board/3/estimates"; a board whose id never came as "/slot/1/health".
    void write(Kind kind, const std::string &boardPart, qint64 hostUs, const Json &payload)
    {
        write(kind, boardPart, hostUs, payload.dump());
    }

    void write(Kind kind, const std::string &boardPart, qint64 hostUs, const std::string &payload)
    {
        const auto index = static_cast<std::size_t>(kind);
        const std::string topic = boardPart + "/" + kinds[index].topicSuffix;
        auto found = m_channels.find(topic);
        if (found == m_channels.end()) {
            const std::uint16_t id = m_writer.addChannel(m_schemaIds[index], topic, "json");
            found = m_channels.emplace(topic, Channel{id, 0}).first;
        }
        Channel &channel = found->second;
        const std::uint64_t timeNs = hostUs > 0 ? static_cast<std::uint64_t>(hostUs) * 1000u : 0u;
        m_writer.writeMessage(channel.id, channel.sequence++, timeNs, timeNs, payload);
        ++m_counts.messagesByTopic[topic];
        ++m_counts.messages;
    }

    McapExportCounts counts() const { return m_counts; }

private:
    struct Channel {
        std::uint16_t id = 0;
        std::uint32_t sequence = 0;
    };
    mcap::McapWriter &m_writer;
    std::vector<std::uint16_t> m_schemaIds;
    std::map<std::string, Channel> m_channels;
    McapExportCounts m_counts;
};

std::string boardTopic(int boardId) { return "/board/" + std::to_string(boardId); }

} // namespace

Result<McapExportCounts> exportSessionToMcap(SessionReader &reader, const std::string &outputPath,
                                             const OutputRules &rules)
{
    Result<std::vector<SessionBoard>> boards = reader.boards();
    if (!boards)
        return Error{boards.error()};
    std::map<int, int> boardIdBySlot;
    for (const SessionBoard &board : *boards) {
        if (board.boardId)
            boardIdBySlot[board.slot] = *board.boardId;
    }
    const auto boardOfSlot = [&](int slot) -> std::optional<int> {
        const auto found = boardIdBySlot.find(slot);
        return found == boardIdBySlot.end() ? std::nullopt : std::optional(found->second);
    };
    const auto topicOfSlot = [&](int slot, std::optional<int> boardId) {
        if (!boardId)
            boardId = boardOfSlot(slot);
        return boardId ? boardTopic(*boardId) : "/slot/" + std::to_string(slot);
    };

    // An OutputFile: a failed export leaves no half file under the name asked for.
    mcap::McapWriter::Options options;
    options.library = "reloki";
    Result<std::unique_ptr<mcap::McapWriter>> created = mcap::McapWriter::create(outputPath, options, rules);
    if (!created)
        return Error{created.error()};
    mcap::McapWriter &writer = *created.value();
    const auto fail = [&](std::string message) -> Result<McapExportCounts> {
        created.value().reset();
        return Error{std::move(message)};
    };

    ChannelSet channels(writer);
    // Each topic in time order; topics one after the other, so their chunks
    // overlap in time, which indexed readers merge by log time.
    if (std::optional<Error> error = reader.forEachEstimate([&](const SessionEstimate &row) {
            channels.write(Kind::Estimates, boardTopic(row.boardId), row.hostUs, estimateJson(row));
            return true;
        }))
        return fail(error->message);
    if (std::optional<Error> error = reader.forEachMeasurement([&](const SessionMeasurement &row) {
            channels.write(Kind::Measurements, topicOfSlot(row.slot, row.boardId), row.hostUs, measurementJson(row));
            return true;
        }))
        return fail(error->message);

    Result<std::vector<SessionFrame>> frames =
        reader.framesOfTypes({static_cast<std::uint8_t>(proto::MessageType::Health),
                              static_cast<std::uint8_t>(proto::MessageType::BoardInfo)});
    if (!frames)
        return fail(frames.error());
    proto::FrameDecoder decoder;
    for (const SessionFrame &frame : *frames) {
        // A frame the decoder refuses (damaged in the file) is left out.
        decoder.resetStream();
        std::optional<proto::Message> message;
        decoder.feed(std::span(reinterpret_cast<const std::uint8_t *>(frame.bytes.constData()),
                               static_cast<std::size_t>(frame.bytes.size())),
                     [&](proto::DecodedFrame &&decoded) { message = std::move(decoded.message); });
        if (!message)
            continue;
        if (const auto *health = std::get_if<proto::Health>(&*message)) {
            const std::optional<int> boardId = boardOfSlot(frame.slot);
            channels.write(Kind::Health, topicOfSlot(frame.slot, boardId), frame.hostUs,
                           healthJson(frame, boardId, *health));
        } else if (const auto *info = std::get_if<proto::BoardInfo>(&*message)) {
            channels.write(Kind::Info, boardTopic(info->boardId), frame.hostUs,
                           boardInfoMessageJson(*info, frame.hostUs, frame.deviceUs));
        }
    }

    if (std::optional<Error> error = writer.close())
        return fail(error->message);
    McapExportCounts counts = channels.counts();
    counts.bytes = writer.fileOffset();
    return counts;
}

} // namespace reloki
