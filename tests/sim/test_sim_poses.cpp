// Every simulated board's pose: position and orientation over time, the
// direction a board measures through its full rotation, and the ground
// truth of one board in another's frame.
#include "Angles.h"
#include "Direction.h"
#include "SimWorld.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace reloki;
using namespace reloki::sim;

namespace {

constexpr std::uint64_t kSecond = 1'000'000;

ScenarioConfig paperScenario()
{
    ScenarioConfig config;
    config.seed = 3;
    return config;
}

ScenarioConfig sweepScenario()
{
    ScenarioConfig config;
    config.kind = ScenarioKind::Sweep;
    config.sweep = *SweepGrid::named("coarse");
    return config;
}

Pose turned(double yawDeg, double pitchDeg, double rollDeg)
{
    Pose pose;
    pose.position = Eigen::Vector3d(0.4, -1.2, 0.3);
    pose.yawRad = degToRad(yawDeg);
    pose.pitchRad = degToRad(pitchDeg);
    pose.rollRad = degToRad(rollDeg);
    return pose;
}

} // namespace

TEST(SimPoses, BoardFrameIsTheTransposedRotation)
{
    const Eigen::Vector3d world(1.5, -0.7, 2.2);
    for (const Pose &pose : {turned(30, 0, 0), turned(-120, 25, 0), turned(75, -40, 15), turned(0, 0, -60)}) {
        const Eigen::Vector3d expected = pose.rotation().transpose() * world;
        EXPECT_LT((pose.toBoardFrame(world) - expected).norm(), 1e-12);
        EXPECT_LT((pose.orientation().conjugate() * world - expected).norm(), 1e-12);
    }
}

TEST(SimPoses, RotationTurnsYawThenPitchThenRoll)
{
    // Yaw 90: the board's x is the world's y. Pitch 90 after it: the board
    // noses down, its x is the world's -z. All three: the axis-angle product.
    const Pose yaw = turned(90, 0, 0);
    EXPECT_LT((yaw.rotation() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
    const Pose yawPitch = turned(90, 90, 0);
    EXPECT_LT((yawPitch.rotation() * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitZ()).norm(), 1e-12);
    const Pose all = turned(20, 30, 40);
    const Eigen::Matrix3d expected = (Eigen::AngleAxisd(degToRad(20), Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(degToRad(30), Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(degToRad(40), Eigen::Vector3d::UnitX()))
                                         .toRotationMatrix();
    EXPECT_LT((all.rotation() - expected).norm(), 1e-12);
}

TEST(SimPoses, YawOnlyBoardTakesTheArithmeticItAlwaysDid)
{
    // Byte for byte the readings of a board turned about z alone: the same
    // products and sums as before boards could pitch or roll.
    const Pose pose = turned(-37.5, 0, 0);
    const Eigen::Vector3d w(2.25, -1.125, 0.6);
    const double c = std::cos(pose.yawRad);
    const double s = std::sin(pose.yawRad);
    const Eigen::Vector3d local = pose.toBoardFrame(w);
    EXPECT_EQ(local.x(), c * w.x() + s * w.y());
    EXPECT_EQ(local.y(), -s * w.x() + c * w.y());
    EXPECT_EQ(local.z(), w.z());
}

TEST(SimPoses, PaperRobotsFaceTheirWayOnTheFloor)
{
    const SimWorld world(paperScenario());
    for (std::uint64_t t = 1 * kSecond; t <= 40 * kSecond; t += 3 * kSecond) {
        for (std::uint16_t id : {1, 2}) {
            const Pose now = world.poseAt(id, t);
            const Pose later = world.poseAt(id, t + 10'000);
            const Eigen::Vector3d travel = later.position - now.position;
            EXPECT_NEAR(std::cos(now.yawRad), travel.x() / travel.head<2>().norm(), 0.02) << id << " at " << t;
            EXPECT_NEAR(std::sin(now.yawRad), travel.y() / travel.head<2>().norm(), 0.02) << id << " at " << t;
            EXPECT_EQ(now.pitchRad, 0.0); // upright: robots on a floor
            EXPECT_EQ(now.rollRad, 0.0);
        }
        const Pose receiver = world.poseAt(3, t);
        EXPECT_EQ(receiver.position, Eigen::Vector3d::Zero());
        EXPECT_TRUE(receiver.orientation().isApprox(Eigen::Quaterniond::Identity()));
    }
}

TEST(SimPoses, EveryBoardHasAPoseAndEachIsSeenInTheOthersFrame)
{
    const SimWorld world(paperScenario());
    const std::uint64_t t = 7 * kSecond + 250'000;
    const std::map<std::uint16_t, Pose> poses = world.posesAt(t);
    ASSERT_EQ(poses.size(), 3u);
    for (const auto &[a, poseA] : poses) {
        for (const auto &[b, poseB] : poses) {
            const RelativePose relative = world.poseInFrameOf(a, b, t);
            // A's pose composed with B-in-A gives B's pose in the world.
            const Eigen::Vector3d position = poseA.position + poseA.rotation() * relative.position;
            EXPECT_LT((position - poseB.position).norm(), 1e-12) << a << " sees " << b;
            const Eigen::Quaterniond orientation = poseA.orientation() * relative.orientation;
            EXPECT_LT(orientation.angularDistance(poseB.orientation()), 1e-12) << a << " sees " << b;
            if (a == b)
                continue;
            // What A measures of B is B's origin in A's frame.
            const RelativeGeometry measured = world.relativeAt(a, b, t);
            EXPECT_NEAR(measured.rangeM, relative.position.norm(), 1e-12);
            EXPECT_LT((measured.direction - relative.position.normalized()).norm(), 1e-12);
        }
    }
}

TEST(SimPoses, SweepRigPansAndTiltsTheSourceIntoItsCell)
{
    const ScenarioConfig config = sweepScenario();
    bool pitched = false;
    for (std::size_t index = 0; index < config.sweep.cellCount(); ++index) {
        const SweepCell cell = config.sweep.cell(index);
        const Pose rig = sweepRigPose(cell);
        EXPECT_EQ(rig.position, Eigen::Vector3d::Zero());
        EXPECT_EQ(rig.rollRad, 0.0);
        pitched = pitched || std::abs(rig.pitchRad) > 0.1;
        const Eigen::Vector3d seen = rig.toBoardFrame(Eigen::Vector3d(cell.rangeM, 0.0, 0.0));
        EXPECT_NEAR(seen.norm(), cell.rangeM, 1e-12);
        EXPECT_LT((seen.normalized() - directionFromAzEl(cell.panRad, cell.tiltRad)).norm(), 1e-12)
            << "cell " << index << " pan " << radToDeg(cell.panRad) << " tilt " << radToDeg(cell.tiltRad);
    }
    EXPECT_TRUE(pitched);
}

TEST(SimPoses, SweepWorldPutsTheBoardsWhereItsCellIs)
{
    const ScenarioConfig config = sweepScenario();
    const SimWorld world(config);
    const SweepCell first = config.sweep.cell(0);
    const RelativeGeometry seen = world.relativeAt(1, 2, 0);
    EXPECT_NEAR(seen.rangeM, first.rangeM, 1e-12);
    EXPECT_LT((seen.direction - directionFromAzEl(first.panRad, first.tiltRad)).norm(), 1e-12);
    const RelativePose source = world.poseInFrameOf(1, 2, 0);
    EXPECT_LT((source.position - first.rangeM * seen.direction).norm(), 1e-12);
}
