// The comparison of tracked positions with the truth: RMS at a shift, and
// the lag search (a grid, then a golden-section refinement) finding how far
// behind the truth a track runs.
#include "TrackComparison.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace reloki;

namespace {

/// A neighbour circling at 2 m, one lap in 10 s.
Eigen::Vector3d circle(std::int64_t timeUs)
{
    const double angle = 2.0 * M_PI * static_cast<double>(timeUs) / 10e6;
    return {2.0 * std::cos(angle), 2.0 * std::sin(angle), 0.5};
}

/// Points every 100 ms over 5 s: raw on the truth, filtered `lagUs` behind it.
std::vector<TrackPoint> pointsBehind(std::int64_t lagUs)
{
    std::vector<TrackPoint> points;
    for (std::int64_t t = 1'000'000; t <= 6'000'000; t += 100'000)
        points.push_back(TrackPoint{t, circle(t), circle(t - lagUs), circle(t) + Eigen::Vector3d(0.0, 0.0, 0.1)});
    return points;
}

} // namespace

TEST(TrackComparison, RmsIsTheDistanceToTheTruthAtTheShift)
{
    const std::vector<TrackPoint> points = pointsBehind(40'000);
    EXPECT_NEAR(rmsAgainstTruth(points, &TrackPoint::raw, circle), 0.0, 1e-12);
    EXPECT_NEAR(rmsAgainstTruth(points, &TrackPoint::lowpass, circle), 0.1, 1e-12);
    EXPECT_GT(rmsAgainstTruth(points, &TrackPoint::filtered, circle), 0.04);
    EXPECT_NEAR(rmsAgainstTruth(points, &TrackPoint::filtered, circle, 40'000), 0.0, 1e-12);
    EXPECT_EQ(rmsAgainstTruth({}, &TrackPoint::raw, circle), 0.0);
}

TEST(TrackComparison, TheLagSearchFindsTheShiftToTheMicrosecond)
{
    for (const std::int64_t lag : {0LL, 1'000LL, 37'421LL, 250'500LL, 999'999LL}) {
        const std::vector<TrackPoint> points = pointsBehind(lag);
        EXPECT_NEAR(trackLagUs(points, &TrackPoint::filtered, circle), static_cast<double>(lag), 1.0) << lag;
        EXPECT_EQ(trackLagUs(points, &TrackPoint::raw, circle), 0.0) << lag;
    }
}

TEST(TrackComparison, ATrackAheadOfTheTruthHasNoLag)
{
    // tau >= 0: a track ahead of the truth is searched no further than 0.
    EXPECT_EQ(trackLagUs(pointsBehind(-30'000), &TrackPoint::filtered, circle), 0.0);
}
