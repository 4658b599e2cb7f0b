#pragma once

// The session recording file (docs/file-formats.md, "Session recording"):
// one SQLite file per session, written through Qt Sql in WAL mode. The
// writer (Recorder) and every reader (SessionReader, replay, export, info)
// take the layout from here so there is one definition of it.

#include <array>

namespace reloki::session {

/// Bumped on any change a version-1 reader could misread; readers refuse
/// versions they do not know, naming both.
inline constexpr int kSchemaVersion = 1;

/// meta.key values.
inline constexpr const char *kMetaSchemaVersion = "schema_version";
inline constexpr const char *kMetaApplication = "application";   ///< "reloki-station 0.1.0"
inline constexpr const char *kMetaCreatedUtc = "created_utc";    ///< ISO 8601
/// Set only by a clean close: a file without it was not finished (killed,
/// disk full) and holds everything up to its last committed batch.
inline constexpr const char *kMetaClosedUtc = "closed_utc";
inline constexpr const char *kMetaStopReason = "stop_reason";    ///< "user", "duration", "error: ..."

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

/// Tables, in creation order. Times: host_us is microseconds since the Unix
/// epoch on the station; device_us is the board's own clock.
inline constexpr std::array<const char *, 9> kCreateStatements{
    "CREATE TABLE meta (key TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL)",
    // A board as it was connected during the session (slot = station index).
    "CREATE TABLE boards (slot INTEGER PRIMARY KEY NOT NULL, board_id INTEGER, usb_serial TEXT,"
    " link TEXT NOT NULL, first_host_us INTEGER NOT NULL)",
    // Every frame the boards sent, exactly as received (sync to CRC), so a
    // replay feeds the same bytes through the same decoder.
    "CREATE TABLE frames (id INTEGER PRIMARY KEY NOT NULL, host_us INTEGER NOT NULL,"
    " device_us INTEGER NOT NULL, slot INTEGER NOT NULL, type INTEGER NOT NULL, seq INTEGER NOT NULL,"
    " bytes BLOB NOT NULL)",
    // The decoded per-antenna measurements of each RPP report. The reals
    // are NULL where the board sent a non-finite value (SQLite stores NaN
    // as NULL) and phase_rad is NULL when I and Q are both zero.
    "CREATE TABLE measurements (frame_id INTEGER NOT NULL REFERENCES frames(id), antenna INTEGER NOT NULL,"
    " i INTEGER NOT NULL, q INTEGER NOT NULL, sfd_angle_rad REAL, phase_rad REAL,"
    " first_path_index INTEGER NOT NULL, first_path_power_dbm REAL, rx_power_dbm REAL,"
    " PRIMARY KEY (frame_id, antenna))",
    // Estimates of each RPP report: the board's own and the station's.
    // source is 'board' or 'station'; status is the estimator's word
    // ("ok", "too_few_rows", ...); x/y/z/az/el are NULL without a bearing.
    "CREATE TABLE estimates (frame_id INTEGER NOT NULL REFERENCES frames(id), source TEXT NOT NULL,"
    " host_us INTEGER NOT NULL, device_us INTEGER NOT NULL, slot INTEGER NOT NULL, board_id INTEGER NOT NULL,"
    " neighbour_id INTEGER NOT NULL, range_m REAL, x_m REAL, y_m REAL, z_m REAL, az_deg REAL, el_deg REAL,"
    " mask INTEGER NOT NULL, status TEXT NOT NULL, PRIMARY KEY (frame_id, source))",
    // Board info (JSON) at connect and after every change.
    "CREATE TABLE board_info (id INTEGER PRIMARY KEY NOT NULL, host_us INTEGER NOT NULL, slot INTEGER NOT NULL,"
    " json TEXT NOT NULL)",
    // Parameter snapshots (a board config file's JSON) at start and after
    // every change.
    "CREATE TABLE parameters (id INTEGER PRIMARY KEY NOT NULL, host_us INTEGER NOT NULL, slot INTEGER NOT NULL,"
    " json TEXT NOT NULL)",
    // Markers: kind 'user' (note set), 'sweep_cell' (the pan/tilt cell
    // fields set, from a board's cell marker message), 'link_lost' and
    // 'link_back' (note: the link's name).
    "CREATE TABLE markers (id INTEGER PRIMARY KEY NOT NULL, host_us INTEGER NOT NULL, slot INTEGER,"
    " kind TEXT NOT NULL, note TEXT, cell_index INTEGER, true_range_m REAL, pan_deg REAL, tilt_deg REAL)",
    "CREATE INDEX frames_by_time ON frames (host_us)",
};

} // namespace reloki::session
