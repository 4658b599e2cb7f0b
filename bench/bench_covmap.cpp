// The covariance map of the paper's whole sweep (budget: under 0.5 s):
// pan -180..180 and tilt -90..90 in 15 deg steps, range 1.5..7.5 m in 1 m
// steps (25 x 13 x 7 = 2,275 cells), 50 readings per cell = 113,750
// readings, a few without a bearing, grouped per cell and reduced to the
// figures of pdoa-math.md, "Covariance map".
#include "Angles.h"
#include "CovarianceMap.h"
#include "Direction.h"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

using namespace reloki;

namespace {

struct Reading {
    SweepCellTruth cell;
    std::optional<Eigen::Vector3d> position;
};

// The readings in the order a sweep records them: cell by cell, each one
// the truth with 5 deg of direction noise and 5 cm of range noise; one in
// twenty has no bearing.
std::vector<Reading> paperSweepReadings(int readingsPerCell)
{
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal;
    std::vector<Reading> readings;
    readings.reserve(25u * 13u * 7u * static_cast<std::size_t>(readingsPerCell));
    for (int r = 0; r < 7; ++r)
        for (int t = 0; t < 13; ++t)
            for (int p = 0; p < 25; ++p) {
                const SweepCellTruth cell{1.5 + r, -180.0 + 15.0 * p, -90.0 + 15.0 * t};
                for (int k = 0; k < readingsPerCell; ++k) {
                    if (k % 20 == 19) {
                        readings.push_back({cell, std::nullopt});
                        continue;
                    }
                    const Eigen::Vector3d u = directionFromAzEl(degToRad(cell.panDeg + 5.0 * normal(rng)),
                                                                degToRad(cell.tiltDeg + 5.0 * normal(rng)));
                    readings.push_back({cell, (cell.rangeM + 0.05 * normal(rng)) * u});
                }
            }
    return readings;
}

void BM_PaperSweepCovarianceMap(benchmark::State &state)
{
    const std::vector<Reading> readings = paperSweepReadings(50);
    for (auto _ : state) {
        CovarianceMap map;
        for (const Reading &reading : readings)
            map.addReading(reading.cell, reading.position);
        const std::vector<CellFigures> figures = map.figures();
        benchmark::DoNotOptimize(figures.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(readings.size()));
    state.counters["readings"] = static_cast<double>(readings.size());
}
BENCHMARK(BM_PaperSweepCovarianceMap)->Unit(benchmark::kMillisecond);

// Two such maps compared cell by cell (the RTA against the orthogonal array).
void BM_PaperSweepComparison(benchmark::State &state)
{
    const std::vector<Reading> readings = paperSweepReadings(50);
    CovarianceMap map;
    for (const Reading &reading : readings)
        map.addReading(reading.cell, reading.position);
    const std::vector<CellFigures> figures = map.figures();
    for (auto _ : state) {
        const MapComparison comparison = compareMaps(figures, figures);
        benchmark::DoNotOptimize(comparison.yellow);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(figures.size()));
}
BENCHMARK(BM_PaperSweepComparison)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
