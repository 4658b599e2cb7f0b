// scene3d/content: what the 3D view draws, from a snapshot (the neighbour
// markers) and from the covariance map shown (the coverage sphere).

#include "CovarianceHeatmap.h"
#include "SceneCoverage.h"
#include "SceneNeighbours.h"
#include "SceneSwarm.h"
#include "StationColours.h"

#include <QTest>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace reloki;

namespace {

constexpr qint64 kNowUs = 100'000'000;

qint64 secondsAgo(double s) { return kNowUs - static_cast<qint64>(s * 1e6); }

NeighbourView neighbour(int slot, std::uint16_t id, double silentS, const Eigen::Vector3d &position)
{
    NeighbourView view;
    view.slot = slot;
    view.neighbourId = id;
    view.lastSeenHostUs = secondsAgo(silentS);
    view.rateHz = 20.0;
    view.latest.twrOk = true;
    view.latest.station.status = BearingStatus::Ok;
    view.latest.station.azEl = {0.0, 0.0};
    view.latest.position = position;
    view.latest.rangeM = position.norm();
    view.trail.push_back({secondsAgo(silentS + 1.0), position * 0.5, Eigen::Vector3d::Constant(0.25)});
    view.trail.push_back({secondsAgo(silentS), position, Eigen::Vector3d::Constant(0.5)});
    return view;
}

StationSnapshot snapshotOf(std::vector<NeighbourView> neighbours)
{
    StationSnapshot snapshot;
    snapshot.takenHostUs = kNowUs;
    snapshot.neighbours = std::move(neighbours);
    return snapshot;
}

CellFigures cellWith(double rangeM, double panDeg, double tiltDeg, std::optional<double> gcErr)
{
    CellFigures figures;
    figures.cell = SweepCellTruth{rangeM, panDeg, tiltDeg};
    figures.readings = 10;
    figures.gcErrDeg = gcErr;
    return figures;
}

} // namespace

class TestSceneContent : public QObject {
    Q_OBJECT
private slots:
    void markersAreTheFrameBoardsNeighboursWithTheirTrails();
    void aSilentNeighbourFadesThenVanishes();
    void aBoardAwayHasItsMarkersGreyed();
    void withoutABearingTheMarkerStaysAtItsLastTrailPoint();
    void filteredMarkersFollowTheTrack();
    void coverageDrawsTheShownRangesCellsOnItsSphere();
    void noMapNoCoverage();
    void swarmBoardsAreDrawnAtTheirPosesWithTheirIds();
    void swarmNeighboursAreCarriedIntoTheReferenceFrame();
    void noSwarmFrameNoSwarmBoards();
};

namespace {

SwarmPose swarmPose(std::uint16_t id, SwarmStatus status, const Eigen::Vector3d &position, double yawDeg)
{
    SwarmPose pose;
    pose.boardId = id;
    pose.referenceBoardId = 1;
    pose.status = status;
    pose.positionM = position;
    pose.orientation = quaternionFromYawPitchRoll({yawDeg, 0.0, 0.0});
    pose.sigmaPositionM = status == SwarmStatus::Unplaced ? std::numeric_limits<double>::quiet_NaN() : 0.1;
    return pose;
}

/// Boards 1 (reference), 2 (placed, turned 90 deg), 3 (a rotation free) and 4 (not placed) in slots 0..3.
StationSnapshot swarmSnapshot(std::vector<NeighbourView> neighbours)
{
    StationSnapshot snapshot = snapshotOf(std::move(neighbours));
    SwarmView swarm;
    swarm.referenceBoardId = 1;
    swarm.poses = {swarmPose(1, SwarmStatus::Ok, Eigen::Vector3d::Zero(), 0.0),
                   swarmPose(2, SwarmStatus::Ok, {3.0, 0.0, 0.0}, 90.0),
                   swarmPose(3, SwarmStatus::Underdetermined, {0.0, 2.0, 0.0}, 0.0),
                   swarmPose(4, SwarmStatus::Unplaced, Eigen::Vector3d::Constant(std::nan("")), 0.0)};
    swarm.trails = {{2, {{2.0, 0.0, 0.0}, {2.5, 0.0, 0.0}}}};
    snapshot.swarm = swarm;
    for (int slot = 0; slot < 4; ++slot) {
        BoardView board;
        board.slot = slot;
        board.state = BoardState::Connected;
        board.info = proto::BoardInfo{};
        board.info->boardId = static_cast<std::uint16_t>(slot + 1);
        snapshot.boards.push_back(board);
    }
    return snapshot;
}

} // namespace

void TestSceneContent::swarmBoardsAreDrawnAtTheirPosesWithTheirIds()
{
    const std::vector<SwarmBoardMarker> boards = SceneSwarm::boards(swarmSnapshot({}));
    // The board not placed has no position to be drawn at.
    QCOMPARE(boards.size(), std::size_t{3});
    QCOMPARE(boards[0].boardId, std::uint16_t{1});
    QCOMPARE(QString::fromStdString(boards[0].label), QStringLiteral("board 1"));
    QCOMPARE(boards[1].position, Eigen::Vector3d(3.0, 0.0, 0.0));
    QCOMPARE(boards[1].sigmaPositionM, 0.1);
    QVERIFY(boards[1].settled);
    QCOMPARE(boards[1].trail.size(), std::size_t{2});
    QCOMPARE(boards[1].colour, StationColours::board(1));
    QVERIFY(!boards[2].settled);
    QVERIFY2(QString::fromStdString(boards[2].label).startsWith(QStringLiteral("board 3: rotation")),
             boards[2].label.c_str());
}

void TestSceneContent::swarmNeighboursAreCarriedIntoTheReferenceFrame()
{
    // Board 2 (slot 1), at (3, 0, 0) turned 90 deg, hears #5 one metre ahead
    // of it: in board 1's frame that is (3, 1, 0). Boards 3 (a rotation
    // free) and 4 (not placed) have their neighbours wait.
    const std::vector<NeighbourMarker> markers = SceneSwarm::neighbours(
        swarmSnapshot({neighbour(1, 5, 0.0, {1.0, 0.0, 0.0}), neighbour(2, 7, 0.0, {1.0, 0.0, 0.0}),
                       neighbour(3, 6, 0.0, {1.0, 0.0, 0.0}), neighbour(1, 1, 0.0, {0.0, 3.0, 0.0})}),
        std::nullopt, 10.0);
    QCOMPARE(markers.size(), std::size_t{2});
    const auto markerOf = [&](std::uint16_t id) {
        return std::find_if(markers.begin(), markers.end(), [&](const auto &m) { return m.neighbourId == id; });
    };
    const auto five = markerOf(5);
    QVERIFY(five != markers.end());
    QCOMPARE(five->slot, 1);
    QVERIFY((five->position - Eigen::Vector3d(3.0, 1.0, 0.0)).norm() < 1e-12);
    QVERIFY((five->trail.front().position - Eigen::Vector3d(3.0, 0.5, 0.0)).norm() < 1e-12);
    QVERIFY(five->labelled);
    // Board 2's estimate of board 1, a placed board of the swarm: drawn, but
    // board 1's own label names it.
    const auto one = markerOf(1);
    QVERIFY(one != markers.end());
    QVERIFY(!one->labelled);
}

void TestSceneContent::noSwarmFrameNoSwarmBoards()
{
    StationSnapshot snapshot = swarmSnapshot({neighbour(0, 5, 0.0, {1.0, 0.0, 0.0})});
    snapshot.swarm.reset();
    QVERIFY(SceneSwarm::boards(snapshot).empty());
    QVERIFY(SceneSwarm::neighbours(snapshot, std::nullopt, 10.0).empty());
}

void TestSceneContent::markersAreTheFrameBoardsNeighboursWithTheirTrails()
{
    const StationSnapshot snapshot =
        snapshotOf({neighbour(0, 7, 0.0, {2.0, 0.0, 0.0}), neighbour(1, 8, 0.0, {0.0, 2.0, 0.0}),
                    neighbour(0, 9, 0.0, {1, 1, 0})});
    const std::vector<NeighbourMarker> markers = SceneNeighbours::markers(snapshot, 0, NeighbourKey{0, 9}, 30.0);
    QCOMPARE(markers.size(), std::size_t{2});
    QCOMPARE(markers[0].neighbourId, std::uint16_t{7});
    QCOMPARE(markers[0].colour, StationColours::neighbour(NeighbourKey{0, 7}));
    QVERIFY(!markers[0].selected);
    QVERIFY(markers[1].selected);
    QCOMPARE(markers[0].position, Eigen::Vector3d(2.0, 0.0, 0.0));
    QCOMPARE(markers[0].trailSpanS, 30.0);
    QCOMPARE(markers[0].staleFactor, 0.0);
    QVERIFY(markers[0].hasBearing);
    QCOMPARE(markers[0].rangeM, 2.0);
    QCOMPARE(markers[0].trail.size(), std::size_t{2});
    QCOMPARE(markers[0].trail[0].ageS, 1.0);
    QCOMPARE(markers[0].trail[1].ageS, 0.0);
    QVERIFY(!markers[0].covariance);
}

void TestSceneContent::aSilentNeighbourFadesThenVanishes()
{
    const double halfway = (SceneNeighbours::kStaleAfterS + SceneNeighbours::kVanishAfterS) / 2.0;
    const StationSnapshot snapshot =
        snapshotOf({neighbour(0, 1, SceneNeighbours::kStaleAfterS / 2.0, {1, 0, 0}),
                    neighbour(0, 2, halfway, {1, 0, 0}), neighbour(0, 3, SceneNeighbours::kVanishAfterS, {1, 0, 0})});
    const std::vector<NeighbourMarker> markers = SceneNeighbours::markers(snapshot, 0, std::nullopt, 10.0);
    QCOMPARE(markers.size(), std::size_t{2});
    QCOMPARE(markers[0].staleFactor, 0.0);
    QCOMPARE(markers[1].staleFactor, 0.5);
    QCOMPARE(markers[1].ageS, halfway);
}

void TestSceneContent::aBoardAwayHasItsMarkersGreyed()
{
    StationSnapshot snapshot = snapshotOf({neighbour(0, 7, 0.5, {2.0, 0.0, 0.0}), neighbour(1, 8, 0.5, {0, 2, 0})});
    snapshot.boards.resize(2);
    snapshot.boards[0].slot = 0;
    snapshot.boards[0].state = BoardState::Reconnecting;
    snapshot.boards[0].info = proto::BoardInfo{};
    snapshot.boards[0].info->boardId = 3;
    snapshot.boards[1].slot = 1;
    snapshot.boards[1].state = BoardState::Connected;
    const std::vector<NeighbourMarker> away = SceneNeighbours::markers(snapshot, 0, std::nullopt, 10.0);
    QCOMPARE(away.size(), std::size_t{1});
    QCOMPARE(away[0].colour.saturation(), 0);
    QCOMPARE(away[0].position, Eigen::Vector3d(2.0, 0.0, 0.0));
    // Its hover says the board is away, as the tables do, not a live age.
    QCOMPARE(QString::fromStdString(away[0].away), QStringLiteral("board 3 away (reconnecting), last seen 1 s ago"));
    const std::vector<NeighbourMarker> live = SceneNeighbours::markers(snapshot, 1, std::nullopt, 10.0);
    QCOMPARE(live.size(), std::size_t{1});
    QVERIFY(live[0].away.empty());
    QCOMPARE(live[0].colour, StationColours::neighbour(NeighbourKey{1, 8}));
}

void TestSceneContent::withoutABearingTheMarkerStaysAtItsLastTrailPoint()
{
    NeighbourView lost = neighbour(0, 4, 0.0, {3.0, 0.0, 0.0});
    lost.latest.station.status = BearingStatus::TooFewRows;
    lost.trail.back().position = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    NeighbourView never = neighbour(0, 5, 0.0, {3.0, 0.0, 0.0});
    never.latest.twrOk = false;
    never.trail.clear();
    const std::vector<NeighbourMarker> markers =
        SceneNeighbours::markers(snapshotOf({lost, never}), 0, std::nullopt, 10.0);
    QCOMPARE(markers.size(), std::size_t{1});
    QVERIFY(!markers[0].hasBearing);
    QCOMPARE(markers[0].position, Eigen::Vector3d(1.5, 0.0, 0.0));
    // The NaN point is left out of the trail.
    QCOMPARE(markers[0].trail.size(), std::size_t{1});
}

void TestSceneContent::filteredMarkersFollowTheTrack()
{
    NeighbourView view = neighbour(0, 6, 0.0, {2.0, 0.0, 0.0});
    TrackState track;
    track.position = {0.0, 0.0, 4.0};
    track.positionCovariance = Eigen::Matrix3d::Identity() * 0.01;
    view.latest.track = track;
    const StationSnapshot snapshot = snapshotOf({view});

    const NeighbourMarker raw = SceneNeighbours::markers(snapshot, 0, std::nullopt, 10.0).at(0);
    QCOMPARE(raw.position, Eigen::Vector3d(2.0, 0.0, 0.0));

    const NeighbourMarker filtered =
        SceneNeighbours::markers(snapshot, 0, std::nullopt, 10.0, TrackDisplay{true, true}).at(0);
    QCOMPARE(filtered.position, Eigen::Vector3d(0.0, 0.0, 4.0));
    QCOMPARE(filtered.rangeM, 4.0);
    QVERIFY(std::abs(filtered.elevationDeg - 90.0) < 1e-9);
    QVERIFY(filtered.covariance);
    QCOMPARE(filtered.trail.at(0).position, Eigen::Vector3d::Constant(0.25));

    const NeighbourMarker noEllipsoid =
        SceneNeighbours::markers(snapshot, 0, std::nullopt, 10.0, TrackDisplay{true, false}).at(0);
    QVERIFY(!noEllipsoid.covariance);
}

void TestSceneContent::coverageDrawsTheShownRangesCellsOnItsSphere()
{
    CovarianceHeatmap heatmap;
    heatmap.setMap({cellWith(1.5, -180, 0, 4.0), cellWith(1.5, -90, 0, 2.0), cellWith(1.5, 0, 0, std::nullopt),
                    cellWith(1.5, 180, 0, 4.0), cellWith(1.5, -180, 30, 1.0), cellWith(3.0, 0, 0, 1.0)});
    const SceneCoverage coverage = sceneCoverageOf(heatmap);
    QCOMPARE(coverage.radiusM, 1.5);
    // The empty cell and pan 180 (the same directions as -180) are left out.
    QCOMPARE(coverage.cells.size(), std::size_t{3});
    for (const CoverageCell &cell : coverage.cells) {
        QVERIFY(cell.azimuthDeg < 180.0);
        QCOMPARE(cell.widthDeg, 90.0);
        QCOMPARE(cell.heightDeg, 30.0);
        QCOMPARE(cell.colour, *heatmap.cellColour(SweepCellTruth{1.5, cell.azimuthDeg, cell.elevationDeg}));
    }
    QVERIFY2(coverage.caption.contains(QStringLiteral("at 1.5 m")), qPrintable(coverage.caption));
}

void TestSceneContent::noMapNoCoverage()
{
    CovarianceHeatmap heatmap;
    const SceneCoverage coverage = sceneCoverageOf(heatmap);
    QVERIFY(coverage.cells.empty());
    QVERIFY(coverage.caption.isEmpty());
}

QTEST_MAIN(TestSceneContent)
#include "test_scene_content.moc"
