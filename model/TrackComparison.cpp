#include "TrackComparison.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace reloki {

double rmsAgainstTruth(const std::vector<TrackPoint> &points, TrackPosition which, const TruthAt &truth,
                       std::int64_t lagUs)
{
    double sum = 0.0;
    for (const TrackPoint &p : points)
        sum += (p.*which - truth(p.timeUs - lagUs)).squaredNorm();
    return points.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(points.size()));
}

double trackLagUs(const std::vector<TrackPoint> &points, TrackPosition which, const TruthAt &truth)
{
    std::int64_t best = 0;
    double bestRms = std::numeric_limits<double>::infinity();
    for (std::int64_t lag = 0; lag <= kMaxTrackLagUs; lag += kTrackLagGridUs) {
        if (const double r = rmsAgainstTruth(points, which, truth, lag); r < bestRms) {
            bestRms = r;
            best = lag;
        }
    }
    double lo = static_cast<double>(std::max<std::int64_t>(0, best - kTrackLagGridUs));
    double hi = static_cast<double>(std::min(kMaxTrackLagUs, best + kTrackLagGridUs));
    const double invPhi = (std::sqrt(5.0) - 1.0) / 2.0;
    auto f = [&](double lag) { return rmsAgainstTruth(points, which, truth, std::llround(lag)); };
    double a = hi - invPhi * (hi - lo);
    double b = lo + invPhi * (hi - lo);
    double fa = f(a);
    double fb = f(b);
    while (hi - lo > 1.0) {
        if (fa < fb) {
            hi = b;
            b = a;
            fb = fa;
            a = hi - invPhi * (hi - lo);
            fa = f(a);
        } else {
            lo = a;
            a = b;
            fa = fb;
            b = lo + invPhi * (hi - lo);
            fb = f(b);
        }
    }
    const double refined = std::round((lo + hi) / 2.0);
    return f(refined) <= bestRms ? refined : static_cast<double>(best);
}

} // namespace reloki
