#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

namespace reloki {

/// One RPP with a bearing: the three positions of a neighbour compared
/// with the truth, at the time the receiver reported it (us).
struct TrackPoint {
    std::int64_t timeUs = 0;
    Eigen::Vector3d raw;      ///< the station's estimate
    Eigen::Vector3d filtered; ///< the station's filtered track
    Eigen::Vector3d lowpass;  ///< the board's low-pass filter of the bearing, at the estimate's range
};

/// Which of a point's positions is compared.
using TrackPosition = Eigen::Vector3d TrackPoint::*;
/// The neighbour's true position at a time (us).
using TruthAt = std::function<Eigen::Vector3d(std::int64_t timeUs)>;

/// The lag search covers 0..1 s on a 1 ms grid, then refines to 1 us.
inline constexpr std::int64_t kMaxTrackLagUs = 1'000'000;
inline constexpr std::int64_t kTrackLagGridUs = 1'000;

/// RMS distance (m) between `which` of the points and the truth `lagUs`
/// earlier; 0 without points.
double rmsAgainstTruth(const std::vector<TrackPoint> &points, TrackPosition which, const TruthAt &truth,
                       std::int64_t lagUs = 0);

/// The shift tau >= 0 (us) that minimises the RMS between `which` and
/// truth(t - tau): a 1 ms grid over 0..1 s, then a golden-section search
/// around the best grid point down to 1 us.
double trackLagUs(const std::vector<TrackPoint> &points, TrackPosition which, const TruthAt &truth);

} // namespace reloki
