#include "SwarmPose.h"

#include "Angles.h"

#include <algorithm>
#include <cmath>

namespace reloki {

std::string_view swarmStatusName(SwarmStatus status)
{
    switch (status) {
    case SwarmStatus::Ok:
        return "ok";
    case SwarmStatus::Unplaced:
        return "unplaced";
    case SwarmStatus::Underdetermined:
        return "underdetermined";
    }
    return "unplaced";
}

std::optional<SwarmStatus> swarmStatusFromName(std::string_view name)
{
    for (SwarmStatus status : {SwarmStatus::Ok, SwarmStatus::Unplaced, SwarmStatus::Underdetermined}) {
        if (swarmStatusName(status) == name)
            return status;
    }
    return std::nullopt;
}

Eigen::Quaterniond quaternionFromYawPitchRoll(const YawPitchRoll &angles)
{
    return Eigen::Quaterniond(Eigen::AngleAxisd(degToRad(angles.yawDeg), Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(degToRad(angles.pitchDeg), Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(degToRad(angles.rollDeg), Eigen::Vector3d::UnitX()));
}

YawPitchRoll yawPitchRollFromQuaternion(const Eigen::Quaterniond &orientation)
{
    // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch), R(1,0) / R(0,0) = tan(yaw),
    // R(2,1) / R(2,2) = tan(roll). Eigen's eulerAngles() ranges its first angle over
    // [0, pi], which is not how a user reads a yaw.
    const Eigen::Matrix3d r = orientation.normalized().toRotationMatrix();
    const double sinPitch = std::clamp(-r(2, 0), -1.0, 1.0);
    YawPitchRoll angles;
    angles.pitchDeg = radToDeg(std::asin(sinPitch));
    if (std::abs(sinPitch) > 1.0 - 1e-12) {
        angles.yawDeg = radToDeg(std::atan2(-r(0, 1), r(1, 1)));
        angles.rollDeg = 0.0;
    } else {
        angles.yawDeg = radToDeg(std::atan2(r(1, 0), r(0, 0)));
        angles.rollDeg = radToDeg(std::atan2(r(2, 1), r(2, 2)));
    }
    return angles;
}

double orientationErrorDeg(const Eigen::Quaterniond &a, const Eigen::Quaterniond &b)
{
    return radToDeg(a.normalized().angularDistance(b.normalized()));
}

} // namespace reloki
