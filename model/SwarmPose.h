#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string_view>

namespace reloki {

/// Why a board has, or has not, a pose in the swarm frame.
enum class SwarmStatus {
    Ok,              ///< placed: every degree of freedom fixed by observations
    Unplaced,        ///< not linked to the reference board by enough observations
    Underdetermined, ///< linked, but a rotation is left free (two boards with no upright constraint)
};

/// The name of a status as the CSV, the JSON and the recording write it:
/// `ok`, `unplaced`, `underdetermined`.
std::string_view swarmStatusName(SwarmStatus status);
std::optional<SwarmStatus> swarmStatusFromName(std::string_view name);

/// Yaw, pitch and roll in degrees: the rotation Rz(yaw) * Ry(pitch) *
/// Rx(roll) (yaw about z, then pitch about the new y, then roll about the
/// new x), the convention of the swarm CSV and the recording.
struct YawPitchRoll {
    double yawDeg = 0.0;
    double pitchDeg = 0.0;
    double rollDeg = 0.0;
};

/// The rotation of yaw, pitch and roll (degrees).
Eigen::Quaterniond quaternionFromYawPitchRoll(const YawPitchRoll &angles);

/// Yaw, pitch and roll of a rotation: yaw and roll in (-180, 180], pitch in
/// [-90, 90]; at pitch +-90 (gimbal lock) roll is 0 and yaw takes it all.
YawPitchRoll yawPitchRollFromQuaternion(const Eigen::Quaterniond &orientation);

/// The angle of the rotation between two orientations, degrees in [0, 180].
double orientationErrorDeg(const Eigen::Quaterniond &a, const Eigen::Quaterniond &b);

/// One board's pose in the frame of a reference board at one host time.
struct SwarmPose {
    double hostTimeS = 0.0;                              ///< host time of the update, seconds since epoch
    std::uint16_t boardId = 0;                           ///< the board placed
    std::uint16_t referenceBoardId = 0;                  ///< the board whose frame this is
    Eigen::Vector3d positionM = Eigen::Vector3d::Zero(); ///< the board's origin in the reference frame
    /// Rotation from the board's frame to the reference board's frame:
    /// v_reference = orientation * v_board.
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    /// One standard deviation of the position, metres: the square root of
    /// the trace of its covariance (NaN when the board is not placed).
    double sigmaPositionM = 0.0;
    SwarmStatus status = SwarmStatus::Unplaced;
};

} // namespace reloki
