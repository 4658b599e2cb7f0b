#pragma once

#include "Result.h"

#include <QString>

#include <cstdint>
#include <functional>
#include <vector>

namespace reloki::bench {

/// How much work each hot path gets: the quick run keeps the whole of
/// `reloki bench --quick` well inside half a minute on a release build, the
/// full run inside five minutes.
struct HotPathWorkload {
    double sessionS = 0.0; ///< the simulated three-board session (paper scenario)
    int exactEstimates = 0;
    int mlEstimates = 0;
    double minPipelineS = 0.0; ///< the pipeline replays the session until this much time has passed
    /// The busy board: one listener hearing 32 neighbours at 50 RPP/s each
    /// (the window bench's load, doubled), simulated for this long; the
    /// first busyWarmUpS go in untimed, busyPasses times.
    double busySessionS = 0.0;
    double busyWarmUpS = 0.0;
    int busyPasses = 0;
    int seeks = 0;
    int covmapRuns = 0;
    int decimationFrames = 0;

    static HotPathWorkload quick();
    static HotPathWorkload full();
};

/// One row of the hot-path table. `key` is its name in the JSON; budgets
/// are docs/performance.md's (NaN: none).
struct HotPathFigure {
    HotPathFigure();
    HotPathFigure(QString pathName, QString jsonKey);

    QString path;
    QString key;
    double value;
    QString unit;
    double budget;
    bool higherIsBetter = true;
    double wallS;
    double cpuS;
    QString how;

    /// "met", "MISSED", or "-" without a budget or a figure.
    QString verdict() const;
    /// ">= B" or "< B", "-" without a budget.
    QString budgetText() const;
    /// A figure as the table prints it: 4 significant digits from a
    /// million, else 0, 2 or 4 decimals by size; "-" when not finite.
    static QString compact(double value);
};

/// Everything one run measured, and the session it ran on.
struct HotPathRun {
    std::vector<HotPathFigure> figures;
    double simulationS = 0.0; ///< wall seconds the session took to simulate
    std::size_t boards = 0;
    std::uint64_t frames = 0;
    std::uint64_t rppReports = 0;
};

/// Measures the station's hot paths headless on a simulated paper-scenario
/// session: frame decoding, the estimators, the pipeline, recording (into
/// `recordingPath`, which must not exist), replay and seek, the covariance
/// map and chart decimation. `progress` is told each stage's name as it
/// starts. The error names the stage that failed ("recording: ...").
Result<HotPathRun> measureHotPaths(const HotPathWorkload &work, const QString &recordingPath,
                                   const std::function<void(const char *stage)> &progress);

} // namespace reloki::bench
