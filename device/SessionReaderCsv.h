#pragma once

// The CSV exports of a session recording (docs/file-formats.md, "Session
// CSV exports"): `reloki export --csv` and `reloki replay --csv` write
// these rows, so a replay's re-estimates compare line by line with the
// recorded estimates.

#include "SessionReader.h"

#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace reloki {

/// One row per estimate; `reloki replay` writes the same columns.
inline constexpr std::string_view kEstimateExportHeader =
    "host_time_s,device_time_us,board_id,neighbour_id,range_m,x_m,y_m,z_m,az_deg,el_deg,mask,status,source";
/// One row per sweep cell marker.
inline constexpr std::string_view kSweepExportHeader = "host_time_s,board_id,cell_index,true_range_m,pan_deg,tilt_deg";
/// One row per RPP report: the range, then per antenna n = 1..4 its I, Q,
/// SFD angle, phase of arrival (phiN_deg, the column `reloki estimate`
/// reads), first-path index and power and RX power.
std::string measurementExportHeader();

/// Host microseconds as exact seconds: "1718000000.123456", trailing zeros
/// dropped ("1718000000.5", "1718000000").
std::string formatHostTimeS(qint64 hostUs);
/// Data lines without the newline; numbers as the shortest text that reads
/// back as the same double, absent values as empty fields, masks as six
/// characters in pair order ('1' used).
std::string formatEstimateCsv(const SessionEstimate &row);
std::string formatMeasurementCsv(const SessionMeasurement &row);
std::string formatSweepCsv(const SessionMarker &marker);

/// The exports `reloki export --what` chooses among.
enum class SessionCsvExport : std::uint8_t {
    Estimates,     ///< "estimates": kEstimateExportHeader, every estimate (board and station)
    Measurements,  ///< "measurements": measurementExportHeader(), every RPP report
    SweepReadings, ///< "sweep": kSweepReadingExportHeader, every estimate of a sweep reading with its cell's truth
    SwarmPoses,    ///< "swarm": the swarm CSV's columns (model/SwarmCsv.h), every recorded swarm pose
};
std::optional<SessionCsvExport> sessionCsvExportFromName(std::string_view name);
/// What the rows are, for a summary: "estimates", "RPP measurements",
/// "sweep reading estimates", "swarm poses".
std::string_view sessionCsvRowsName(SessionCsvExport kind);
/// Hands the export's header, then each data line (no newlines) to
/// `writeLine` in recording order; the number of rows of the recording
/// written (the sweep's readings, not the empty row of a cell without
/// one), or the error naming the file.
Result<qint64> exportSessionCsv(SessionReader &reader, SessionCsvExport kind,
                                const std::function<void(const std::string &)> &writeLine);

} // namespace reloki
