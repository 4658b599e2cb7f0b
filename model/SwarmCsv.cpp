#include "SwarmCsv.h"

#include "EstimateCsv.h"

#include <cmath>

namespace reloki {

namespace {

std::string poseCells(const Eigen::Vector3d &positionM, const Eigen::Quaterniond &orientation)
{
    const YawPitchRoll angles = yawPitchRollFromQuaternion(orientation);
    std::string cells;
    for (double value : {positionM.x(), positionM.y(), positionM.z(), angles.yawDeg, angles.pitchDeg, angles.rollDeg}) {
        if (!cells.empty())
            cells += ',';
        cells += formatNumber(value);
    }
    return cells;
}

} // namespace

std::string formatSwarmRow(const SwarmPose &pose)
{
    std::string row = formatNumber(pose.hostTimeS) + ',' + std::to_string(pose.boardId) + ',';
    if (pose.status == SwarmStatus::Unplaced)
        row += ",,,,,,,"; // x, y, z, yaw, pitch, roll, sigma
    else
        row += poseCells(pose.positionM, pose.orientation) + ',' +
               (std::isfinite(pose.sigmaPositionM) ? formatNumber(pose.sigmaPositionM) : std::string()) + ',';
    row += swarmStatusName(pose.status);
    return row;
}

std::string formatSwarmTruth(const Eigen::Vector3d &positionM, const Eigen::Quaterniond &orientation)
{
    return poseCells(positionM, orientation);
}

} // namespace reloki
