// The covariance map of the paper's whole sweep (budget: under 0.5 s):
// pan -180..180 and tilt -90..90 in 15 deg steps, range 1.5..7.5 m in 1 m
// steps (25 x 13 x 7 = 2,275 cells), 50 readings per cell = 113,750
// readings, a few without a bearing, grouped per cell and reduced to the
// figures of pdoa-math.md, "Covariance map".
#include "CovarianceMap.h"
#include "SimulatedReadings.h"

#include <benchmark/benchmark.h>

#include <vector>

using namespace reloki;

namespace {

// The readings in the order a sweep records them: each one the truth with
// 5 deg of direction noise and 5 cm of range noise; one in twenty has no
// bearing.
std::vector<SweepReading> paperSweepReadings(int readingsPerCell)
{
    std::vector<SweepCellTruth> cells;
    for (int r = 0; r < 7; ++r)
        for (int t = 0; t < 13; ++t)
            for (int p = 0; p < 25; ++p)
                cells.push_back({1.5 + r, -180.0 + 15.0 * p, -90.0 + 15.0 * t});
    PortableRandom random(7);
    return simulateSweepReadings(cells, readingsPerCell, 5.0, 0.05, random);
}

void BM_PaperSweepCovarianceMap(benchmark::State &state)
{
    const std::vector<SweepReading> readings = paperSweepReadings(50);
    for (auto _ : state) {
        CovarianceMap map;
        for (const SweepReading &reading : readings)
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
    const std::vector<SweepReading> readings = paperSweepReadings(50);
    CovarianceMap map;
    for (const SweepReading &reading : readings)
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
