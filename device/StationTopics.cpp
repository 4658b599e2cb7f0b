#include "StationTopics.h"

#include "Angles.h"
#include "AntennaPairs.h"
#include "BearingEstimator.h"

#include <nlohmann/json.hpp>

#include <cmath>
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

constexpr const char *kSwarmPoseSchema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "reloki.SwarmPose",
  "description": "One board's pose in the reference board's frame at one swarm update: a swarm_poses row of the recording, the columns of the swarm CSV.",
  "type": "object",
  "properties": {
    "host_time_s": {"type": "number", "description": "station clock, seconds since the Unix epoch"},
    "board_id": {"type": "integer"},
    "reference_board_id": {"type": "integer", "description": "the board whose frame the pose is in"},
    "x_m": {"type": ["number", "null"], "description": "null when the board is not placed"},
    "y_m": {"type": ["number", "null"]},
    "z_m": {"type": ["number", "null"]},
    "yaw_deg": {"type": ["number", "null"], "description": "about z, then pitch about y, then roll about x"},
    "pitch_deg": {"type": ["number", "null"]},
    "roll_deg": {"type": ["number", "null"]},
    "sigma_pos_m": {"type": ["number", "null"], "description": "one standard deviation of the position"},
    "status": {"type": "string", "enum": ["ok", "unplaced", "underdetermined"]}
  },
  "required": ["host_time_s", "board_id", "reference_board_id", "status"]
})json";

constexpr const char *kPairPhasesSchema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "reloki.PairPhases",
  "description": "The station's phase difference of each antenna pair for one RPP, and which pairs its estimate used.",
  "type": "object",
  "properties": {
    "host_time_us": {"type": "integer"},
    "device_time_us": {"type": "integer"},
    "board_id": {"type": "integer"},
    "neighbour_id": {"type": "integer"},
    "mask": {"type": "integer", "description": "bit i set: pair i used, pairs in the order (2,1),(3,2),(1,3),(4,1),(4,2),(4,3)"},
    "pairs": {
      "type": "array",
      "items": {
        "type": "object",
        "properties": {
          "pair": {"type": "string", "description": "(2,1) and so on"},
          "phase_difference_deg": {"type": ["number", "null"], "description": "wrap(Phi_n - Phi_o + bias), degrees; null when not finite"},
          "state": {"type": "string", "enum": ["used", "masked_threshold", "masked_ambiguous"]}
        },
        "required": ["pair", "phase_difference_deg", "state"]
      }
    }
  },
  "required": ["host_time_us", "device_time_us", "board_id", "neighbour_id", "mask", "pairs"]
})json";

constexpr StationTopicInfo kTopics[] = {
    {"estimates", "reloki.Estimate", kEstimateSchema},  {"measurements", "reloki.Measurement", kMeasurementSchema},
    {"health", "reloki.Health", kHealthSchema},         {"info", "reloki.BoardInfo", kBoardInfoSchema},
    {"phases", "reloki.PairPhases", kPairPhasesSchema}, {"poses", "reloki.SwarmPose", kSwarmPoseSchema},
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

Json healthJson(qint64 hostUs, qint64 deviceUs, std::optional<int> boardId, const proto::Health &health)
{
    return Json{{"host_time_us", hostUs},
                {"device_time_us", deviceUs},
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

const char *rowStateName(RowState state)
{
    switch (state) {
    case RowState::Used:
        return "used";
    case RowState::MaskedThreshold:
        return "masked_threshold";
    case RowState::MaskedAmbiguous:
        return "masked_ambiguous";
    }
    return "used";
}

} // namespace

const StationTopicInfo &stationTopicInfo(StationTopic topic) { return kTopics[static_cast<std::size_t>(topic)]; }

std::string boardTopicPrefix(std::optional<int> boardId, int slot)
{
    return boardId ? "/board/" + std::to_string(*boardId) : "/slot/" + std::to_string(slot);
}

std::string estimateMessageJson(const SessionEstimate &row) { return estimateJson(row).dump(); }

std::string measurementMessageJson(const SessionMeasurement &row) { return measurementJson(row).dump(); }

std::string healthMessageJson(qint64 hostUs, qint64 deviceUs, std::optional<int> boardId, const proto::Health &health)
{
    return healthJson(hostUs, deviceUs, boardId, health).dump();
}

std::string pairPhasesMessageJson(const NeighbourSample &sample)
{
    Json pairs = Json::array();
    for (std::size_t n = 0; n < sample.station.rows.size(); ++n) {
        const PairRow &row = sample.station.rows[n];
        pairs.push_back(Json{{"pair", pairLabel(n)},
                             {"phase_difference_deg", numberOrNull(radToDeg(row.phaseDifferenceRad))},
                             {"state", rowStateName(row.state)}});
    }
    return Json{{"host_time_us", sample.hostTimeUs}, {"device_time_us", sample.deviceTimeUs},
                {"board_id", sample.boardId},        {"neighbour_id", sample.neighbourId},
                {"mask", sample.station.mask},       {"pairs", std::move(pairs)}}
        .dump();
}

std::string swarmPoseMessageJson(const SwarmPose &pose)
{
    const bool placed = pose.status != SwarmStatus::Unplaced;
    const auto placedOrNull = [placed](double value) { return placed ? numberOrNull(value) : Json(nullptr); };
    const YawPitchRoll angles = yawPitchRollFromQuaternion(pose.orientation);
    return Json{{"host_time_s", pose.hostTimeS},
                {"board_id", pose.boardId},
                {"reference_board_id", pose.referenceBoardId},
                {"x_m", placedOrNull(pose.positionM.x())},
                {"y_m", placedOrNull(pose.positionM.y())},
                {"z_m", placedOrNull(pose.positionM.z())},
                {"yaw_deg", placedOrNull(angles.yawDeg)},
                {"pitch_deg", placedOrNull(angles.pitchDeg)},
                {"roll_deg", placedOrNull(angles.rollDeg)},
                {"sigma_pos_m", placedOrNull(pose.sigmaPositionM)},
                {"status", std::string(swarmStatusName(pose.status))}}
        .dump();
}

SessionMeasurement measurementOf(int slot, const BoardFrame &frame, const proto::RppReport &rpp,
                                 const NeighbourSample *sample)
{
    SessionMeasurement row;
    row.hostUs = frame.hostTimeUs;
    row.deviceUs = static_cast<qint64>(frame.frame.deviceTimeUs);
    row.slot = slot;
    if (sample && sample->boardId != 0)
        row.boardId = sample->boardId;
    row.neighbourId = rpp.sourceId;
    if (rpp.twrOk)
        row.rangeM = static_cast<double>(rpp.rangeM);
    for (std::size_t n = 0; n < rpp.antennas.size(); ++n) {
        const proto::AntennaSample &a = rpp.antennas[n];
        SessionAntenna antenna;
        antenna.i = a.i;
        antenna.q = a.q;
        antenna.sfdAngleRad = static_cast<double>(a.sfdAngleRad);
        if (a.i != 0 || a.q != 0)
            antenna.phaseRad = sample ? sample->phaseRad[n] : phaseOfArrival(a.i, a.q, a.sfdAngleRad);
        antenna.firstPathIndex = a.firstPathIndex;
        antenna.firstPathPowerDbm = static_cast<double>(a.firstPathPowerDbm);
        antenna.rxPowerDbm = static_cast<double>(a.rxPowerDbm);
        row.antennas.push_back(antenna);
    }
    return row;
}

} // namespace reloki
