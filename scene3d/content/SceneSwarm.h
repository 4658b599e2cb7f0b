#pragma once

#include "NeighbourMarker.h"
#include "NeighbourSelection.h"
#include "SceneNeighbours.h"
#include "StationState.h"
#include "SwarmBoardMarker.h"

#include <optional>
#include <vector>

namespace reloki {

/// From a snapshot's swarm frame to what the 3D view draws: every board
/// with a position at its pose, and every neighbour of such a board
/// carried from that board's frame into the reference board's.
struct SceneSwarm {
    /// The boards with a position (ok, or with a rotation left free), with
    /// their arrays (as their board_info reports them), labels, colours and
    /// trails; empty while the snapshot has no swarm frame.
    static std::vector<SwarmBoardMarker> boards(const StationSnapshot &snapshot);
    /// SceneNeighbours::markers of every placed board (status ok), each
    /// moved by its board's pose (positions, trails and covariances).
    static std::vector<NeighbourMarker> neighbours(const StationSnapshot &snapshot,
                                                   const std::optional<NeighbourKey> &selected, double trailS,
                                                   TrackDisplay display = {});
};

} // namespace reloki
