// The physics of the simulated board: determinism, rates, noise, the
// paper's error regions, calibration, ranging and reception.
#include "SimTestSupport.h"

#include "Angles.h"
#include "BearingEstimator.h"
#include "BiasCalibration.h"
#include "Direction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <numeric>

using namespace reloki;
using namespace reloki::sim;
using namespace reloki::sim::testing;

namespace {

constexpr std::uint64_t kSecond = 1'000'000;

ScenarioConfig sweepScenario(double rangeM, int readings, std::uint64_t seed = 7)
{
    ScenarioConfig config;
    config.kind = ScenarioKind::Sweep;
    config.seed = seed;
    config.sweep.rangeMinM = rangeM;
    config.sweep.rangeMaxM = rangeM;
    config.sweep.readingsPerCell = readings;
    config.sweep.settleS = 0.0;
    return config;
}

std::array<double, kAntennaCount> stationPhases(const proto::RppReport &r)
{
    std::array<double, kAntennaCount> phi{};
    for (std::size_t n = 0; n < kAntennaCount; ++n)
        phi[n] = phaseOfArrival(r.antennas[n].i, r.antennas[n].q, r.antennas[n].sfdAngleRad);
    return phi;
}

/// The station's estimator on the board's true geometry, calibrated with
/// the board's true offsets: what is left is the physics.
BearingEstimator calibratedEstimator(const SimulatedBoard &board)
{
    const Carrier carrier = *Carrier::forChannel(5);
    const ArrayGeometry geometry = *ArrayGeometry::fromPositions(board.physics().antennaPositionsM(), carrier);
    EstimatorConfig config;
    const std::array<double, kPairCount> offsets = board.physics().pairOffsetsRad(carrier);
    for (std::size_t p = 0; p < kPairCount; ++p)
        config.biasRad[p] = -offsets[p];
    return BearingEstimator(geometry, config);
}

/// Mean great-circle error (deg) per cell (tilt, pan in whole degrees);
/// a reading with no bearing counts as 180 deg.
std::map<std::pair<int, int>, double> cellErrors(const SimulatedBoard &board, const std::vector<SweepReading> &readings)
{
    const BearingEstimator estimator = calibratedEstimator(board);
    std::map<std::pair<int, int>, std::pair<double, int>> sums;
    for (const SweepReading &r : readings) {
        if (!r.report.twrOk)
            continue;
        const BearingEstimate e = estimator.estimate(stationPhases(r.report));
        const Eigen::Vector3d truth = directionFromAzEl(r.cell.panRad, r.cell.tiltRad);
        auto &cell = sums[{static_cast<int>(std::lround(radToDeg(r.cell.tiltRad))),
                           static_cast<int>(std::lround(radToDeg(r.cell.panRad)))}];
        cell.first += e.hasBearing() ? radToDeg(greatCircleAngle(e.direction, truth)) : 180.0;
        cell.second += 1;
    }
    std::map<std::pair<int, int>, double> means;
    for (const auto &[key, sum] : sums)
        means[key] = sum.first / sum.second;
    return means;
}

bool nearGroundPlaneLobe(int tilt, int pan)
{
    return tilt <= 0 && tilt >= -45 && (std::abs(pan + 30) <= 45 || std::abs(pan - 60) <= 45);
}

double meanOf(const std::map<std::pair<int, int>, double> &cells, const std::function<bool(int, int)> &select)
{
    double sum = 0.0;
    int count = 0;
    for (const auto &[key, error] : cells) {
        if (select(key.first, key.second)) {
            sum += error;
            ++count;
        }
    }
    return count ? sum / count : std::nan("");
}

std::map<std::uint16_t, int> reportsBySource(const std::vector<proto::DecodedFrame> &frames)
{
    std::map<std::uint16_t, int> counts;
    for (const proto::RppReport &r : messagesOf<proto::RppReport>(frames))
        ++counts[r.sourceId];
    return counts;
}

} // namespace

TEST(SimPhysics, SameSeedGivesTheSameBytesWhateverTheChunking)
{
    ScenarioConfig config;
    config.seed = 42;
    SimulatedBoard fine(config, 3);
    SimulatedBoard coarse(config, 3);
    std::vector<std::uint8_t> a;
    std::vector<std::uint8_t> b;
    for (std::uint64_t t = 0; t <= 20 * kSecond; t += 1000)
        fine.advanceTo(t, a);
    Rng steps(5);
    std::uint64_t t = 0;
    while (t < 20 * kSecond) {
        t = std::min<std::uint64_t>(20 * kSecond, t + static_cast<std::uint64_t>(steps.integer(1, 700'000)));
        coarse.advanceTo(t, b);
    }
    ASSERT_GT(a.size(), 20'000u);
    EXPECT_EQ(a, b);
}

TEST(SimPhysics, AnotherSeedGivesAnotherRun)
{
    ScenarioConfig one;
    one.seed = 1;
    ScenarioConfig two;
    two.seed = 2;
    SimulatedBoard a(one, 3);
    SimulatedBoard b(two, 3);
    const auto ra = messagesOf<proto::RppReport>(runBoard(a, 5 * kSecond));
    const auto rb = messagesOf<proto::RppReport>(runBoard(b, 5 * kSecond));
    ASSERT_FALSE(ra.empty());
    ASSERT_FALSE(rb.empty());
    EXPECT_NE(ra.front(), rb.front());
}

TEST(SimPhysics, PaperScenarioGivesEachNeighbourAboutTenRppPerSecond)
{
    const ScenarioConfig config; // paper-3agents
    SimulatedBoard receiver(config, 3);
    const auto frames = runBoard(receiver, 60 * kSecond, 20'000);
    const std::map<std::uint16_t, int> counts = reportsBySource(frames);
    ASSERT_EQ(counts.size(), 2u);
    int total = 0;
    for (const auto &[source, count] : counts) {
        const double rate = count / 60.0;
        EXPECT_GE(rate, 8.0) << "neighbour " << source;
        EXPECT_LE(rate, 12.0) << "neighbour " << source;
        total += count;
    }
    EXPECT_LE(total / 60.0, 20.0);
    EXPECT_GT(total / 60.0, 17.0);
}

TEST(SimPhysics, EveryBoardReportsWhatItReceives)
{
    const ScenarioConfig config;
    SimulatedBoard agent1(config, 1);
    SimulatedBoard agent2(config, 2);
    const auto heardBy1 = reportsBySource(runBoard(agent1, 10 * kSecond));
    const auto heardBy2 = reportsBySource(runBoard(agent2, 10 * kSecond));
    // The static receiver only listens; the agents hear each other.
    ASSERT_EQ(heardBy1.size(), 1u);
    EXPECT_EQ(heardBy1.begin()->first, 2);
    EXPECT_GT(heardBy1.begin()->second, 70);
    ASSERT_EQ(heardBy2.size(), 1u);
    EXPECT_EQ(heardBy2.begin()->first, 1);
}

TEST(SimPhysics, MoreAgentsShareTheAirTimeBetweenThem)
{
    ScenarioConfig config;
    config.agents = 5;
    SimulatedBoard receiver(config, 5);
    const auto counts = reportsBySource(runBoard(receiver, 30 * kSecond, 20'000));
    ASSERT_EQ(counts.size(), 4u);
    int total = 0;
    for (const auto &[source, count] : counts) {
        EXPECT_NEAR(count / 30.0, 20.0 / 4.0, 1.2) << "neighbour " << source;
        total += count;
    }
    EXPECT_LE(total / 30.0, 1.0 / 0.046); // one 46 ms RPP at a time
}

TEST(SimPhysics, CleanCellsEstimateWellAndThePaperErrorRegionsAreWorse)
{
    SimulatedBoard board(sweepScenario(2.5, 8), 1);
    const auto readings = sweepReadings(runBoard(board, 400 * kSecond, kSecond));
    ASSERT_TRUE(board.world().sweepFinished());
    const auto cells = cellErrors(board, readings);
    ASSERT_EQ(cells.size(), 25u * 13u);

    const double clean =
        meanOf(cells, [](int tilt, int pan) { return std::abs(tilt) <= 45 && !nearGroundPlaneLobe(tilt, pan); });
    const double below = meanOf(cells, [](int tilt, int) { return tilt <= -60; });
    const double zenith = meanOf(cells, [](int tilt, int) { return tilt == 90; });
    const double groundPlane =
        meanOf(cells, [](int tilt, int pan) { return tilt == -30 && (pan == -30 || pan == 60); });
    EXPECT_LT(clean, 6.0);
    EXPECT_GT(below, 80.0);  // the paper: more than 100 deg
    EXPECT_GT(zenith, 25.0); // the paper: up to 80 deg
    EXPECT_LT(zenith, 100.0);
    EXPECT_GT(groundPlane, 3.0 * clean); // the paper: up to 45 deg
    EXPECT_LT(groundPlane, 60.0);
}

TEST(SimPhysics, BearingNoiseGrowsWithRange)
{
    auto clean = [](double range) {
        ScenarioConfig config = sweepScenario(range, 10, 11);
        config.sweep.tiltMinDeg = -15.0;
        config.sweep.tiltMaxDeg = 30.0;
        config.sweep.panStepDeg = 45.0;
        SimulatedBoard board(config, 1);
        const auto readings = sweepReadings(runBoard(board, 200 * kSecond, kSecond));
        return meanOf(cellErrors(board, readings), [](int tilt, int pan) { return !nearGroundPlaneLobe(tilt, pan); });
    };
    const double near = clean(1.5);
    const double far = clean(7.5);
    EXPECT_LT(near, 5.0);
    EXPECT_GT(far, 1.5 * near);
    EXPECT_LT(far, 15.0); // the paper: within 15 deg on average
}

TEST(SimPhysics, TheSfdAngleMustBeRemovedToRecoverThePhase)
{
    ScenarioConfig config = sweepScenario(2.0, 10);
    config.sweep.tiltMinDeg = 0.0;
    config.sweep.tiltMaxDeg = 30.0;
    SimulatedBoard board(config, 1);
    const auto readings = sweepReadings(runBoard(board, 60 * kSecond, kSecond));
    ASSERT_GT(readings.size(), 100u);
    const Carrier carrier = *Carrier::forChannel(5);
    const auto &p = board.physics().antennaPositionsM();
    const double offset = board.physics().pairOffsetsRad(carrier)[0];
    // Spread of pair (2,1) around its ideal value, with and without SFD removal.
    std::complex<double> with;
    std::complex<double> without;
    for (const SweepReading &r : readings) {
        const Eigen::Vector3d u = directionFromAzEl(r.cell.panRad, r.cell.tiltRad);
        const double ideal = carrier.wavenumber() * (p[1] - p[0]).dot(u) + offset;
        const auto &a = r.report.antennas;
        const double corrected =
            phaseOfArrival(a[1].i, a[1].q, a[1].sfdAngleRad) - phaseOfArrival(a[0].i, a[0].q, a[0].sfdAngleRad);
        const double raw = std::atan2(a[1].q, a[1].i) - std::atan2(a[0].q, a[0].i);
        with += std::polar(1.0, corrected - ideal);
        without += std::polar(1.0, raw - ideal);
    }
    const double n = static_cast<double>(readings.size());
    EXPECT_GT(std::abs(with) / n, 0.95);   // concentrated: the phase is recovered
    EXPECT_LT(std::abs(without) / n, 0.2); // uniform: the SFD angle scrambles it
}

TEST(SimPhysics, BiasCalibrationRecoversTheInjectedPairOffsets)
{
    for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u}) {
        ScenarioConfig config = sweepScenario(2.5, 12, seed);
        config.sweep.tiltMinDeg = 0.0;
        config.sweep.tiltMaxDeg = 45.0;
        SimulatedBoard board(config, 1);
        const auto frames = runBoard(board, 200 * kSecond, kSecond);
        const auto infos = messagesOf<proto::BoardInfo>(frames);
        ASSERT_FALSE(infos.empty());
        // The geometry the board reports, as a station would build it.
        ArrayGeometry::Positions positions;
        for (std::size_t n = 0; n < kAntennaCount; ++n)
            for (std::size_t axis = 0; axis < 3; ++axis)
                positions[n](static_cast<Eigen::Index>(axis)) = infos.front().antennaPositionsMm[n][axis] / 1000.0;
        const Carrier carrier = *Carrier::forChannel(infos.front().channel);
        const ArrayGeometry geometry = *ArrayGeometry::fromPositions(positions, carrier);

        std::vector<CalibrationReading> calibration;
        for (const SweepReading &r : sweepReadings(frames)) {
            if (!r.report.twrOk)
                continue;
            calibration.push_back(
                {stationPhases(r.report), directionFromAzEl(r.cell.panRad, r.cell.tiltRad), std::nullopt});
        }
        ASSERT_GT(calibration.size(), 1000u);
        const std::array<double, kPairCount> found = calibrateBiases(geometry, calibration);
        const std::array<double, kPairCount> injected = board.physics().pairOffsetsRad(carrier);
        for (std::size_t p = 0; p < kPairCount; ++p) {
            EXPECT_LT(std::abs(radToDeg(wrapAngle(found[p] + injected[p]))), 1.0)
                << "seed " << seed << " pair " << pairLabel(p) << ": found " << radToDeg(found[p]) << " deg, injected "
                << radToDeg(injected[p]) << " deg";
        }
        // And the offsets are not trivially small: calibration matters.
        double largest = 0.0;
        for (double o : injected)
            largest = std::max(largest, std::abs(o));
        EXPECT_GT(radToDeg(largest), 5.0);
    }
}

TEST(SimPhysics, RangingHasAboutTenCentimetresOfNoiseASmallBiasAndRareOutliers)
{
    const RadioPhysics physics(9, 1, ArrayKind::Rta);
    const ReceiverSettings settings;
    RelativeGeometry geometry;
    geometry.rangeM = 3.5;
    geometry.direction = directionFromAzEl(0.3, 0.1);
    std::vector<double> errors;
    int outliers = 0;
    for (std::uint64_t i = 0; i < 4000; ++i) {
        Rng rng(Rng::mix({9, i}));
        const RppMeasurement m = physics.measure(geometry, settings, rng);
        const double e = m.rangeM - geometry.rangeM;
        if (e > 0.3 + 0.4)
            ++outliers;
        else
            errors.push_back(e);
    }
    const double mean = std::accumulate(errors.begin(), errors.end(), 0.0) / static_cast<double>(errors.size());
    double var = 0.0;
    for (double e : errors)
        var += (e - mean) * (e - mean);
    const double sigma = std::sqrt(var / static_cast<double>(errors.size() - 1));
    EXPECT_GT(mean, 0.0); // the ranging module's antenna delay is a little off
    EXPECT_LT(mean, 0.08);
    EXPECT_NEAR(sigma, 0.11, 0.03);
    EXPECT_GT(outliers, 5);
    EXPECT_LT(outliers, 80);
}

TEST(SimPhysics, ReceptionHoldsToSevenMetresTurnsSpottyAtEightAndFailsBeyondNine)
{
    const RadioPhysics physics(9, 1, ArrayKind::Rta);
    const ReceiverSettings settings;
    auto completed = [&](double range) {
        RelativeGeometry geometry;
        geometry.rangeM = range;
        int ok = 0;
        for (std::uint64_t i = 0; i < 2000; ++i) {
            Rng rng(Rng::mix({11, i}));
            if (physics.measure(geometry, settings, rng).outcome == RppOutcome::Ok)
                ++ok;
        }
        return ok / 2000.0;
    };
    EXPECT_GT(completed(3.0), 0.99);
    EXPECT_GT(completed(7.0), 0.98);
    EXPECT_GT(completed(8.0), 0.3);
    EXPECT_LT(completed(8.0), 0.7);
    EXPECT_EQ(completed(9.2), 0.0);
}

TEST(SimPhysics, ReceivedPowerIsPlausibleAndFallsWithRange)
{
    const RadioPhysics physics(9, 1, ArrayKind::Rta);
    const ReceiverSettings settings;
    auto meanPower = [&](double range, double elevationDeg) {
        RelativeGeometry geometry;
        geometry.rangeM = range;
        geometry.direction = directionFromAzEl(0.5, degToRad(elevationDeg));
        double sum = 0.0;
        for (std::uint64_t i = 0; i < 200; ++i) {
            Rng rng(Rng::mix({12, i}));
            const RppMeasurement m = physics.measure(geometry, settings, rng);
            sum += m.antennas[0].rxPowerDbm;
            EXPECT_LE(m.antennas[0].firstPathPowerDbm, m.antennas[0].rxPowerDbm + 1.5);
        }
        return sum / 200.0;
    };
    const double near = meanPower(1.5, 0.0);
    const double far = meanPower(7.5, 0.0);
    EXPECT_GT(near, -85.0);
    EXPECT_LT(near, -75.0);
    EXPECT_LT(far, near - 10.0);
    EXPECT_GT(far, -100.0);
    EXPECT_LT(meanPower(1.5, 88.0), near - 5.0); // the antenna's null at the zenith
}

TEST(SimPhysics, TheDistortionIsRepeatableAndSmooth)
{
    const DistortionField field(5, 1);

    const RadioPhysics physics(5, 1, ArrayKind::Rta);
    const double k = Carrier::forChannel(5)->wavenumber();
    const auto &p = physics.antennaPositionsM();
    for (double el = -85.0; el <= 85.0; el += 10.0) {
        for (double az = -175.0; az <= 175.0; az += 10.0) {
            const Eigen::Vector3d u = directionFromAzEl(degToRad(az), degToRad(el));
            const Eigen::Vector3d v = directionFromAzEl(degToRad(az + 0.5), degToRad(el + 0.5));
            const Eigen::Vector3d mid = (u + v).normalized();
            const DirectionalEffect a = field.at(u, p, k);
            const DirectionalEffect again = field.at(u, p, k);
            const DirectionalEffect b = field.at(mid, p, k);
            const DirectionalEffect c = field.at(v, p, k);
            for (std::size_t n = 0; n < kAntennaCount; ++n) {
                EXPECT_EQ(a.phaseRad[n], again.phaseRad[n]);
                // No jumps: half a degree away the phase moves a little,
                // and the midpoint lies on the line between.
                EXPECT_LT(std::abs(a.phaseRad[n] - c.phaseRad[n]), 0.3) << az << " " << el;
                EXPECT_LT(std::abs(b.phaseRad[n] - (a.phaseRad[n] + c.phaseRad[n]) / 2.0), 0.01) << az << " " << el;
            }
        }
    }
}
