#include "SwarmPlacement.h"

#include <QCoreApplication>

#include <cmath>

namespace reloki {

namespace {

QString tr(const char *text) { return QCoreApplication::translate("SwarmPlacement", text); }

/// The board a board with a free rotation hangs on: when the swarm holds
/// only two boards with a position, the other one; else unknown (0).
std::uint16_t lineBoardOf(const SwarmPose &pose, const SwarmView &swarm)
{
    std::uint16_t other = 0;
    int positioned = 0;
    for (const SwarmPose &p : swarm.poses) {
        if (!hasSwarmPosition(p))
            continue;
        ++positioned;
        if (p.boardId != pose.boardId)
            other = p.boardId;
    }
    return positioned == 2 ? other : 0;
}

QString freeRotationText(const SwarmPose &pose, const SwarmView &swarm)
{
    // Upright leaves a board its yaw alone, which its own estimate of any
    // placed board fixes: free only while it has none in the window.
    if (swarm.upright)
        return tr("board %1: yaw free").arg(pose.boardId);
    const std::uint16_t line = lineBoardOf(pose, swarm);
    return line != 0 ? tr("board %1: rotation about its line to board %2 free").arg(pose.boardId).arg(line)
                     : tr("board %1: rotation about its line to the board that sees it free").arg(pose.boardId);
}

} // namespace

const SwarmPose *swarmPoseOf(const SwarmView &swarm, std::uint16_t boardId)
{
    for (const SwarmPose &pose : swarm.poses)
        if (pose.boardId == boardId)
            return &pose;
    return nullptr;
}

bool hasSwarmPosition(const SwarmPose &pose)
{
    return pose.status != SwarmStatus::Unplaced && pose.positionM.allFinite();
}

Eigen::Vector3d toSwarmFrame(const SwarmPose &pose, const Eigen::Vector3d &inBoard)
{
    return pose.positionM + pose.orientation.normalized() * inBoard;
}

QString swarmPlacementReason(const SwarmPose &pose, const SwarmView &swarm)
{
    switch (pose.status) {
    case SwarmStatus::Ok:
        return {};
    case SwarmStatus::Unplaced:
        return tr("board %1 not placed: not seen by enough boards").arg(pose.boardId);
    case SwarmStatus::Underdetermined:
        break;
    }
    const QString why = swarm.upright ? tr(" (it has heard no placed board lately)")
                                      : tr(" (only one board sees it; tick \u201cBoards are upright\u201d if they "
                                           "stand on a floor)");
    return freeRotationText(pose, swarm) + why;
}

QString swarmBoardLabel(const SwarmPose &pose, const SwarmView &swarm)
{
    if (pose.status == SwarmStatus::Underdetermined)
        return freeRotationText(pose, swarm);
    return tr("board %1").arg(pose.boardId);
}

} // namespace reloki
