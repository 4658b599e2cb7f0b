#include "SwarmPose.h"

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
