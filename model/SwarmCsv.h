#pragma once

#include "SwarmPose.h"

#include <string>
#include <string_view>

namespace reloki {

/// The columns of a swarm CSV (`reloki swarm --csv`, docs/cli.md): one row
/// per board per pose update, in the reference board's frame.
inline constexpr std::string_view kSwarmCsvHeader =
    "host_time_s,board_id,x_m,y_m,z_m,yaw_deg,pitch_deg,roll_deg,sigma_pos_m,status";
/// The truth columns a simulated run adds after them.
inline constexpr std::string_view kSwarmTruthCsvHeader =
    "true_x_m,true_y_m,true_z_m,true_yaw_deg,true_pitch_deg,true_roll_deg";

/// A pose's row (no newline); an unplaced board's pose cells are empty.
std::string formatSwarmRow(const SwarmPose &pose);
/// The truth cells of a row (no leading comma).
std::string formatSwarmTruth(const Eigen::Vector3d &positionM, const Eigen::Quaterniond &orientation);

} // namespace reloki
