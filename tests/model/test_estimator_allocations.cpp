// The per-estimate path must not touch the heap: this executable counts
// every operator new and checks that estimate() adds none.
#include "ArrayGeometry.h"
#include "BearingEstimator.h"
#include "CorrectionTable.h"
#include "Direction.h"
#include "MeasurementModel.h"
#include "MlBearingEstimator.h"
#include "SimulatedReadings.h"

#include "AllocationCounter.h"

#include <gtest/gtest.h>

using namespace reloki;

namespace {

// Runs 64 estimates of noise-free phases and checks that none allocated.
template <typename Estimator>
void expectEstimatesAllocateNothing(const Estimator &estimator, const ArrayGeometry &geometry)
{
    std::array<std::array<double, 4>, 64> inputs;
    for (std::size_t i = 0; i < inputs.size(); ++i)
        inputs[i] = idealPhasesOfArrival(
            geometry, directionFromAzEl(0.1 * static_cast<double>(i), 0.05 * static_cast<double>(i) - 1.5), 0.3);
    int withBearing = 0;
    const long before = reloki::test::allocationCount();
    for (const auto &phases : inputs) {
        const BearingEstimate estimate = estimator.estimate(phases);
        withBearing += estimate.hasBearing() ? 1 : 0;
    }
    EXPECT_EQ(reloki::test::allocationCount() - before, 0);
    EXPECT_GT(withBearing, 0);
}

} // namespace

TEST(EstimatorAllocations, EstimateAllocatesNothing)
{
    for (const Result<ArrayGeometry> &geometry :
         {ArrayGeometry::rta(*Carrier::forChannel(5)), ArrayGeometry::orthogonal(*Carrier::forChannel(9))}) {
        for (IncidenceModel model : {IncidenceModel::Exact, IncidenceModel::Paper}) {
            EstimatorConfig config;
            config.incidence = model;
            expectEstimatesAllocateNothing(BearingEstimator(*geometry, config), *geometry);
        }
    }
}

TEST(EstimatorAllocations, MlEstimateAllocatesNothing)
{
    for (const Result<ArrayGeometry> &geometry :
         {ArrayGeometry::rta(*Carrier::forChannel(5)), ArrayGeometry::orthogonal(*Carrier::forChannel(9)),
          ArrayGeometry::orthogonal(*Carrier::forChannel(5), 2.0)})
        expectEstimatesAllocateNothing(MlBearingEstimator(*geometry, EstimatorConfig{}), *geometry);
}

TEST(EstimatorAllocations, CorrectedEstimateAllocatesNothing)
{
    // A table learned from readings of every direction with a first-path
    // gap, then the corrected estimate (seven estimates, their look-ups and
    // likelihoods, the node search) of others.
    const ArrayGeometry geometry = *ArrayGeometry::rta(*Carrier::forChannel(5));
    PortableRandom random(21);
    std::vector<CalibrationReading> learning;
    for (const PhaseReading &reading : simulatePhaseReadings(geometry, 20'000, degToRad(5.0), random))
        learning.push_back({reading.phases, reading.truth, 2.0 + reading.truth.z()});
    const CorrectionTable table = *CorrectionTable::learn(geometry, learning);
    ASSERT_GT(table.cellCounts().used, 200);
    const std::vector<PhaseReading> readings = simulatePhaseReadings(geometry, 64, degToRad(5.0), random);
    const BearingEstimator estimator(geometry, EstimatorConfig{});
    int withBearing = 0;
    const long before = reloki::test::allocationCount();
    for (const PhaseReading &reading : readings)
        withBearing += estimateWithCorrection(table, estimator, reading.phases, 2.5).hasBearing() ? 1 : 0;
    EXPECT_EQ(reloki::test::allocationCount() - before, 0);
    EXPECT_GT(withBearing, 32);
}
