// The cost of one bearing estimate (budget: under 300 ns on one core).
#include "Angles.h"
#include "ArrayGeometry.h"
#include "BearingEstimator.h"
#include "Direction.h"
#include "MeasurementModel.h"
#include "MlBearingEstimator.h"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

using namespace reloki;

namespace {

// Phases of realistic shape: random directions, a random common phase and
// 4 deg of per-antenna noise, so masks and wrapping vary as on a board.
std::vector<std::array<double, 4>> makePhases(const ArrayGeometry &geometry, std::size_t count)
{
    std::mt19937_64 rng(42);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> common(-kPi, kPi);
    std::vector<std::array<double, 4>> phases;
    phases.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        const Eigen::Vector3d u = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
        std::array<double, 4> phi = idealPhasesOfArrival(geometry, u, common(rng));
        for (double &p : phi)
            p += degToRad(4.0) * normal(rng);
        phases.push_back(phi);
    }
    return phases;
}

// Estimates 4096 readings in turn, as long as the benchmark asks.
template <typename Estimator>
void runEstimates(benchmark::State &state, const Estimator &estimator, const ArrayGeometry &geometry)
{
    const auto phases = makePhases(geometry, 4096);
    std::size_t i = 0;
    for (auto _ : state) {
        BearingEstimate result = estimator.estimate(phases[i++ & 4095]);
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

void BM_EstimateExactRta(benchmark::State &state) { estimate(state, *ArrayGeometry::rta(kChannel5), IncidenceModel::Exact); }
void BM_EstimatePaperRta(benchmark::State &state) { estimate(state, *ArrayGeometry::rta(kChannel5), IncidenceModel::Paper); }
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
