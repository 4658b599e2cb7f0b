// The cost of one bearing estimate (budget: under 300 ns on one core).
#include "Angles.h"
#include "ArrayGeometry.h"
#include "BearingEstimator.h"
#include "MlBearingEstimator.h"
#include "SimulatedReadings.h"

#include <benchmark/benchmark.h>

#include <vector>

using namespace reloki;

namespace {

// Estimates 4096 readings in turn, as long as the benchmark asks.
template <typename Estimator>
void runEstimates(benchmark::State &state, const Estimator &estimator, const ArrayGeometry &geometry)
{
    // Phases of realistic shape: random directions, a random common phase
    // and 4 deg of per-antenna noise, so masks and wrapping vary as on a board.
    PortableRandom random(42);
    const std::vector<PhaseReading> readings = simulatePhaseReadings(geometry, 4096, degToRad(4.0), random);
    std::size_t i = 0;
    for (auto _ : state) {
        BearingEstimate result = estimator.estimate(readings[i++ & 4095].phases);
        benchmark::DoNotOptimize(result);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void estimate(benchmark::State &state, ArrayGeometry geometry, IncidenceModel model)
{
    EstimatorConfig config;
    config.incidence = model;
    runEstimates(state, BearingEstimator(geometry, config), geometry);
}

// The maximum-likelihood estimator (budget: under 50 us on one core).
void estimateMl(benchmark::State &state, ArrayGeometry geometry)
{
    runEstimates(state, MlBearingEstimator(geometry, EstimatorConfig{}), geometry);
}

const Carrier kChannel5 = *Carrier::forChannel(5);

void BM_EstimateExactRta(benchmark::State &state)
{
    estimate(state, *ArrayGeometry::rta(kChannel5), IncidenceModel::Exact);
}
void BM_EstimatePaperRta(benchmark::State &state)
{
    estimate(state, *ArrayGeometry::rta(kChannel5), IncidenceModel::Paper);
}
void BM_EstimateExactOrthogonal(benchmark::State &state)
{
    estimate(state, *ArrayGeometry::orthogonal(kChannel5), IncidenceModel::Exact);
}

void BM_EstimateMlRta(benchmark::State &state) { estimateMl(state, *ArrayGeometry::rta(kChannel5)); }
void BM_EstimateMlOrthogonal(benchmark::State &state) { estimateMl(state, *ArrayGeometry::orthogonal(kChannel5)); }

} // namespace

BENCHMARK(BM_EstimateExactRta);
BENCHMARK(BM_EstimatePaperRta);
BENCHMARK(BM_EstimateExactOrthogonal);
BENCHMARK(BM_EstimateMlRta);
BENCHMARK(BM_EstimateMlOrthogonal);

BENCHMARK_MAIN();
