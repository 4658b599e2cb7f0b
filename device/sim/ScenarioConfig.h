#pragma once

#include "ArrayGeometry.h"
#include "SweepGrid.h"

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

// The sweep scenario's grid and cells are the model's (model/SweepGrid.h).
using reloki::SweepCell;
using reloki::SweepGrid;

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
    /// Sweep only: the rig's board carries the hardware (distortion field,
    /// cable and antenna delays) that board N has in the paper scenario with
    /// the same board seed, so that a sweep can learn the correction of a
    /// paper-scenario receiver; it still answers as board 1. Nullopt: its own.
    std::optional<std::uint16_t> rigHardwareOf;
    SweepGrid sweep;
    BenchLoad bench;

    std::uint64_t hardwareSeed() const { return boardSeed.value_or(seed); }
    /// Whose hardware board `boardId` carries (itself but for the rig's).
    std::uint16_t hardwareId(std::uint16_t boardId) const;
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
    /// The boards a station runs of this scenario, the static receiver
    /// first (slot 0 is the frame the 3D view opens on), then by id: every
    /// board of the paper scenario and the sweep, each reporting what it
    /// hears; bench-load's listeners only, as its agents only transmit.
    std::vector<std::uint16_t> stationBoards() const;
    bool transmits(std::uint16_t boardId) const;
    std::optional<std::string> problem() const;

    static constexpr int kMaxAgents = 16;
};

} // namespace reloki::sim
