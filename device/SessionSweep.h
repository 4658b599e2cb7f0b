#pragma once

// A recorded pan/tilt sweep read back (docs/file-formats.md, "Session
// recording"): which cell each RPP report was taken in, and its readings
// re-estimated by the station's estimator, for `reloki covmap` and
// `reloki export --what sweep`.

#include "CorrectionTable.h"
#include "CovarianceMap.h"
#include "EstimationSettings.h"
#include "Messages.h"
#include "NeighbourSample.h"
#include "SessionReader.h"
#include "SweepGrid.h"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace reloki {

/// One visit of a sweep cell in the recording: a board announcing the cell
/// its next readings belong to (its cell_marker), or the station's sweep
/// wizard saying the user set the rig to it (a rig_cell marker).
struct RecordedSweepCell {
    FramePosition position; ///< where the visit starts
    int slot = 0;
    std::uint32_t cellIndex = 0;
    SweepCellTruth truth;
    /// A rig_cell marker of the station (a manual rig), not a board's.
    bool fromRig = false;
    /// The same board visited the same cell again later (the wizard's Redo,
    /// or a resumed sweep): the later visit's readings count, not these.
    bool superseded = false;
};

/// The cell as the rig set it. The wire carries range, pan and tilt as
/// 32-bit floats (pan 15 deg arrives as 15.0000004 deg), so they are rounded
/// to 1e-4 deg and 0.1 mm: far below any rig's resolution, and the same
/// cell gets the same key in every recording.
SweepCellTruth sweepCellTruth(double trueRangeM, double panDeg, double tiltDeg);
SweepCellTruth sweepCellTruth(const proto::CellMarker &marker);

/// The cell visits of a recording in recording order, and which cell a
/// reading belongs to: its board's slot's last visit that started before it
/// and was not ended (a sweep_cell_end marker) before it. A visit starts at
/// a board's cell_marker frame, or after the host time of a rig_cell
/// marker; a sweep_cell_end at host time E ends it before E. When a board
/// visits a cell again, the last visit is the one that counts. Where the
/// last sweep_plan marker names a source, only that board's readings of
/// that neighbour are any cell's.
class SweepCellIndex {
public:
    /// From the recording's cell_marker frames, its rig_cell and
    /// sweep_cell_end markers (none: not a sweep) and its last sweep_plan.
    /// An error names the file when it cannot be read or the plan is damaged.
    static Result<SweepCellIndex> read(SessionReader &reader);

    /// Every visit, superseded ones included (their cells are still cells).
    const std::vector<RecordedSweepCell> &cells() const { return m_cells; }
    /// Whose readings the cells hold (nullopt: every neighbour's of the
    /// boards that visited them).
    const std::optional<SweepSource> &source() const { return m_source; }
    /// Index into cells() of the visit the reading of `neighbourId` at
    /// `frame` of `slot` was taken in; nullopt outside any visit (before the
    /// slot's first, after an end, in a superseded visit, or a slot without
    /// any) and for a reading of another board or neighbour than the source.
    std::optional<std::size_t> cellOf(int slot, FramePosition frame, std::uint16_t neighbourId) const;

private:
    /// Where a visit starts (`cell` set) or ends (nullopt).
    struct Boundary {
        FramePosition at;
        std::optional<std::size_t> cell;
    };
    std::vector<RecordedSweepCell> m_cells;
    /// Per slot, its boundaries in position order.
    std::map<int, std::vector<Boundary>> m_bySlot;
    std::optional<SweepSource> m_source;
    /// Slots of boards other than the source's.
    std::set<int> m_otherBoards;
};

/// A sweep the station's wizard recorded, read back to resume it: its grid
/// (the last sweep_plan marker), the board on the rig, and how many
/// readings each cell's last visit holds.
struct RecordedSweepProgress : SweepTally {
    int slot = 0;                      ///< of the sweep_plan marker, in the file
    std::optional<int> boardId;        ///< that slot's board
    std::optional<SweepSource> source; ///< the plan's (nullopt: every neighbour's readings)
};
/// Errors name the file: unreadable, no sweep_plan marker (not the
/// wizard's sweep), a plan that does not parse.
Result<RecordedSweepProgress> readSweepProgress(SessionReader &reader);

/// A reading: an RPP report of a board in a sweep cell, estimated.
struct SweepSample {
    const RecordedSweepCell *cell = nullptr;
    std::size_t cellPosition = 0; ///< index into SweepCellIndex::cells()
    NeighbourSample sample;
    /// What the station estimated it with (valid during the visit).
    const EstimationSettings *settings = nullptr;
};

/// Every RPP report taken in a sweep cell, in recording order, with the
/// station's estimate from a BoardEstimator per board that follows the
/// recorded board_info and parameter values (as the live pipeline did),
/// `overrides` winning over them (re-estimation: another method or
/// config) and `correction`, when given, around every estimate. The
/// sample also carries the board's own estimate. `visit` returns false to
/// stop. Errors name the file, or the board a correction does not fit.
std::optional<Error> forEachSweepSample(SessionReader &reader, const SweepCellIndex &cells,
                                        const ParameterValues &overrides,
                                        const std::shared_ptr<const CorrectionTable> &correction,
                                        const std::function<bool(const SweepSample &)> &visit);

/// Which estimate of each reading a covariance map takes.
enum class SweepEstimateSource {
    Exact, ///< the station's, re-estimated with the exact incidence model
    Paper, ///< the station's, re-estimated with the paper's incidence model
    Board, ///< the board's own, as recorded
};

/// The covariance map of a recorded sweep: every cell that has a marker
/// (empty cells included), every reading of the boards that sent them.
/// With a `correction`, the station's estimates are corrected (not the
/// board's: Board with a correction is an error). Errors name the file
/// (unreadable, not a sweep) or why the correction does not fit.
Result<CovarianceMap> readCovarianceMap(SessionReader &reader, SweepEstimateSource source,
                                        const std::shared_ptr<const CorrectionTable> &correction = nullptr);

/// `reloki correction learn`: the correction table of a recorded sweep,
/// from every reading's per-antenna phases and its cell's true direction,
/// all ranges pooled. The grid step is `stepDeg`, or with nullopt the
/// sweep's own tilt step. Errors name the file: not a sweep, no reading
/// with phases, boards of different arrays or channels, a step that does
/// not divide 180.
Result<CorrectionTable> learnCorrectionTable(SessionReader &reader, std::optional<double> stepDeg, int minReadings);

/// `reloki export --what sweep` (docs/file-formats.md, "Session CSV
/// exports"): one row per recorded estimate (board and station) of every
/// reading, with its cell's truth; a cell without any reading gets one row
/// with the reading's columns empty.
inline constexpr std::string_view kSweepReadingExportHeader =
    "host_time_s,board_id,cell_index,true_range_m,pan_deg,tilt_deg,neighbour_id,range_m,x_m,y_m,z_m,az_deg,el_deg,"
    "mask,status,source,true_x_m,true_y_m,true_z_m";
/// Hands each data line (no newline) to `writeLine` in recording order;
/// the number of readings' rows written, or the error naming the file.
Result<qint64> exportSweepReadings(SessionReader &reader, const std::function<void(const std::string &)> &writeLine);

} // namespace reloki
