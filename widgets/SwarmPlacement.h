#pragma once

// What the views say about a board's place in the swarm frame, and where a
// board's neighbours are in it: one wording for the 3D view, its caption
// and the neighbour table.

#include "StationState.h"

#include <QString>

#include <cstdint>

namespace reloki {

/// The pose of `boardId` in the swarm frame, or nullptr.
const SwarmPose *swarmPoseOf(const SwarmView &swarm, std::uint16_t boardId);
/// Whether `pose` gives its board a position (ok, or with a rotation left free).
bool hasSwarmPosition(const SwarmPose &pose);
/// A point of `pose`'s board frame in the reference board's frame.
Eigen::Vector3d toSwarmFrame(const SwarmPose &pose, const Eigen::Vector3d &inBoard);
/// Why `pose`'s board is not wholly placed, naming board ids: "board 3 not
/// placed: not seen by enough boards", or that its rotation about its line
/// to the one board that sees it is free; empty when it is placed.
QString swarmPlacementReason(const SwarmPose &pose, const SwarmView &swarm);
/// The board's label in the 3D view: "board 3", or "board 3: rotation
/// about its line to board 1 free".
QString swarmBoardLabel(const SwarmPose &pose, const SwarmView &swarm);

} // namespace reloki
