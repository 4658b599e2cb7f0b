// The covariance map of the paper's whole sweep (budget: under 0.5 s):
// pan -180..180 and tilt -90..90 in 15 deg steps, range 1.5..7.5 m in 1 m
// steps (25 x 13 x 7 = 2,275 cells), 50 readings per cell = 113,750
// readings, a few without a bearing, grouped per cell and reduced to the
// figures of pdoa-math.md, "Covariance map".
#include "ArrayGeometry.h"
#include "BearingEstimator.h"
#include "CorrectionTable.h"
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

// One corrected estimate (`reloki covmap --correction` makes one per
// reading): the table of docs/correction.md (learned on the simulated RTA
// board's paper sweep), readings from every direction with 4 deg of phase
// noise. Their phases are not that board's, so the rounds settle where the
// table is gentle and wander where it is steep, much as a sweep's do.
void BM_CorrectedEstimate(benchmark::State &state)
{
    const Result<CorrectionTable> table = loadCorrectionFile(RELOKI_SOURCE_DIR "/docs/covmap/correction-table.json");
    if (!table) {
        state.SkipWithError(table.error().c_str());
        return;
    }
    const ArrayGeometry geometry = *ArrayGeometry::rta(*Carrier::forChannel(5));
    const BearingEstimator estimator(geometry, EstimatorConfig{});
    PortableRandom random(3);
    const std::vector<PhaseReading> readings = simulatePhaseReadings(geometry, 4096, degToRad(4.0), random);
    std::size_t i = 0;
    std::size_t withBearing = 0;
    for (auto _ : state) {
        const PhaseReading &reading = readings[i++ % readings.size()];
        withBearing += estimateWithCorrection(*table, estimator, reading.phases, 2.0).hasBearing() ? 1 : 0;
    }
    benchmark::DoNotOptimize(withBearing);
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CorrectedEstimate)->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
