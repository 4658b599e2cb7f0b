#pragma once

// The session recording file (docs/file-formats.md, "Session recording"):
// one SQLite file per session, written in WAL mode through Qt Sql (and
// SQLite's own API for the rows of every frame, RecorderWorker). The
// writer (Recorder) and every reader (SessionReader, replay, export, info)
// take the layout from here so there is one definition of it.

#include <array>

namespace reloki::session {

/// Bumped on any change an older reader could misread; readers refuse
/// versions they do not know, naming both. Version 2 (rpp_measurements, one
/// row per RPP report) replaced version 1's measurements table (one row per
/// antenna); version 3 added swarm_poses. Readers read all three.
inline constexpr int kSchemaVersion = 3;

/// A recording holds at most this many boards, slots 0 to kMaxBoards - 1:
/// the recorder refuses a board beyond them and readers refuse a file with
/// more, so no file makes a replay build a board session per slot without
/// bound.
inline constexpr int kMaxBoards = 64;

/// meta.key values.
inline constexpr const char *kMetaSchemaVersion = "schema_version";
inline constexpr const char *kMetaApplication = "application"; ///< "reloki-station 0.1.0"
inline constexpr const char *kMetaCreatedUtc = "created_utc";  ///< ISO 8601
/// Set only by a clean close: a file without it was not finished (killed,
/// disk full) and holds everything up to its last committed batch.
inline constexpr const char *kMetaClosedUtc = "closed_utc";
inline constexpr const char *kMetaStopReason = "stop_reason"; ///< "user", "duration", "error: ..."

/// markers.kind values. A kind is an addition an older reader can ignore
/// (it lists markers by kind), so a new one keeps the schema version.
inline constexpr const char *kMarkerUser = "user";            ///< a note the user added
inline constexpr const char *kMarkerSweepCell = "sweep_cell"; ///< a board's cell_marker
/// A board's link went away (its port vanished) / came back (opened
/// again); the pair brackets a gap in that slot's frames.
inline constexpr const char *kMarkerLinkLost = "link_lost";
inline constexpr const char *kMarkerLinkBack = "link_back";
/// The sweep wizard's: the grid of a sweep (note: its JSON, model/
/// SweepPlan.h), a cell the user set the rig to (the cell fields set, as a
/// board's cell marker would), and the end of a cell's capture (cell_index
/// set): that slot's later readings belong to no cell until the next one.
inline constexpr const char *kMarkerSweepPlan = "sweep_plan";
inline constexpr const char *kMarkerRigCell = "rig_cell";
inline constexpr const char *kMarkerSweepCellEnd = "sweep_cell_end";
/// Set when a recording was continued (RecorderOptions::append): when.
inline constexpr const char *kMetaResumedUtc = "resumed_utc";

// The tables (times: host_us is microseconds since the Unix epoch on the
// station; device_us is the board's own clock).
inline constexpr const char *kCreateMeta = "CREATE TABLE meta (key TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL)";
// A board as it was connected during the session (slot = station index).
inline constexpr const char *kCreateBoards =
    "CREATE TABLE boards (slot INTEGER PRIMARY KEY NOT NULL, board_id INTEGER, usb_serial TEXT,"
    " link TEXT NOT NULL, first_host_us INTEGER NOT NULL)";
// Every frame the boards sent, exactly as received (sync to CRC), so a
// replay feeds the same bytes through the same decoder.
inline constexpr const char *kCreateFrames =
    "CREATE TABLE frames (id INTEGER PRIMARY KEY NOT NULL, host_us INTEGER NOT NULL,"
    " device_us INTEGER NOT NULL, slot INTEGER NOT NULL, type INTEGER NOT NULL, seq INTEGER NOT NULL,"
    " bytes BLOB NOT NULL)";
// The decoded per-antenna measurements of each RPP report, one row per
// report with antenna n's values in the a<n>_ columns (version 2; version 1
// had one row per antenna, which cost a recording four inserts a report).
// The reals are NULL where the board sent a non-finite value (SQLite stores
// NaN as NULL) and phase_rad is NULL when I and Q are both zero.
inline constexpr const char *kCreateRppMeasurements =
    "CREATE TABLE rpp_measurements (frame_id INTEGER PRIMARY KEY NOT NULL REFERENCES frames(id),"
    " a0_i INTEGER NOT NULL, a0_q INTEGER NOT NULL, a0_sfd_angle_rad REAL, a0_phase_rad REAL,"
    " a0_first_path_index INTEGER NOT NULL, a0_first_path_power_dbm REAL, a0_rx_power_dbm REAL,"
    " a1_i INTEGER NOT NULL, a1_q INTEGER NOT NULL, a1_sfd_angle_rad REAL, a1_phase_rad REAL,"
    " a1_first_path_index INTEGER NOT NULL, a1_first_path_power_dbm REAL, a1_rx_power_dbm REAL,"
    " a2_i INTEGER NOT NULL, a2_q INTEGER NOT NULL, a2_sfd_angle_rad REAL, a2_phase_rad REAL,"
    " a2_first_path_index INTEGER NOT NULL, a2_first_path_power_dbm REAL, a2_rx_power_dbm REAL,"
    " a3_i INTEGER NOT NULL, a3_q INTEGER NOT NULL, a3_sfd_angle_rad REAL, a3_phase_rad REAL,"
    " a3_first_path_index INTEGER NOT NULL, a3_first_path_power_dbm REAL, a3_rx_power_dbm REAL)";
/// The seven values of one antenna: version 1's measurements columns, and
/// rpp_measurements' a<n>_ columns in this order.
inline constexpr std::array<const char *, 7> kAntennaColumns{
    "i", "q", "sfd_angle_rad", "phase_rad", "first_path_index", "first_path_power_dbm", "rx_power_dbm"};
// Version 1's measurements table, one row per antenna, as a view over
// rpp_measurements, for scripts written against it.
inline constexpr const char *kCreateMeasurementsView =
    "CREATE VIEW measurements AS "
    "SELECT frame_id, 0 AS antenna, a0_i AS i, a0_q AS q, a0_sfd_angle_rad AS sfd_angle_rad,"
    " a0_phase_rad AS phase_rad, a0_first_path_index AS first_path_index,"
    " a0_first_path_power_dbm AS first_path_power_dbm, a0_rx_power_dbm AS rx_power_dbm FROM rpp_measurements"
    " UNION ALL "
    "SELECT frame_id, 1 AS antenna, a1_i AS i, a1_q AS q, a1_sfd_angle_rad AS sfd_angle_rad,"
    " a1_phase_rad AS phase_rad, a1_first_path_index AS first_path_index,"
    " a1_first_path_power_dbm AS first_path_power_dbm, a1_rx_power_dbm AS rx_power_dbm FROM rpp_measurements"
    " UNION ALL "
    "SELECT frame_id, 2 AS antenna, a2_i AS i, a2_q AS q, a2_sfd_angle_rad AS sfd_angle_rad,"
    " a2_phase_rad AS phase_rad, a2_first_path_index AS first_path_index,"
    " a2_first_path_power_dbm AS first_path_power_dbm, a2_rx_power_dbm AS rx_power_dbm FROM rpp_measurements"
    " UNION ALL "
    "SELECT frame_id, 3 AS antenna, a3_i AS i, a3_q AS q, a3_sfd_angle_rad AS sfd_angle_rad,"
    " a3_phase_rad AS phase_rad, a3_first_path_index AS first_path_index,"
    " a3_first_path_power_dbm AS first_path_power_dbm, a3_rx_power_dbm AS rx_power_dbm FROM rpp_measurements";
// Version 1's measurements table.
inline constexpr const char *kCreateMeasurementsV1 =
    "CREATE TABLE measurements (frame_id INTEGER NOT NULL REFERENCES frames(id), antenna INTEGER NOT NULL,"
    " i INTEGER NOT NULL, q INTEGER NOT NULL, sfd_angle_rad REAL, phase_rad REAL,"
    " first_path_index INTEGER NOT NULL, first_path_power_dbm REAL, rx_power_dbm REAL,"
    " PRIMARY KEY (frame_id, antenna))";
// Estimates of each RPP report: the board's own and the station's. source
// is 'board' or 'station'; status is the estimator's word ("ok",
// "too_few_rows", ...); x/y/z/az/el are NULL without a bearing. Version 2
// keeps the rows in their key's order (WITHOUT ROWID), one b-tree fewer.
#define RELOKI_ESTIMATES_COLUMNS                                                                                       \
    "(frame_id INTEGER NOT NULL REFERENCES frames(id), source TEXT NOT NULL,"                                          \
    " host_us INTEGER NOT NULL, device_us INTEGER NOT NULL, slot INTEGER NOT NULL, board_id INTEGER NOT NULL,"         \
    " neighbour_id INTEGER NOT NULL, range_m REAL, x_m REAL, y_m REAL, z_m REAL, az_deg REAL, el_deg REAL,"            \
    " mask INTEGER NOT NULL, status TEXT NOT NULL, PRIMARY KEY (frame_id, source))"
inline constexpr const char *kCreateEstimates = "CREATE TABLE estimates " RELOKI_ESTIMATES_COLUMNS " WITHOUT ROWID";
inline constexpr const char *kCreateEstimatesV1 = "CREATE TABLE estimates " RELOKI_ESTIMATES_COLUMNS;
#undef RELOKI_ESTIMATES_COLUMNS
// Board info (JSON) at connect and after every change.
inline constexpr const char *kCreateBoardInfo =
    "CREATE TABLE board_info (id INTEGER PRIMARY KEY NOT NULL, host_us INTEGER NOT NULL, slot INTEGER NOT NULL,"
    " json TEXT NOT NULL)";
// Parameter snapshots (a board config file's JSON) at start and after every
// change.
inline constexpr const char *kCreateParameters =
    "CREATE TABLE parameters (id INTEGER PRIMARY KEY NOT NULL, host_us INTEGER NOT NULL, slot INTEGER NOT NULL,"
    " json TEXT NOT NULL)";
// Markers: kind 'user' (note set), 'sweep_cell' (the pan/tilt cell fields
// set, from a board's cell marker message), 'link_lost' and 'link_back'
// (note: the link's name).
inline constexpr const char *kCreateMarkers =
    "CREATE TABLE markers (id INTEGER PRIMARY KEY NOT NULL, host_us INTEGER NOT NULL, slot INTEGER,"
    " kind TEXT NOT NULL, note TEXT, cell_index INTEGER, true_range_m REAL, pan_deg REAL, tilt_deg REAL)";
inline constexpr const char *kCreateFramesByTime = "CREATE INDEX frames_by_time ON frames (host_us)";
// Swarm poses (version 3): one row per board per pose update, in the frame
// of reference_board_id. The orientation is the unit quaternion from the
// board's frame to the reference board's (v_reference = q v_board); the
// reals are NULL where the estimator had no value (an unplaced board's
// sigma); status is "ok", "unplaced" or "underdetermined" (model/SwarmPose.h).
inline constexpr const char *kCreateSwarmPoses =
    "CREATE TABLE swarm_poses (id INTEGER PRIMARY KEY NOT NULL, host_us INTEGER NOT NULL,"
    " reference_board_id INTEGER NOT NULL, board_id INTEGER NOT NULL, x_m REAL, y_m REAL, z_m REAL,"
    " qw REAL, qx REAL, qy REAL, qz REAL, sigma_pos_m REAL, status TEXT NOT NULL)";

/// What a version-2 file holds, for reading one (and for tests writing one).
inline constexpr std::array<const char *, 10> kCreateStatementsV2{
    kCreateMeta,      kCreateBoards,    kCreateFrames,     kCreateRppMeasurements, kCreateMeasurementsView,
    kCreateEstimates, kCreateBoardInfo, kCreateParameters, kCreateMarkers,         kCreateFramesByTime,
};

/// What the recorder creates, in order: version 2's, then swarm_poses.
inline constexpr std::array<const char *, 11> kCreateStatements{
    kCreateMeta,       kCreateBoards,    kCreateFrames,     kCreateRppMeasurements, kCreateMeasurementsView,
    kCreateEstimates,  kCreateBoardInfo, kCreateParameters, kCreateMarkers,         kCreateFramesByTime,
    kCreateSwarmPoses,
};

/// What a version-1 file holds, for reading one (and for tests writing one).
inline constexpr std::array<const char *, 9> kCreateStatementsV1{
    kCreateMeta,      kCreateBoards,     kCreateFrames,  kCreateMeasurementsV1, kCreateEstimatesV1,
    kCreateBoardInfo, kCreateParameters, kCreateMarkers, kCreateFramesByTime,
};

/// The oldest schema version readers still read.
inline constexpr int kOldestReadableSchemaVersion = 1;

} // namespace reloki::session
