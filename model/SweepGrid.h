#pragma once

// The grid of a pan/tilt sweep (the covariance map's experiment, the
// paper's section on it): which cells a rig visits, in which order, and how
// many readings each gets. The simulator's sweep scenario, `reloki sweep`
// and the station's sweep wizard share it, so a cell index names the same
// cell everywhere.

#include "Result.h"

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace reloki {

/// One cell of a pan/tilt sweep: where the rig points the source.
struct SweepCell {
    std::uint32_t index = 0;
    double rangeM = 0.0;
    double panRad = 0.0;  ///< true azimuth of the source in the board frame
    double tiltRad = 0.0; ///< true elevation of the source in the board frame
};

/// The pan/tilt grid (the paper's by default: pan -180..180 and tilt
/// -90..90 in 15 deg steps, range 1.5..7.5 m in 1 m steps, 50 readings).
/// Cells run range-major, then tilt, then pan.
struct SweepGrid {
    double panMinDeg = -180.0;
    double panMaxDeg = 180.0;
    double panStepDeg = 15.0;
    double tiltMinDeg = -90.0;
    double tiltMaxDeg = 90.0;
    double tiltStepDeg = 15.0;
    double rangeMinM = 1.5;
    double rangeMaxM = 7.5;
    double rangeStepM = 1.0;
    int readingsPerCell = 50;
    /// Time a simulated rig takes to move between cells (the source is
    /// silent); a person at a manual rig takes what they take.
    double settleS = 0.2;

    /// Cells beyond this are refused: a typo, not a sweep (the paper's has
    /// 2,275).
    static constexpr std::size_t kMaxCells = 1'000'000;

    std::vector<double> pansDeg() const;
    std::vector<double> tiltsDeg() const;
    std::vector<double> rangesM() const;
    std::size_t cellCount() const;
    /// Cell `index` (< cellCount()).
    SweepCell cell(std::size_t index) const;
    /// Nullopt when usable, else what is wrong (names the field).
    std::optional<std::string> problem() const;
    /// The grids `reloki sweep --grid` and the sweep wizard name: "paper"
    /// (the default grid) and "coarse" (45 deg steps, ranges 1.5 and
    /// 2.5 m: 9 x 5 x 2 cells, for a quick look and tests), and, for
    /// `reloki sweep` only, "between" (the paper's grid moved half a step
    /// in pan and tilt: pan -172.5..172.5, tilt -82.5..82.5, to evaluate a
    /// correction table between the nodes it learned), with the default
    /// readings per cell; nullopt for another name.
    static std::optional<SweepGrid> named(std::string_view name);
    /// Keeps the cells of `other`, its readings per cell and settle time not.
    void takeCellsOf(const SweepGrid &other);

    /// The grid as the session file's sweep_plan marker holds it
    /// (docs/file-formats.md): {"pan_deg": [min, max, step], "tilt_deg":
    /// [...], "range_m": [...], "readings_per_cell": N}.
    std::string toJson() const;
    /// Errors name the key that is missing or wrong, or the grid's problem().
    static Result<SweepGrid> fromJson(std::string_view text);

    bool operator==(const SweepGrid &) const = default;
};

/// Whose readings a sweep's cells hold: one neighbour (the source on the
/// rig) as one board (the board on the rig) hears it. Other neighbours'
/// RPPs are recorded too, but are no cell's readings.
struct SweepSource {
    std::uint16_t boardId = 0;
    std::uint16_t neighbourId = 0;
    bool operator==(const SweepSource &) const = default;
};

/// What the session file's sweep_plan marker holds (docs/file-formats.md,
/// "Sweeps"): the grid's keys, and "source": {"board_id": B,
/// "neighbour_id": N}, which plans recorded before it was written lack
/// (their cells hold every neighbour's readings).
struct SweepPlan {
    SweepGrid grid;
    std::optional<SweepSource> source;

    std::string toJson() const;
    /// Errors as SweepGrid::fromJson's, or name a source that is not two ids.
    static Result<SweepPlan> fromJson(std::string_view text);

    bool operator==(const SweepPlan &) const = default;
};

/// How far a sweep over `grid` is: the readings of each cell's last visit
/// (cells never visited are absent). The live sweep and one read back
/// from its file count alike.
struct SweepTally {
    SweepGrid grid;
    std::map<std::uint32_t, std::size_t> readingsByCell;

    std::size_t readingsOf(std::uint32_t cell) const;
    bool isComplete(std::uint32_t cell) const;
    /// Cells of the grid whose last visit holds its readings per cell.
    std::size_t completeCells() const;
    /// The first cell (in grid order) whose last visit is not complete.
    std::optional<std::uint32_t> nextIncomplete() const;
    /// Readings still to capture over every incomplete cell.
    std::size_t readingsLeft() const;
};

} // namespace reloki
