#pragma once

#include "ArrayGeometry.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <QColor>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace reloki {

/// One board as the swarm frame draws it, in the reference board's frame
/// (metres). A plain value: scene3d/content builds these from a snapshot.
struct SwarmBoardMarker {
    std::uint16_t boardId = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    /// Board frame to the reference frame: v_reference = orientation * v_board.
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    /// One standard deviation of the position (m): drawn as a sphere of
    /// that radius around the board; not finite or zero: none.
    double sigmaPositionM = 0.0;
    /// The board's array, drawn at its pose; none: a plain marker alone.
    std::optional<ArrayGeometry> array;
    QColor colour;
    /// What the board's label says: its id, and why its pose is not whole
    /// when a rotation is left free.
    std::string label;
    /// False when a rotation is left free: the array is drawn as wireframe.
    bool settled = true;
    std::vector<Eigen::Vector3d> trail; ///< oldest first
};

} // namespace reloki
