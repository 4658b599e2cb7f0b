#include "SwarmEstimator.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

using namespace reloki;

namespace {

struct TruePose {
    Eigen::Vector3d position;
    Eigen::Quaterniond orientation; ///< board -> world
};

/// A world of boards that observe each other, readings made exactly or with noise.
class SwarmWorld {
public:
    void place(std::uint16_t id, const Eigen::Vector3d &position, const YawPitchRoll &angles)
    {
        m_poses[id] = {position, quaternionFromYawPitchRoll(angles)};
    }

    SwarmObservation observe(std::uint16_t observer, std::uint16_t target, double timeS, double sigmaM = 0.05) const
    {
        const TruePose &a = m_poses.at(observer);
        const TruePose &b = m_poses.at(target);
        SwarmObservation o;
        o.hostTimeS = timeS;
        o.observerId = observer;
        o.targetId = target;
        o.positionM = a.orientation.inverse() * (b.position - a.position);
        o.covariance = Eigen::Matrix3d::Identity() * sigmaM * sigmaM;
        return o;
    }

    /// Every board observing every other once, at `timeS`.
    void observeAll(SwarmEstimator &estimator, double timeS) const
    {
        for (const auto &[a, pa] : m_poses)
            for (const auto &[b, pb] : m_poses)
                if (a != b) {
                    EXPECT_TRUE(estimator.add(observe(a, b, timeS)));
                }
    }

    /// `board`'s true pose in `reference`'s frame.
    TruePose inFrameOf(std::uint16_t reference, std::uint16_t board) const
    {
        const TruePose &r = m_poses.at(reference);
        const TruePose &b = m_poses.at(board);
        return {r.orientation.inverse() * (b.position - r.position), r.orientation.inverse() * b.orientation};
    }

private:
    std::map<std::uint16_t, TruePose> m_poses;
};

const SwarmPose &poseOf(const std::vector<SwarmPose> &poses, std::uint16_t id)
{
    for (const SwarmPose &p : poses)
        if (p.boardId == id)
            return p;
    ADD_FAILURE() << "no pose of board " << id;
    return poses.front();
}

SwarmWorld fourBoards()
{
    SwarmWorld world;
    world.place(3, {0.0, 0.0, 0.0}, {20.0, 5.0, -10.0});
    world.place(1, {2.0, 1.0, 0.3}, {100.0, -15.0, 30.0});
    world.place(2, {-1.5, 2.5, -0.2}, {-60.0, 40.0, 0.0});
    world.place(4, {1.0, -3.0, 1.0}, {170.0, 0.0, 80.0});
    return world;
}

} // namespace

TEST(SwarmEstimator, RecoversExactPosesFromNoiseFreeReadings)
{
    const SwarmWorld world = fourBoards();
    SwarmEstimator estimator({.referenceBoardId = 3});
    world.observeAll(estimator, 10.0);
    const std::vector<SwarmPose> poses = estimator.solve(10.0);
    ASSERT_EQ(poses.size(), 4u);
    EXPECT_EQ(poses.front().boardId, 3);
    for (const SwarmPose &pose : poses) {
        const TruePose truth = world.inFrameOf(3, pose.boardId);
        EXPECT_EQ(pose.status, SwarmStatus::Ok) << pose.boardId;
        EXPECT_EQ(pose.referenceBoardId, 3);
        EXPECT_LT((pose.positionM - truth.position).norm(), 1e-6) << pose.boardId;
        EXPECT_LT(orientationErrorDeg(pose.orientation, truth.orientation), 1e-4) << pose.boardId;
        EXPECT_TRUE(std::isfinite(pose.sigmaPositionM));
    }
}

TEST(SwarmEstimator, TwoBoardsLeaveTheRotationAboutTheirLineFree)
{
    SwarmWorld world;
    world.place(1, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
    world.place(2, {3.0, 1.0, 0.0}, {135.0, 0.0, 0.0});
    SwarmEstimator estimator({.referenceBoardId = 1});
    world.observeAll(estimator, 1.0);
    const std::vector<SwarmPose> poses = estimator.solve(1.0);
    const SwarmPose &pose = poseOf(poses, 2);
    EXPECT_EQ(pose.status, SwarmStatus::Underdetermined);
    // The position is fixed all the same, and the board still faces board 1.
    EXPECT_LT((pose.positionM - world.inFrameOf(1, 2).position).norm(), 1e-6);
    const Eigen::Vector3d towardsReference = pose.orientation * world.observe(2, 1, 1.0).positionM;
    EXPECT_LT((towardsReference + pose.positionM).norm(), 1e-6);
}

TEST(SwarmEstimator, UprightFixesTheTwoBoardCase)
{
    SwarmWorld world;
    world.place(1, {0.0, 0.0, 0.0}, {30.0, 0.0, 0.0});
    world.place(2, {3.0, 1.0, 0.5}, {135.0, 0.0, 0.0});
    SwarmEstimator estimator({.referenceBoardId = 1, .upright = true});
    world.observeAll(estimator, 1.0);
    const std::vector<SwarmPose> poses = estimator.solve(1.0);
    const SwarmPose &pose = poseOf(poses, 2);
    const TruePose truth = world.inFrameOf(1, 2);
    EXPECT_EQ(pose.status, SwarmStatus::Ok);
    EXPECT_LT((pose.positionM - truth.position).norm(), 1e-6);
    EXPECT_LT(orientationErrorDeg(pose.orientation, truth.orientation), 1e-4);
    const YawPitchRoll angles = yawPitchRollFromQuaternion(pose.orientation);
    EXPECT_NEAR(angles.yawDeg, 105.0, 1e-4);
    EXPECT_NEAR(angles.pitchDeg, 0.0, 1e-9);
}

TEST(SwarmEstimator, AThirdBoardFixesTheRest)
{
    SwarmWorld world = fourBoards();
    SwarmEstimator estimator({.referenceBoardId = 3});
    for (std::uint16_t a : {1, 2, 3})
        for (std::uint16_t b : {1, 2, 3})
            if (a != b)
                estimator.add(world.observe(a, b, 2.0));
    for (const SwarmPose &pose : estimator.solve(2.0))
        EXPECT_EQ(pose.status, SwarmStatus::Ok) << pose.boardId;
}

TEST(SwarmEstimator, ABoardOnlyOneWaySeenIsUnderdeterminedAndOneSeenByNoneUnplaced)
{
    SwarmWorld world = fourBoards();
    SwarmEstimator estimator({.referenceBoardId = 3});
    estimator.add(world.observe(3, 1, 1.0)); // board 1 never sees anyone: its rotation is free
    estimator.add(world.observe(2, 4, 1.0)); // 2 and 4 see each other, but no board links them to 3
    estimator.add(world.observe(4, 2, 1.0));
    const std::vector<SwarmPose> poses = estimator.solve(1.0);
    EXPECT_EQ(poseOf(poses, 1).status, SwarmStatus::Underdetermined);
    EXPECT_LT((poseOf(poses, 1).positionM - world.inFrameOf(3, 1).position).norm(), 1e-6);
    EXPECT_EQ(poseOf(poses, 2).status, SwarmStatus::Unplaced);
    EXPECT_EQ(poseOf(poses, 4).status, SwarmStatus::Unplaced);
    EXPECT_TRUE(std::isnan(poseOf(poses, 4).sigmaPositionM));
}

TEST(SwarmEstimator, GrossBearingErrorsAndMultipathRangesAreOutvoted)
{
    const SwarmWorld world = fourBoards();
    SwarmEstimator estimator({.referenceBoardId = 3});
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.05);
    int count = 0;
    for (double t = 0.0; t <= 0.5; t += 0.05) {
        for (std::uint16_t a : {1, 2, 3, 4}) {
            for (std::uint16_t b : {1, 2, 3, 4}) {
                if (a == b)
                    continue;
                SwarmObservation o = world.observe(a, b, t);
                o.positionM += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
                if (++count % 7 == 0) // a wrong bearing, 70 degrees off
                    o.positionM = Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ()) * o.positionM;
                else if (count % 11 == 0) // a reflection's path, 2 m longer
                    o.positionM *= 1.0 + 2.0 / o.positionM.norm();
                estimator.add(o);
            }
        }
    }
    const std::vector<SwarmPose> poses = estimator.solve(0.5);
    EXPECT_GT(estimator.gatedInLastSolve(), 20u);
    for (const SwarmPose &pose : poses) {
        const TruePose truth = world.inFrameOf(3, pose.boardId);
        EXPECT_EQ(pose.status, SwarmStatus::Ok);
        EXPECT_LT((pose.positionM - truth.position).norm(), 0.05) << pose.boardId;
        EXPECT_LT(orientationErrorDeg(pose.orientation, truth.orientation), 2.0) << pose.boardId;
    }
}

TEST(SwarmEstimator, BoardsJoinAndLeave)
{
    const SwarmWorld world = fourBoards();
    SwarmEstimatorConfig config{.referenceBoardId = 3};
    SwarmEstimator estimator(config);
    auto observeAmong = [&](std::initializer_list<std::uint16_t> ids, double t) {
        for (std::uint16_t a : ids)
            for (std::uint16_t b : ids)
                if (a != b)
                    estimator.add(world.observe(a, b, t));
    };
    for (double t = 0.0; t < 2.0; t += 0.1)
        observeAmong({1, 2, 3}, t);
    EXPECT_EQ(estimator.solve(2.0).size(), 3u);
    // Board 4 joins: placed once it and a placed board see each other.
    for (double t = 2.0; t < 4.0; t += 0.1)
        observeAmong({1, 2, 3, 4}, t);
    const std::vector<SwarmPose> joined = estimator.solve(4.0);
    ASSERT_EQ(joined.size(), 4u);
    EXPECT_EQ(poseOf(joined, 4).status, SwarmStatus::Ok);
    EXPECT_LT((poseOf(joined, 4).positionM - world.inFrameOf(3, 4).position).norm(), 1e-6);
    // Board 1 leaves: unplaced once its observations are out of the window, then forgotten.
    for (double t = 4.0; t < 8.0; t += 0.1)
        observeAmong({2, 3, 4}, t);
    const std::vector<SwarmPose> left = estimator.solve(4.0 + config.windowS + 0.2);
    EXPECT_EQ(poseOf(left, 1).status, SwarmStatus::Unplaced);
    EXPECT_EQ(poseOf(left, 2).status, SwarmStatus::Ok);
    EXPECT_EQ(estimator.solve(8.0).size(), 3u);
}

TEST(SwarmEstimator, RefusesReadingsItCannotUse)
{
    const SwarmWorld world = fourBoards();
    SwarmEstimator estimator({.referenceBoardId = 3});
    SwarmObservation self = world.observe(1, 2, 0.0);
    self.targetId = 1;
    EXPECT_FALSE(estimator.add(self));
    SwarmObservation notPositive = world.observe(1, 2, 0.0);
    notPositive.covariance = Eigen::Matrix3d::Zero();
    EXPECT_FALSE(estimator.add(notPositive));
    SwarmObservation notFinite = world.observe(1, 2, 0.0);
    notFinite.positionM.x() = std::nan("");
    EXPECT_FALSE(estimator.add(notFinite));
    EXPECT_EQ(estimator.boards(), std::vector<std::uint16_t>{3});
}
