#include "SwarmCsv.h"
#include "SwarmPose.h"

#include <algorithm>

#include <gtest/gtest.h>

using namespace reloki;

namespace {

void expectAngles(const YawPitchRoll &actual, const YawPitchRoll &expected)
{
    EXPECT_NEAR(actual.yawDeg, expected.yawDeg, 1e-9);
    EXPECT_NEAR(actual.pitchDeg, expected.pitchDeg, 1e-9);
    EXPECT_NEAR(actual.rollDeg, expected.rollDeg, 1e-9);
}

} // namespace

TEST(SwarmPose, YawTurnsAboutZFirst)
{
    const Eigen::Quaterniond q = quaternionFromYawPitchRoll({90.0, 0.0, 0.0});
    EXPECT_TRUE((q * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(SwarmPose, PitchThenRollAreAboutTheTurnedAxes)
{
    // Yaw 90 then pitch 90: the board's x points down (pitch about the turned y).
    const Eigen::Quaterniond q = quaternionFromYawPitchRoll({90.0, 90.0, 0.0});
    EXPECT_TRUE((q * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
    // Roll 90 alone turns the board's y up.
    const Eigen::Quaterniond roll = quaternionFromYawPitchRoll({0.0, 0.0, 90.0});
    EXPECT_TRUE((roll * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
}

TEST(SwarmPose, AnglesSurviveTheRoundTrip)
{
    for (const YawPitchRoll angles :
         {YawPitchRoll{0, 0, 0}, YawPitchRoll{-170, 30, 100}, YawPitchRoll{179, -89, -179}, YawPitchRoll{45, 10, -20}})
        expectAngles(yawPitchRollFromQuaternion(quaternionFromYawPitchRoll(angles)), angles);
}

TEST(SwarmPose, GimbalLockPutsTheTurnInYaw)
{
    expectAngles(yawPitchRollFromQuaternion(quaternionFromYawPitchRoll({30.0, 90.0, 0.0})), {30.0, 90.0, 0.0});
}

TEST(SwarmPose, OrientationErrorIsTheAngleBetween)
{
    EXPECT_NEAR(orientationErrorDeg(quaternionFromYawPitchRoll({10, 0, 0}), quaternionFromYawPitchRoll({-20, 0, 0})),
                30.0, 1e-9);
    const Eigen::Quaterniond q = quaternionFromYawPitchRoll({10, 20, 30});
    Eigen::Quaterniond negated(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_NEAR(orientationErrorDeg(q, negated), 0.0, 1e-6);
}

TEST(SwarmPose, StatusNamesRoundTrip)
{
    EXPECT_EQ(swarmStatusName(SwarmStatus::Ok), "ok");
    EXPECT_EQ(swarmStatusName(SwarmStatus::Unplaced), "unplaced");
    EXPECT_EQ(swarmStatusName(SwarmStatus::Underdetermined), "underdetermined");
    for (SwarmStatus status : {SwarmStatus::Ok, SwarmStatus::Unplaced, SwarmStatus::Underdetermined})
        EXPECT_EQ(swarmStatusFromName(swarmStatusName(status)), status);
    EXPECT_FALSE(swarmStatusFromName("placed").has_value());
}

TEST(SwarmCsv, ARowHoldsThePoseInTheHeadersOrder)
{
    SwarmPose pose;
    pose.hostTimeS = 12.5;
    pose.boardId = 2;
    pose.referenceBoardId = 3;
    pose.positionM = {1.0, -2.0, 0.5};
    pose.sigmaPositionM = 0.25;
    pose.status = SwarmStatus::Ok;
    EXPECT_EQ(formatSwarmRow(pose), "12.5,2,1,-2,0.5,0,0,0,0.25,ok");
    EXPECT_EQ(formatSwarmTruth(pose.positionM, pose.orientation), "1,-2,0.5,0,0,0");
}

TEST(SwarmCsv, AnUnplacedBoardsPoseCellsAreEmpty)
{
    SwarmPose pose;
    pose.hostTimeS = 1.0;
    pose.boardId = 4;
    pose.status = SwarmStatus::Unplaced;
    EXPECT_EQ(formatSwarmRow(pose), "1,4,,,,,,,,unplaced");
    EXPECT_EQ(std::count(kSwarmCsvHeader.begin(), kSwarmCsvHeader.end(), ','), 9);
}
