#pragma once

#include "ArrayGeometry.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace reloki::sim {

enum class ScenarioKind : std::uint8_t {
    PaperAgents, ///< "paper-3agents": one static receiver, agents moving around it
    Sweep,       ///< "sweep": the receiver on a virtual pan/tilt rig, one static source
    BenchLoad,   ///< "bench-load": many agents at a fixed RPP rate each, no channel limit
};

std::string_view scenarioName(ScenarioKind kind);
/// The scenarios `reloki sim` serves by name (bench-load is set up in code).
std::optional<ScenarioKind> scenarioFromName(std::string_view name);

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
    /// Time the rig takes to move between cells (the source is silent).
    double settleS = 0.2;

    std::vector<double> pansDeg() const;
    std::vector<double> tiltsDeg() const;
    std::vector<double> rangesM() const;
    std::size_t cellCount() const;
    /// Cell `index` (< cellCount()).
    SweepCell cell(std::size_t index) const;
    /// Nullopt when usable, else what is wrong (names the field).
    std::optional<std::string> problem() const;
};

/// The bench-load scenario: agents 1..agents on the paper scenario's kind
/// of paths, each starting an RPP every 1/rateHz (+-10 % jitter) on its own
/// clock, with no CSMA and no air-time limit, heard by `listeners` static
/// boards (agents + 1 .. agents + listeners). Far beyond what one radio
/// channel carries (about 20 RPP/s in all): it loads the station, not the
/// radio, and is what `reloki-station --bench` runs on.
struct BenchLoad {
    int agents = 16;
    double rateHz = 50.0;
    int listeners = 1;

    std::optional<std::string> problem() const;

    static constexpr int kMaxAgents = 64;
    static constexpr int kMaxListeners = 16;
    static constexpr double kMaxRateHz = 500.0;
};

/// Everything that fixes a simulated world; with the seed, the whole run.
struct ScenarioConfig {
    ScenarioKind kind = ScenarioKind::PaperAgents;
    /// Boards in the paper scenario, the static receiver included (the
    /// paper: 3). The sweep always has two: the rig receiver 1, source 2.
    int agents = 3;
    /// The physical antenna array every simulated board carries.
    ArrayKind array = ArrayKind::Rta;
    std::uint64_t seed = 1;
    /// Seeds only what belongs to the boards themselves (the distortion
    /// field, cable and antenna delays), so that two runs with different
    /// seeds can be the same boards; nullopt: the seed.
    std::optional<std::uint64_t> boardSeed;
    SweepGrid sweep;
    BenchLoad bench;

    std::uint64_t hardwareSeed() const { return boardSeed.value_or(seed); }
    int boardCount() const;
    /// The board `reloki sim --pty` serves unless told otherwise: the
    /// static receiver (paper: board N, sweep: board 1 on the rig,
    /// bench-load: the first listener).
    std::uint16_t defaultBoard() const;
    /// The board that only listens (never initiates RPPs); the first of
    /// them in bench-load.
    std::uint16_t listenerBoard() const;
    /// Every board that only listens, lowest id first.
    std::vector<std::uint16_t> listenerBoards() const;
    bool transmits(std::uint16_t boardId) const;
    std::optional<std::string> problem() const;

    static constexpr int kMaxAgents = 16;
};

} // namespace reloki::sim
