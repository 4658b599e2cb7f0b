// The pipeline's per-neighbour tracks (device/NeighbourTracks): what each
// sample carries of its neighbour's filtered track.

#include "Direction.h"
#include "NeighbourTracks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace reloki;

namespace {

constexpr std::uint64_t kPeriodUs = 100'000;

NeighbourSample sampleAt(std::uint16_t neighbour, std::uint64_t deviceUs, const Eigen::Vector3d &position)
{
    NeighbourSample sample;
    sample.neighbourId = neighbour;
    sample.deviceTimeUs = deviceUs;
    sample.hostTimeUs = static_cast<qint64>(deviceUs);
    sample.twrOk = true;
    sample.rangeM = position.norm();
    sample.station.status = BearingStatus::Ok;
    sample.station.direction = position.normalized();
    sample.station.azEl = azElFromDirection(sample.station.direction);
    sample.position = position;
    return sample;
}

} // namespace

TEST(NeighbourTracks, AStaticNeighboursTrackIsCloserThanItsNoisyEstimates)
{
    NeighbourTracks tracks;
    const Eigen::Vector3d truth(3.0, 1.0, 0.5);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 0.2);
    double rawSquared = 0.0;
    double trackSquared = 0.0;
    double firstTrace = 0.0;
    double lastTrace = 0.0;
    const int count = 100;
    for (int n = 0; n < count; ++n) {
        const Eigen::Vector3d measured = truth + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        NeighbourSample sample = sampleAt(5, std::uint64_t(n + 1) * kPeriodUs, measured);
        tracks.apply(sample);
        ASSERT_TRUE(sample.track.has_value());
        EXPECT_EQ(sample.trackOutcome, n == 0 ? TrackOutcome::Started : sample.trackOutcome);
        EXPECT_NE(sample.trackOutcome, TrackOutcome::Rejected);
        if (n == 0)
            firstTrace = sample.track->positionCovariance.trace();
        lastTrace = sample.track->positionCovariance.trace();
        if (n >= count / 2) { // once settled
            rawSquared += (measured - truth).squaredNorm();
            trackSquared += (sample.track->position - truth).squaredNorm();
        }
    }
    EXPECT_LT(std::sqrt(trackSquared), 0.5 * std::sqrt(rawSquared));
    EXPECT_LT(lastTrace, 0.5 * firstTrace);
    EXPECT_EQ(tracks.trackCount(), 1u);
}

TEST(NeighbourTracks, ASampleWithoutABearingCarriesThePredictionAndChangesNothing)
{
    NeighbourTracks tracks;
    NeighbourSample first = sampleAt(2, kPeriodUs, {2.0, 0.0, 0.0});
    tracks.apply(first);
    NeighbourSample lost = sampleAt(2, 2 * kPeriodUs, {2.0, 0.0, 0.0});
    lost.station.status = BearingStatus::TooFewRows;
    lost.position = Eigen::Vector3d::Zero();
    tracks.apply(lost);
    ASSERT_TRUE(lost.track.has_value());
    EXPECT_EQ(lost.trackOutcome, TrackOutcome::Rejected);
    EXPECT_NEAR((lost.track->position - Eigen::Vector3d(2.0, 0.0, 0.0)).norm(), 0.0, 1e-9);
    // No measurement was used: the next one updates the same track.
    NeighbourSample next = sampleAt(2, 3 * kPeriodUs, {2.05, 0.0, 0.0});
    tracks.apply(next);
    EXPECT_EQ(next.trackOutcome, TrackOutcome::Updated);
}

TEST(NeighbourTracks, NeighboursAreTrackedApartAndARebootStartsAfresh)
{
    NeighbourTracks tracks;
    for (int n = 1; n <= 5; ++n) {
        NeighbourSample a = sampleAt(1, std::uint64_t(n) * kPeriodUs, {2.0, 0.0, 0.0});
        NeighbourSample b = sampleAt(2, std::uint64_t(n) * kPeriodUs, {0.0, -3.0, 1.0});
        tracks.apply(a);
        tracks.apply(b);
        EXPECT_LT((a.track->position - Eigen::Vector3d(2.0, 0.0, 0.0)).norm(), 1e-6);
        EXPECT_LT((b.track->position - Eigen::Vector3d(0.0, -3.0, 1.0)).norm(), 1e-6);
    }
    EXPECT_EQ(tracks.trackCount(), 2u);
    // The board rebooted: its clock starts again, and so does every track.
    NeighbourSample afterReboot = sampleAt(1, kPeriodUs, {1.0, 1.0, 0.0});
    afterReboot.newSegment = true;
    tracks.apply(afterReboot);
    EXPECT_EQ(afterReboot.trackOutcome, TrackOutcome::Started);
    EXPECT_EQ(tracks.trackCount(), 1u);
    // Without the reboot mark, time going back is bad input.
    NeighbourSample back = sampleAt(1, kPeriodUs / 2, {1.0, 1.0, 0.0});
    tracks.apply(back);
    EXPECT_EQ(back.trackOutcome, TrackOutcome::Rejected);
    ASSERT_TRUE(back.track.has_value());
    EXPECT_TRUE(back.track->position.allFinite());
}

TEST(NeighbourTracks, ANonFinitePositionIsRejectedAndTheTrackStaysFinite)
{
    NeighbourTracks tracks;
    NeighbourSample first = sampleAt(3, kPeriodUs, {2.0, 2.0, 0.0});
    tracks.apply(first);
    NeighbourSample bad = sampleAt(3, 2 * kPeriodUs, {2.0, 2.0, 0.0});
    bad.position = Eigen::Vector3d(std::nan(""), 0.0, 0.0);
    tracks.apply(bad);
    EXPECT_EQ(bad.trackOutcome, TrackOutcome::Rejected);
    ASSERT_TRUE(bad.track.has_value());
    EXPECT_TRUE(bad.track->position.allFinite());
}
