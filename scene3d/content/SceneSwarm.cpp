#include "SceneSwarm.h"

#include "BoardInfo.h"
#include "StationColours.h"
#include "SwarmPlacement.h"

namespace reloki {

namespace {

/// The slot of the board with `boardId`, or -1.
int slotOf(const StationSnapshot &snapshot, std::uint16_t boardId)
{
    for (const BoardView &board : snapshot.boards)
        if (board.info && board.info->boardId == boardId)
            return board.slot;
    return -1;
}

} // namespace

std::vector<SwarmBoardMarker> SceneSwarm::boards(const StationSnapshot &snapshot)
{
    std::vector<SwarmBoardMarker> boards;
    if (!snapshot.swarm)
        return boards;
    const SwarmView &swarm = *snapshot.swarm;
    for (const SwarmPose &pose : swarm.poses) {
        if (!hasSwarmPosition(pose))
            continue;
        SwarmBoardMarker marker;
        marker.boardId = pose.boardId;
        marker.position = pose.positionM;
        marker.orientation = pose.orientation;
        marker.sigmaPositionM = pose.sigmaPositionM;
        marker.settled = pose.status == SwarmStatus::Ok;
        marker.label = swarmBoardLabel(pose, swarm).toStdString();
        const int slot = slotOf(snapshot, pose.boardId);
        marker.colour = StationColours::board(slot >= 0 ? slot : 0);
        if (const BoardView *view = snapshot.board(slot); view && view->info)
            if (Result<ArrayGeometry> array = boardArray(*view->info))
                marker.array = *array;
        for (const SwarmTrail &trail : swarm.trails)
            if (trail.boardId == pose.boardId)
                marker.trail = trail.positionsM;
        boards.push_back(std::move(marker));
    }
    return boards;
}

std::vector<NeighbourMarker> SceneSwarm::neighbours(const StationSnapshot &snapshot,
                                                    const std::optional<NeighbourKey> &selected, double trailS,
                                                    TrackDisplay display)
{
    std::vector<NeighbourMarker> all;
    if (!snapshot.swarm)
        return all;
    for (const BoardView &board : snapshot.boards) {
        const SwarmPose *pose = board.info ? swarmPoseOf(*snapshot.swarm, board.info->boardId) : nullptr;
        // A board with a rotation left free would carry its neighbours
        // through a guess: they wait until it is placed, as its table rows do.
        if (!pose || pose->status != SwarmStatus::Ok)
            continue;
        const Eigen::Matrix3d rotation = pose->orientation.normalized().toRotationMatrix();
        for (NeighbourMarker &marker : SceneNeighbours::markers(snapshot, board.slot, selected, trailS, display)) {
            // A neighbour that is a board of the swarm: that board's label names it.
            const SwarmPose *neighbourPose = swarmPoseOf(*snapshot.swarm, marker.neighbourId);
            marker.labelled = !neighbourPose || !hasSwarmPosition(*neighbourPose);
            marker.position = toSwarmFrame(*pose, marker.position);
            for (NeighbourMarker::TrailPoint &point : marker.trail)
                point.position = toSwarmFrame(*pose, point.position);
            if (marker.covariance)
                marker.covariance = rotation * *marker.covariance * rotation.transpose();
            all.push_back(std::move(marker));
        }
    }
    return all;
}

} // namespace reloki
