#include "Angles.h"
#include "ArrayGeometry.h"
#include "BearingEstimator.h"
#include "Carrier.h"
#include "CorrectionStatistics.h"
#include "CorrectionTable.h"
#include "Direction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace reloki;

namespace {

ArrayGeometry rta(int channel = 5) { return *ArrayGeometry::rta(*Carrier::forChannel(channel)); }

// A smooth per-antenna distortion of the kind a board's own structure
// makes: a few tenths of a radian, varying slowly with the direction.
std::array<double, kAntennaCount> distortion(const Eigen::Vector3d &u)
{
    return {0.5 * u.x() + 0.2 * u.z(), -0.4 * u.y() + 0.3 * u.x() * u.y(), 0.35 * u.z() - 0.25 * u.x(),
            0.45 * (u.x() * u.x() - u.y() * u.y()) + 0.1};
}

std::array<double, kAntennaCount> measuredPhases(const ArrayGeometry &geometry, const Eigen::Vector3d &u,
                                                 std::mt19937 &rng, double noiseRad)
{
    std::normal_distribution<double> noise(0.0, noiseRad);
    std::uniform_real_distribution<double> common(-kPi, kPi);
    const double theta = common(rng);
    const std::array<double, kAntennaCount> d = distortion(u);
    std::array<double, kAntennaCount> phases{};
    for (std::size_t n = 0; n < kAntennaCount; ++n)
        phases[n] =
            wrapAngle(geometry.carrier().wavenumber() * geometry.positions()[n].dot(u) + d[n] + theta + noise(rng));
    return phases;
}

// The ideal phases of direction u (no distortion, no noise) with a random common phase.
std::array<double, kAntennaCount> measuredPhasesWithout(const ArrayGeometry &geometry, const Eigen::Vector3d &u,
                                                        std::mt19937 &rng)
{
    std::uniform_real_distribution<double> common(-kPi, kPi);
    const double theta = common(rng);
    std::array<double, kAntennaCount> phases{};
    for (std::size_t n = 0; n < kAntennaCount; ++n)
        phases[n] = wrapAngle(geometry.carrier().wavenumber() * geometry.positions()[n].dot(u) + theta);
    return phases;
}

// Readings at every node of a 15 deg grid, `perNode` each.
std::vector<CalibrationReading> gridReadings(const ArrayGeometry &geometry, int perNode, std::mt19937 &rng,
                                             double noiseRad)
{
    std::vector<CalibrationReading> readings;
    for (int el = -90; el <= 90; el += 15) {
        for (int az = -180; az <= 180; az += 15) {
            const Eigen::Vector3d u = directionFromAzEl(degToRad(az), degToRad(el));
            for (int i = 0; i < perNode; ++i)
                readings.push_back({measuredPhases(geometry, u, rng, noiseRad), u, 2.0 + 3.0 * std::max(-u.z(), 0.0)});
        }
    }
    return readings;
}

CorrectionTable tableWith(const std::vector<std::tuple<int, int, double>> &cells, int readings = 10)
{
    CorrectionTable table = *CorrectionTable::empty(CorrectionTarget::of(rta()));
    for (const auto &[row, column, errorDeg] : cells) {
        CorrectionCell cell;
        cell.readings = cell.gapReadings = readings;
        cell.gapMeanDb = 2.0;
        cell.gapSdDb = 0.3;
        cell.errorRad.fill(degToRad(errorDeg));
        table.setCell(row, column, cell);
    }
    return table;
}

double errorDegAt(const CorrectionTable &table, double azDeg, double elDeg)
{
    return radToDeg(table.pairErrorAt(directionFromAzEl(degToRad(azDeg), degToRad(elDeg)))[0]);
}

} // namespace

TEST(CorrectionTable, LearnsASmoothDistortionAndRemovesMostOfTheBearingError)
{
    const ArrayGeometry geometry = rta();
    std::mt19937 rng(7);
    const std::vector<CalibrationReading> learning = gridReadings(geometry, 20, rng, 0.05);
    const Result<CorrectionTable> table = CorrectionTable::learn(geometry, learning);
    ASSERT_TRUE(table) << table.error();
    EXPECT_EQ(table->readingCount(), static_cast<long long>(learning.size()));

    const BearingEstimator estimator(geometry, EstimatorConfig{});
    std::uniform_real_distribution<double> az(-kPi, kPi);
    std::uniform_real_distribution<double> z(std::sin(degToRad(-60.0)), std::sin(degToRad(60.0)));
    double uncorrected = 0.0;
    double corrected = 0.0;
    int count = 0;
    for (int i = 0; i < 2000; ++i) {
        // Off the grid's nodes, with fresh noise: what a table must do.
        const Eigen::Vector3d u = directionFromAzEl(az(rng), std::asin(z(rng)));
        const std::array<double, kAntennaCount> phases = measuredPhases(geometry, u, rng, 0.05);
        const BearingEstimate before = estimator.estimate(phases);
        const BearingEstimate after = estimateWithCorrection(*table, estimator, phases);
        // Near the threshold a distorted difference can mask rows; those
        // directions say nothing about the correction.
        if (!before.hasBearing() || !after.hasBearing())
            continue;
        uncorrected += radToDeg(greatCircleAngle(before.direction, u));
        corrected += radToDeg(greatCircleAngle(after.direction, u));
        ++count;
    }
    EXPECT_GT(count, 1800);
    uncorrected /= count;
    corrected /= count;
    EXPECT_GT(uncorrected, 5.0) << "the distortion must matter for the test to mean anything";
    EXPECT_LT(corrected, 0.3 * uncorrected) << "uncorrected " << uncorrected << " deg, corrected " << corrected;
}

TEST(CorrectionTable, LearnedErrorsMatchTheInjectedPairErrors)
{
    const ArrayGeometry geometry = rta();
    std::mt19937 rng(3);
    const Result<CorrectionTable> table =
        CorrectionTable::learn(geometry, gridReadings(geometry, 1, rng, 0.0), 15.0, 1);
    ASSERT_TRUE(table) << table.error();
    const Eigen::Vector3d u = directionFromAzEl(degToRad(30.0), degToRad(-15.0));
    const std::array<double, kAntennaCount> d = distortion(u);
    const std::array<double, kPairCount> learned = table->pairErrorAt(u);
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        EXPECT_NEAR(learned[pair], wrapAngle(d[kAntennaPairs[pair].n] - d[kAntennaPairs[pair].o]), 1e-9)
            << pairLabel(pair);
}

TEST(CorrectionTable, InterpolatesAcrossPlusMinus180Azimuth)
{
    // Columns: az -180 is 0, az 165 is 23. Row 6 is the horizon.
    const CorrectionTable table = tableWith({{6, 23, 10.0}, {6, 0, 20.0}, {7, 23, 10.0}, {7, 0, 20.0}});
    EXPECT_NEAR(errorDegAt(table, 172.5, 0.0), 15.0, 0.1);
    EXPECT_NEAR(errorDegAt(table, 180.0, 0.0), 20.0, 1e-9);
    EXPECT_NEAR(errorDegAt(table, -180.0, 0.0), 20.0, 1e-9);
    EXPECT_NEAR(errorDegAt(table, 179.999, 0.0), errorDegAt(table, -179.999, 0.0), 0.01);
}

TEST(CorrectionTable, InterpolatesWrappedErrorsTheShortWayRound)
{
    const CorrectionTable table = tableWith({{6, 12, 179.0}, {6, 13, -179.0}});
    EXPECT_NEAR(std::abs(errorDegAt(table, 7.5, 0.0)), 180.0, 0.01);
}

TEST(CorrectionTable, ThePoleIsOneCellWhateverTheAzimuth)
{
    // The top row (12) is the north pole; row 11 is elevation 75.
    CorrectionTable table = tableWith({{12, 0, 30.0}});
    EXPECT_NEAR(errorDegAt(table, 0.0, 90.0), 30.0, 1e-9);
    EXPECT_NEAR(errorDegAt(table, 123.0, 90.0), 30.0, 1e-9);
    EXPECT_EQ(table.cell(12, 17).readings, 10);
    for (int column = 0; column < table.columns(); ++column) {
        CorrectionCell cell;
        cell.readings = 10;
        cell.errorRad.fill(degToRad(10.0 + column));
        table.setCell(11, column, cell);
    }
    // Near the pole every azimuth tends to the pole's value.
    for (const double az : {-170.0, -60.0, 0.0, 45.0, 130.0})
        EXPECT_NEAR(errorDegAt(table, az, 89.99), 30.0, 0.1) << az;
    EXPECT_NEAR(errorDegAt(table, 0.0, 82.5), (30.0 + 22.0) / 2.0, 0.1);
}

TEST(CorrectionTable, NodeIndicesAreRowMajorWithEachPoleOneCell)
{
    // The finest grid (1 deg): 181 rows of 360 columns.
    const CorrectionTable table = *CorrectionTable::empty(CorrectionTarget::of(rta()), 1.0);
    ASSERT_EQ(table.rows(), 181);
    ASSERT_EQ(table.columns(), 360);
    EXPECT_EQ(table.nodeIndex(0, 0), 0U);
    EXPECT_EQ(table.nodeIndex(0, 359), 0U);
    EXPECT_EQ(table.nodeIndex(1, 0), 360U);
    EXPECT_EQ(table.nodeIndex(90, 17), 90U * 360U + 17U);
    EXPECT_EQ(table.nodeIndex(180, 123), 180U * 360U);
}

TEST(CorrectionTable, CellsWithTooFewReadingsFallBackToNeighboursThenZero)
{
    CorrectionTable table = tableWith({{6, 12, 10.0}});
    CorrectionCell sparse;
    sparse.readings = CorrectionTable::kDefaultMinReadings - 1;
    sparse.errorRad.fill(degToRad(-50.0));
    table.setCell(6, 13, sparse);
    EXPECT_NEAR(errorDegAt(table, 7.5, 0.0), 10.0, 1e-9) << "the sparse cell is left out";
    EXPECT_NEAR(errorDegAt(table, 15.0, 0.0), 0.0, 1e-9) << "no used cell around: zero";
    EXPECT_NEAR(errorDegAt(table, 100.0, 40.0), 0.0, 1e-9);
    // Both cells have readings; only the one with enough is used.
    EXPECT_EQ(table.cellCounts().withReadings, 2);
    EXPECT_EQ(table.cellCounts().used, 1);
}

TEST(CorrectionTable, AntennaTermsReproduceConsistentPairPhasesEvenWhenTheyWrap)
{
    const std::array<double, kAntennaCount> antennas{2.9, -3.0, 1.5, -0.4};
    std::array<double, kPairCount> pairs{};
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        pairs[pair] = wrapAngle(antennas[kAntennaPairs[pair].n] - antennas[kAntennaPairs[pair].o]);
    const std::array<double, kAntennaCount> terms = antennaTermsFromPairs(pairs);
    double sum = 0.0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        EXPECT_NEAR(wrapAngle(terms[kAntennaPairs[pair].n] - terms[kAntennaPairs[pair].o] - pairs[pair]), 0.0, 1e-12);
    for (const double t : terms)
        sum += t;
    EXPECT_NEAR(sum, 0.0, 1e-12);
}

TEST(CorrectionTable, LearnsEachCellsSpreadAndFirstPathGap)
{
    const ArrayGeometry geometry = rta();
    std::mt19937 rng(13);
    std::normal_distribution<double> gap(6.0, 1.5);
    const Eigen::Vector3d u = directionFromAzEl(degToRad(45.0), degToRad(15.0));
    std::vector<CalibrationReading> readings;
    for (int i = 0; i < 4000; ++i)
        readings.push_back({measuredPhases(geometry, u, rng, 0.1), u, gap(rng)});
    // A reading without powers still teaches the phases.
    readings.push_back({measuredPhases(geometry, u, rng, 0.1), u, std::nullopt});
    const Result<CorrectionTable> table = CorrectionTable::learn(geometry, readings);
    ASSERT_TRUE(table) << table.error();
    const CorrectionCell &cell = table->cell(7, 15);
    EXPECT_EQ(cell.readings, 4001);
    EXPECT_EQ(cell.gapReadings, 4000);
    EXPECT_NEAR(cell.gapMeanDb, 6.0, 0.1);
    EXPECT_NEAR(cell.gapSdDb, 1.5, 0.1);
    // Independent noise of 0.1 rad on two antennas: sqrt(2) x 0.1 on a pair.
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        EXPECT_NEAR(cell.spreadRad[pair], std::sqrt(2.0) * 0.1, 0.01) << pairLabel(pair);
}

TEST(CorrectionTable, TheFirstPathGapTellsApartDirectionsWhosePhasesLookAlike)
{
    // A strong distortion below the board (el -75) turns the phases of that
    // direction into those of a clean direction above it (el +45): from the
    // phases alone the two are the same reading. The first path is much
    // weaker from below (the board's own structure is in the way).
    const ArrayGeometry geometry = rta();
    const Eigen::Vector3d below = directionFromAzEl(degToRad(30.0), degToRad(-75.0));
    const Eigen::Vector3d above = directionFromAzEl(degToRad(30.0), degToRad(45.0));
    CorrectionTable table = *CorrectionTable::empty(CorrectionTarget::of(geometry));
    CorrectionCell distorted;
    distorted.readings = distorted.gapReadings = 50;
    distorted.spreadRad.fill(degToRad(30.0));
    distorted.gapMeanDb = 8.0;
    distorted.gapSdDb = 0.5;
    const double k = geometry.carrier().wavenumber();
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        distorted.errorRad[pair] =
            wrapAngle(k * geometry.baselines().row(static_cast<Eigen::Index>(pair)).dot(above - below));
    table.setCell(1, 14, distorted);
    CorrectionCell clean;
    clean.readings = clean.gapReadings = 50;
    clean.spreadRad.fill(degToRad(3.0));
    clean.gapMeanDb = 2.0;
    clean.gapSdDb = 0.3;
    table.setCell(9, 14, clean);

    std::mt19937 rng(17);
    const std::array<double, kAntennaCount> phases = measuredPhasesWithout(geometry, above, rng);
    const BearingEstimator estimator(geometry, EstimatorConfig{});
    auto corrected = [&](std::optional<double> gapDb) {
        const BearingEstimate result = estimateWithCorrection(table, estimator, phases, gapDb);
        EXPECT_TRUE(result.hasBearing());
        return result.direction;
    };
    EXPECT_LT(radToDeg(greatCircleAngle(corrected(8.0), below)), 1.0) << "a weak first path: from below";
    EXPECT_LT(radToDeg(greatCircleAngle(corrected(2.0), above)), 1.0) << "a clear first path: from above";
    // Without the gap, the repeatable direction explains the phases better
    // than the one that matches only within its 30 deg spread.
    EXPECT_LT(radToDeg(greatCircleAngle(corrected(std::nullopt), above)), 1.0);
    EXPECT_LT(table.negativeLogLikelihood(phases, 8.0, below), table.negativeLogLikelihood(phases, 8.0, above));
    EXPECT_GT(table.negativeLogLikelihood(phases, 2.0, below), table.negativeLogLikelihood(phases, 2.0, above));
}

TEST(CorrectionTable, TheVonMisesNormalisersAreThoseOfI0)
{
    // log(2 pi I0(kappa)) - kappa per pair, summed: the series up to a
    // concentration of 30, I0's asymptotic form (within 1e-4) above.
    auto reference = [](double kappa) { return std::log(2.0 * kPi * std::cyl_bessel_i(0.0, kappa)) - kappa; };
    const std::vector<std::array<double, kPairCount>> cases = {
        {0.0, 1e-3, 0.5, 1.0, 2.0, 3.0},          {5.0, 8.0, 10.0, 12.5, 15.0, 18.0},
        {20.0, 22.0, 25.0, 27.5, 29.0, 30.0},     {0.1, 30.0, 2.0, 29.9, 7.0, 0.0},
        {30.5, 40.0, 100.0, 250.0, 500.0, 650.0}, {1.0, 650.0, 29.0, 31.0, 0.2, 200.0}};
    for (const std::array<double, kPairCount> &kappa : cases) {
        double expected = 0.0;
        double tolerance = 0.0;
        for (const double k : kappa) {
            expected += reference(k);
            tolerance += k <= 30.0 ? 1e-12 * std::max(1.0, std::abs(reference(k))) : 1e-4;
        }
        EXPECT_NEAR(correction::summedLogVonMisesNormalisers(kappa), expected, tolerance)
            << "kappa " << kappa[0] << " " << kappa[1] << " " << kappa[2] << " " << kappa[3] << " " << kappa[4] << " "
            << kappa[5];
    }
}

TEST(CorrectionTable, TheBestMatchingNodeIsTheUsedNodeOfLeastCost)
{
    // Every used node's description against every other's: what the node
    // search finds, a block of nodes at a time, is what scoring each node
    // by itself finds. Some nodes unused; the gap in every node or none
    // (a node's description near one without a gap would borrow its
    // neighbour's).
    const ArrayGeometry geometry = rta();
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> error(-1.0, 1.0);
    std::uniform_real_distribution<double> spread(degToRad(1.0), degToRad(60.0));
    std::uniform_real_distribution<double> gap(1.0, 9.0);
    std::uniform_real_distribution<double> phase(-kPi, kPi);
    for (const bool gaps : {true, false}) {
        CorrectionTable table = *CorrectionTable::empty(CorrectionTarget::of(geometry));
        std::vector<Eigen::Vector3d> usedDirections;
        for (int row = 0; row < table.rows(); ++row) {
            for (int column = 0; column < (table.isPole(row) ? 1 : table.columns()); ++column) {
                CorrectionCell cell;
                cell.readings = (row * table.columns() + column) % 7 == 3 ? 2 : 20;
                cell.gapReadings = gaps ? 20 : 0;
                for (std::size_t pair = 0; pair < kPairCount; ++pair) {
                    cell.errorRad[pair] = error(rng);
                    cell.spreadRad[pair] = spread(rng);
                }
                cell.gapMeanDb = gap(rng);
                cell.gapSdDb = 0.2 + 0.3 * error(rng) * error(rng);
                table.setCell(row, column, cell);
                if (cell.readings >= table.minReadings())
                    usedDirections.push_back(
                        directionFromAzEl(degToRad(table.isPole(row) ? 0.0 : table.azimuthDeg(column)),
                                          degToRad(table.elevationDeg(row))));
            }
        }
        ASSERT_GT(usedDirections.size(), 200u) << "more nodes than one block of the search";
        for (int reading = 0; reading < 200; ++reading) {
            const std::array<double, kAntennaCount> phases = {phase(rng), phase(rng), phase(rng), phase(rng)};
            const std::optional<double> gapDb = reading % 3 == 0 ? std::nullopt : std::optional<double>(gap(rng));
            const Eigen::Vector3d *cheapest = nullptr;
            double cheapestCost = 0.0;
            for (const Eigen::Vector3d &u : usedDirections) {
                const double cost = table.negativeLogLikelihood(phases, gapDb, u);
                if (!cheapest || cost < cheapestCost) {
                    cheapest = &u;
                    cheapestCost = cost;
                }
            }
            const std::optional<CorrectionTable::Node> found = table.bestMatchingNode(phases, gapDb);
            ASSERT_TRUE(found);
            EXPECT_LT(radToDeg(greatCircleAngle(found->direction, *cheapest)), 1e-6)
                << "reading " << reading << (gaps ? ", gaps" : ", no gaps");
            // The node as the corrected estimate starts from it: its angles
            // and the table's errors there.
            EXPECT_LT(radToDeg(greatCircleAngle(found->direction,
                                                directionFromAzEl(found->azEl.azimuth, found->azEl.elevation))),
                      1e-9);
            const std::array<double, kPairCount> there = table.pairErrorAt(found->direction);
            for (std::size_t pair = 0; pair < kPairCount; ++pair)
                EXPECT_NEAR(wrapAngle(found->errorRad[pair] - there[pair]), 0.0, 1e-9) << "pair " << pair;
        }
    }
}

TEST(CorrectionTable, TheFirstPathGapOfAReadingIsTheMeanOverItsAntennas)
{
    const std::optional<double> gap = firstPathGapDb({-80.0, -81.0, -82.0, -79.0}, {-82.0, -84.0, -83.0, -81.0});
    ASSERT_TRUE(gap);
    EXPECT_NEAR(*gap, 2.0, 1e-12);
    EXPECT_NEAR(*firstPathGapDb({-80.0, NAN, -82.0, -79.0}, {-84.0, -84.0, -83.0, -81.0}), 7.0 / 3.0, 1e-12)
        << "an antenna without both powers is left out";
    EXPECT_FALSE(firstPathGapDb({NAN, NAN, NAN, NAN}, {-1.0, -1.0, -1.0, -1.0}));
}

TEST(CorrectionTable, TheCorrectionDoesNotDependOnTheEstimatorsBiases)
{
    const ArrayGeometry geometry = rta();
    std::mt19937 rng(11);
    const CorrectionTable table = *CorrectionTable::learn(geometry, gridReadings(geometry, 5, rng, 0.02));
    EstimatorConfig biased;
    // Consistent biases (differences of antenna offsets), as a calibration finds them.
    const std::array<double, kAntennaCount> offsets{0.3, -0.2, 0.1, 0.25};
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        biased.biasRad[pair] = offsets[kAntennaPairs[pair].n] - offsets[kAntennaPairs[pair].o];
    const BearingEstimator plain(geometry, EstimatorConfig{});
    const BearingEstimator withBias(geometry, biased);
    const Eigen::Vector3d u = directionFromAzEl(degToRad(40.0), degToRad(20.0));
    const std::array<double, kAntennaCount> phases = measuredPhases(geometry, u, rng, 0.0);
    const BearingEstimate a = estimateWithCorrection(table, plain, phases);
    const BearingEstimate b = estimateWithCorrection(table, withBias, phases);
    ASSERT_TRUE(a.hasBearing() && b.hasBearing());
    EXPECT_LT(radToDeg(greatCircleAngle(a.direction, b.direction)), 0.5);
    EXPECT_LT(radToDeg(greatCircleAngle(a.direction, u)), 1.0);
}

TEST(CorrectionTable, AnEmptyTableChangesNothingAndNoBearingStaysNoBearing)
{
    const ArrayGeometry geometry = rta();
    const CorrectionTable table = *CorrectionTable::empty(CorrectionTarget::of(geometry));
    const BearingEstimator estimator(geometry, EstimatorConfig{});
    const std::array<double, kAntennaCount> phases{0.1, 0.7, -0.4, 1.2};
    const BearingEstimate plain = estimator.estimate(phases);
    const BearingEstimate corrected = estimateWithCorrection(table, estimator, phases);
    ASSERT_TRUE(plain.hasBearing());
    EXPECT_LT(greatCircleAngle(plain.direction, corrected.direction), 1e-12);
    const std::array<double, kAntennaCount> bad{NAN, 0.0, 0.0, 0.0};
    EXPECT_EQ(estimateWithCorrection(table, estimator, bad).status, BearingStatus::BadInput);
}

TEST(CorrectionTable, WrapsAnyPhaseEstimator)
{
    const ArrayGeometry geometry = rta();
    std::mt19937 rng(5);
    const CorrectionTable table = *CorrectionTable::learn(geometry, gridReadings(geometry, 3, rng, 0.0));
    const BearingEstimator paper(geometry, EstimatorConfig{IncidenceModel::Paper, kDefaultThresholdRad, {}});
    int calls = 0;
    const PhaseEstimator counted = [&](const std::array<double, kAntennaCount> &p) {
        ++calls;
        return paper.estimate(p);
    };
    const Eigen::Vector3d u = directionFromAzEl(degToRad(-100.0), degToRad(10.0));
    const BearingEstimate result = estimateWithCorrection(table, counted, {}, measuredPhases(geometry, u, rng, 0.0));
    EXPECT_TRUE(result.hasBearing());
    // The uncorrected estimate, then the rounds from each of the two starts.
    EXPECT_EQ(calls, 1 + 2 * kCorrectionIterations);
}

TEST(CorrectionTableFile, RoundTripsThroughItsText)
{
    const ArrayGeometry geometry = rta();
    std::mt19937 rng(9);
    CorrectionTable table = *CorrectionTable::learn(geometry, gridReadings(geometry, 2, rng, 0.1), 15.0, 2);
    table.setBoard(CorrectionBoard{7, "RLK-\"7\"-0042"});
    const std::string text = formatCorrectionJson(table);
    const Result<CorrectionTable> back = parseCorrectionJson(text);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->board(), table.board());
    EXPECT_EQ(back->stepDeg(), 15.0);
    EXPECT_EQ(back->minReadings(), 2);
    EXPECT_FALSE(back->target().mismatch(geometry));
    EXPECT_EQ(back->readingCount(), table.readingCount());
    for (int row = 0; row < table.rows(); ++row) {
        for (int column = 0; column < table.columns(); ++column) {
            EXPECT_EQ(back->cell(row, column).readings, table.cell(row, column).readings);
            const CorrectionCell &read = back->cell(row, column);
            const CorrectionCell &written = table.cell(row, column);
            for (std::size_t pair = 0; pair < kPairCount; ++pair) {
                EXPECT_NEAR(wrapAngle(read.errorRad[pair] - written.errorRad[pair]), 0.0, degToRad(1e-4));
                EXPECT_NEAR(read.spreadRad[pair], written.spreadRad[pair], degToRad(1e-4));
            }
            EXPECT_EQ(read.gapReadings, written.gapReadings);
            EXPECT_NEAR(read.gapMeanDb, written.gapMeanDb, 1e-4);
            EXPECT_NEAR(read.gapSdDb, written.gapSdDb, 1e-4);
        }
    }
    EXPECT_EQ(formatCorrectionJson(*back), text) << "a saved table reads back to the same text";
}

TEST(CorrectionTableFile, ReadsAVersion2TableWithoutABoard)
{
    std::string text = formatCorrectionJson(tableWith({{6, 12, 10.0}}));
    const std::string from = "\"format_version\": 3";
    ASSERT_NE(text.find(from), std::string::npos) << text;
    text.replace(text.find(from), from.size(), "\"format_version\": 2");
    ASSERT_EQ(text.find("\"board\""), std::string::npos) << "the table learned here names no board";
    const Result<CorrectionTable> table = parseCorrectionJson(text);
    ASSERT_TRUE(table) << table.error();
    EXPECT_FALSE(table->board());
    EXPECT_EQ(table->cell(6, 12).readings, 10);
}

TEST(CorrectionTableFile, ATableNamingABoardServesThatBoardOnly)
{
    const CorrectionBoard board{3, "RLKSIM-0003-00000001"};
    EXPECT_FALSE(board.mismatch(3, "RLKSIM-0003-00000001"));
    EXPECT_FALSE(board.mismatch(5, "RLKSIM-0003-00000001")) << "the serial names the board, not its configured id";
    EXPECT_FALSE(board.mismatch(1, "")) << "a board that does not say cannot be told apart";
    const CorrectionBoard unnamed{3, ""};
    EXPECT_FALSE(unnamed.mismatch(1, "RLKSIM-0001-00000001"));
    const std::optional<std::string> other = board.mismatch(1, "RLKSIM-0001-00000005");
    ASSERT_TRUE(other);
    EXPECT_EQ(*other, "the table was learned on board 3 (USB serial RLKSIM-0003-00000001), this is board 1 (USB "
                      "serial RLKSIM-0001-00000005)");
}

TEST(CorrectionTableFile, ReadsAVersion1TableWithoutSpreadsOrGaps)
{
    // Version 1 held per cell only n and error_deg.
    std::string text = formatCorrectionJson(tableWith({{6, 12, 10.0}}));
    for (const std::string &from :
         {std::string("\"format_version\": 3"), std::string(", \"spread_deg\": [10, 10, 10, 10, 10, 10]"),
          std::string(", \"first_path_gap_db\": {\"n\": 10, \"mean\": 2, \"sd\": 0.3}")}) {
        const std::size_t at = text.find(from);
        ASSERT_NE(at, std::string::npos) << from << " in " << text;
        text.replace(at, from.size(), from.front() == '"' ? "\"format_version\": 1" : "");
    }
    const Result<CorrectionTable> table = parseCorrectionJson(text);
    ASSERT_TRUE(table) << table.error();
    const CorrectionCell &cell = table->cell(6, 12);
    EXPECT_EQ(cell.readings, 10);
    EXPECT_NEAR(cell.errorRad[0], degToRad(10.0), 1e-9);
    EXPECT_EQ(cell.spreadRad[0], CorrectionCell::kDefaultSpreadRad);
    EXPECT_EQ(cell.gapReadings, 0);
    // Saved again, it is a table of the current version.
    EXPECT_NE(formatCorrectionJson(*table).find("\"format_version\": 3"), std::string::npos);
}

TEST(CorrectionTableFile, RefusesATableForAnotherArrayOrChannel)
{
    const CorrectionTarget target = CorrectionTarget::of(rta());
    EXPECT_FALSE(target.mismatch(rta()));
    const std::optional<std::string> orthogonal = target.mismatch(*ArrayGeometry::orthogonal(*Carrier::forChannel(5)));
    ASSERT_TRUE(orthogonal);
    EXPECT_NE(orthogonal->find("learned for the rta array on channel 5"), std::string::npos) << *orthogonal;
    EXPECT_NE(orthogonal->find("orthogonal array on channel 5"), std::string::npos) << *orthogonal;
    const std::optional<std::string> channel9 = target.mismatch(rta(9));
    ASSERT_TRUE(channel9);
    EXPECT_NE(channel9->find("channel 9"), std::string::npos) << *channel9;
}

TEST(CorrectionTableFile, BadFilesSayWhatIsWrong)
{
    CorrectionTable named = tableWith({{6, 12, 10.0}});
    named.setBoard(CorrectionBoard{3, "RLKSIM-0003-00000001"});
    const std::string good = formatCorrectionJson(named);
    auto replaced = [&](const std::string &from, const std::string &to) {
        std::string text = good;
        const std::size_t at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return text.replace(at, from.size(), to);
    };
    struct Case {
        std::string text;
        std::string expected;
    };
    const std::vector<Case> cases{
        {"", "truncated JSON"},
        {good.substr(0, good.size() / 2), "truncated JSON"},
        {"[1, 2]", "expected a JSON object"},
        {std::string(200, '[') + std::string(200, ']'), "nested deeper"},
        {replaced("\"format_version\": 3", "\"format_version\": 3, \"format_version\": 3"),
         "\"format_version\" appears twice"},
        {"{\"schema_version\": 1}", "not a correction table"},
        {replaced("\"format_version\": 3", "\"format_version\": 4"), "format version 4"},
        {replaced("\"format_version\": 3", "\"format_version\": 0"), "format version 0"},
        {replaced("\"board\": {\"id\": 3,", "\"board\": {\"id\": -3,"), "board: \"id\" must be an integer"},
        {replaced("\"usb_serial\": \"RLKSIM-0003-00000001\"", "\"usb_serial\": 3"),
         "board: \"usb_serial\" must be a string"},
        {replaced("\"usb_serial\": \"RLKSIM-0003-00000001\"", "\"usb_serial\": \"" + std::string(200, 'X') + "\""),
         "at most 128 characters"},
        {replaced("\"board\": {\"id\": 3, \"usb_serial\": \"RLKSIM-0003-00000001\"}", "\"board\": 3"),
         "\"board\" must be an object"},
        {replaced(", \"spread_deg\": [10, 10, 10, 10, 10, 10]", ""), "\"spread_deg\" must hold six numbers"},
        {replaced("\"spread_deg\": [10, 10, 10", "\"spread_deg\": [10, 10, -1"), "spread_deg[2] (pair (1,3))"},
        {replaced("\"sd\": 0.3", "\"sd\": -2"), "first_path_gap_db: mean must be within"},
        {replaced("\"mean\": 2", "\"mean\": \"high\""), "first_path_gap_db: \"mean\" must be a number"},
        {replaced("{\"n\": 10, \"mean\"", "{\"mean\""), "first_path_gap_db: missing \"n\""},
        {replaced("\"kind\": \"rta\"", "\"kind\": \"star\""), "array.kind"},
        {replaced("\"channel\": 5", "\"channel\": 7"), "\"channel\" must be 5 or 9"},
        {replaced("\"step_deg\": 15", "\"step_deg\": 14"), "divide 180"},
        {replaced("\"el_deg\": 0, \"az_deg\": 0", "\"el_deg\": 7, \"az_deg\": 0"), "not a node"},
        {replaced("\"n\": 10", "\"n\": -1"), "\"n\" must be an integer"},
        {replaced("\"n\": 10", "\"n\": \"ten\""), "\"n\" must be an integer"},
        {replaced("[10, 10, 10, 10, 10, 10]", "[10, 10, 10, 10, 10]"), "six numbers"},
        {replaced("[10, 10, 10, 10, 10, 10]", "[10, 10, 400, 10, 10, 10]"), "pair (1,3)"},
        {replaced("\"min_readings\": 5", "\"min_readings\": 0"), "min_readings"},
    };
    for (const Case &c : cases) {
        const Result<CorrectionTable> table = parseCorrectionJson(c.text);
        ASSERT_FALSE(table) << c.text;
        EXPECT_NE(table.error().find(c.expected), std::string::npos) << table.error();
    }
}

TEST(CorrectionTableFile, AntennasFarBeyondABoardAreRefusedNotOverflowedInto)
{
    // Positions near the largest double made k b . u infinite: every
    // lookup of the loaded table was NaN (fuzz_correction_table's property).
    std::string text = formatCorrectionJson(tableWith({{6, 12, 10.0}}));
    const std::string first = "\"positions_m\": [[";
    const std::size_t at = text.find(first);
    ASSERT_NE(at, std::string::npos);
    const std::size_t end = text.find(']', at);
    text.replace(at + first.size(), end - at - first.size(), "1.7e308, 0, 0");
    const Result<CorrectionTable> table = parseCorrectionJson(text);
    ASSERT_FALSE(table);
    EXPECT_NE(table.error().find("array.positions_m[0] holds 1.7e+308 m, beyond a board's +-0.2 m"), std::string::npos)
        << table.error();
}

TEST(CorrectionTableFile, SavesAndLoadsAFileAndNamesAMissingOne)
{
    const std::string path = ::testing::TempDir() + "correction-table-test.json";
    const CorrectionTable table = tableWith({{3, 4, -20.0}});
    ASSERT_FALSE(saveCorrectionFile(table, path));
    const Result<CorrectionTable> loaded = loadCorrectionFile(path);
    ASSERT_TRUE(loaded) << loaded.error();
    EXPECT_EQ(loaded->cell(3, 4).readings, 10);
    const Result<CorrectionTable> missing = loadCorrectionFile(path + ".nowhere");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().find("nowhere"), std::string::npos);
}
