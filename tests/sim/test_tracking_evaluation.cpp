// The tracking evaluation of `reloki track`, without the binary: the paper
// scenario's receiver through the station's pipeline, its raw estimates,
// filtered tracks and the board's low-pass filter against the simulator's
// truth, and the lag of the tracks.
#include "TrackingEvaluation.h"

#include <gtest/gtest.h>

using namespace reloki;
using namespace reloki::sim;

namespace {

TrackingEvaluationSettings paperScenario(double durationS)
{
    TrackingEvaluationSettings settings; // the paper scenario, seed 1
    settings.durationS = durationS;
    return settings;
}

TrackingEvaluationResult evaluate(const TrackingEvaluationSettings &settings)
{
    const std::atomic<bool> running{false};
    TrackingEvaluation evaluation(settings);
    EXPECT_EQ(evaluation.run(running), std::nullopt);
    return evaluation.result();
}

} // namespace

TEST(TrackingEvaluation, TheFilteredTracksBeatTheRawEstimatesWithinAnRppPeriod)
{
    const TrackingEvaluationResult result = evaluate(paperScenario(12.0));
    EXPECT_EQ(result.receiver, 3);
    EXPECT_EQ(result.neighboursHeard, 2u);
    ASSERT_EQ(result.neighbours.size(), 2u);
    std::size_t points = 0;
    for (const NeighbourTrackFigures &n : result.neighbours) {
        EXPECT_GT(n.points, 50u) << n.id;
        EXPECT_LE(n.points + n.withoutBearing, n.rpps) << n.id;
        EXPECT_GT(n.figures.rawRmsM, 0.0) << n.id;
        EXPECT_LT(n.figures.filteredRmsM, n.figures.rawRmsM) << n.id;
        EXPECT_GT(n.figures.periodUs, 46'000.0) << n.id; // two agents share the air
        EXPECT_GE(n.figures.lagUs, 0.0) << n.id;
        EXPECT_LE(n.figures.lagUs, n.figures.periodUs) << n.id;
        points += n.points;
    }
    EXPECT_EQ(result.points, points);
    // The target (half the raw RMS) takes longer runs: `reloki track` tests it.
    EXPECT_LT(result.overall.filteredRmsM, result.overall.rawRmsM);
    EXPECT_FALSE(result.correctionProblem);
}

TEST(TrackingEvaluation, ItIsDeterministicAndTheTrackerSettingsReachThePipeline)
{
    const TrackingEvaluationSettings settings = paperScenario(6.0);
    const TrackingEvaluationResult first = evaluate(settings);
    const TrackingEvaluationResult again = evaluate(settings);
    EXPECT_EQ(first.overall.filteredRmsM, again.overall.filteredRmsM);
    EXPECT_EQ(first.overall.lagUs, again.overall.lagUs);
    EXPECT_EQ(first.gated, again.gated);

    // A filter that trusts its model far more smooths harder, so it lags more.
    TrackingEvaluationSettings stiff = settings;
    stiff.tracker.accelerationPsd = settings.tracker.accelerationPsd / 1000.0;
    const TrackingEvaluationResult smoothed = evaluate(stiff);
    EXPECT_EQ(smoothed.overall.rawRmsM, first.overall.rawRmsM);
    EXPECT_NE(smoothed.overall.filteredRmsM, first.overall.filteredRmsM);
    EXPECT_GT(smoothed.overall.lagUs, first.overall.lagUs);
}

TEST(TrackingEvaluation, UncalibratedBiasesMakeTheRawEstimatesWorse)
{
    TrackingEvaluationSettings settings = paperScenario(6.0);
    const TrackingEvaluationResult calibrated = evaluate(settings);
    settings.calibrated = false;
    const TrackingEvaluationResult factory = evaluate(settings);
    EXPECT_GT(factory.overall.rawRmsM, calibrated.overall.rawRmsM);
}

TEST(TrackingEvaluation, AStopRequestEndsTheRunAtOnce)
{
    const std::atomic<bool> stop{true};
    TrackingEvaluation evaluation(paperScenario(60.0));
    EXPECT_EQ(evaluation.run(stop), std::optional<double>(0.0));
    EXPECT_EQ(evaluation.result().points, 0u);
}

TEST(TrackErrorFigures, RatiosAreOverTheRawErrorAndTheLagIsInRppPeriods)
{
    TrackErrorFigures figures;
    EXPECT_EQ(figures.ratio(), 0.0);
    EXPECT_EQ(figures.lowpassRatio(), 0.0);
    EXPECT_EQ(figures.lagPeriods(), 0.0);
    figures.rawRmsM = 0.4;
    figures.filteredRmsM = 0.1;
    figures.lowpassRmsM = 0.2;
    figures.lagUs = 30'000.0;
    figures.periodUs = 60'000.0;
    EXPECT_DOUBLE_EQ(figures.ratio(), 0.25);
    EXPECT_DOUBLE_EQ(figures.lowpassRatio(), 0.5);
    EXPECT_DOUBLE_EQ(figures.lagPeriods(), 0.5);
}
