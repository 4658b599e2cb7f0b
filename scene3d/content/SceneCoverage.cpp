#include "SceneCoverage.h"

#include "CovarianceHeatmap.h"

#include <algorithm>
#include <cmath>

namespace reloki {

namespace {

constexpr double kSameDirectionDeg = 1e-6;

/// The smallest gap between neighbouring values (the grid's step), or
/// `fallback` with fewer than two.
double stepOf(const std::vector<double> &values, double fallback)
{
    double step = fallback;
    for (std::size_t i = 1; i < values.size(); ++i)
        step = i == 1 ? values[i] - values[i - 1] : std::min(step, values[i] - values[i - 1]);
    return step > 0.0 ? step : fallback;
}

} // namespace

SceneCoverage sceneCoverageOf(const CovarianceHeatmap &heatmap)
{
    SceneCoverage coverage;
    const std::optional<double> range = heatmap.shownRange();
    if (!range)
        return coverage;
    coverage.radiusM = *range;
    const std::vector<double> &pans = heatmap.pans();
    const std::vector<double> &tilts = heatmap.tilts();
    const double width = stepOf(pans, 15.0);
    const double height = stepOf(tilts, 15.0);
    for (const double pan : pans) {
        if (std::abs(pan - 360.0 - pans.front()) < kSameDirectionDeg)
            continue; // +180 is -180
        for (const double tilt : tilts) {
            const std::optional<QColor> colour = heatmap.cellColour(SweepCellTruth{*range, pan, tilt});
            if (colour)
                coverage.cells.push_back(CoverageCell{pan, tilt, width, height, *colour});
        }
    }
    coverage.caption =
        heatmap.isComparison()
            ? CovarianceHeatmap::tr("Sphere: sweep A against B at %1 m (green: A better)").arg(*range, 0, 'f', 1)
            : CovarianceHeatmap::tr("Sphere: %1 at %2 m")
                  .arg(CovarianceHeatmap::metricName(heatmap.metric()).toLower())
                  .arg(*range, 0, 'f', 1);
    return coverage;
}

} // namespace reloki
