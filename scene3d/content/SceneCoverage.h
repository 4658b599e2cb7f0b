#pragma once

#include "CoverageCell.h"

#include <QString>

#include <vector>

namespace reloki {

class CovarianceHeatmap;

/// What the 3D view's coverage sphere draws for the heatmap shown: its
/// range's cells in the heatmap's colours (empty cells left out, pan 180
/// left out where -180 is drawn: the same directions), on a sphere of
/// that range, with a caption naming the metric or the comparison.
struct SceneCoverage {
    std::vector<CoverageCell> cells;
    double radiusM = 1.0;
    QString caption;
};

SceneCoverage sceneCoverageOf(const CovarianceHeatmap &heatmap);

} // namespace reloki
