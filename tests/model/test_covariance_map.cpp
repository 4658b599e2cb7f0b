// The covariance map's per-cell figures against cells worked out by hand
// (pdoa-math.md, "Covariance map"), and the comparison of two maps.
#include "Angles.h"
#include "CovarianceMap.h"
#include "Direction.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

using namespace reloki;

namespace {

constexpr double kAngleTol = 1e-6; // degrees
constexpr double kDetTol = 1e-15;  // m^6

CellFigures onlyCell(const CovarianceMap &map)
{
    const std::vector<CellFigures> figures = map.figures();
    EXPECT_EQ(figures.size(), 1u);
    return figures.empty() ? CellFigures{} : figures.front();
}

Eigen::Vector3d at(double rangeM, double azDeg, double elDeg)
{
    return rangeM * directionFromAzEl(degToRad(azDeg), degToRad(elDeg));
}

} // namespace

TEST(CovarianceMap, TruthFollowsThePanTiltConvention)
{
    // pan is the azimuth, tilt the elevation: u = (cos t cos p, cos t sin p, sin t).
    EXPECT_TRUE((SweepCellTruth{2.0, 0.0, 0.0}.position().isApprox(Eigen::Vector3d(2.0, 0.0, 0.0))));
    EXPECT_NEAR((SweepCellTruth{1.0, 90.0, 0.0}.position() - Eigen::Vector3d(0.0, 1.0, 0.0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((SweepCellTruth{3.0, 45.0, 90.0}.position() - Eigen::Vector3d(0.0, 0.0, 3.0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((SweepCellTruth{1.0, 180.0, 0.0}.position() - Eigen::Vector3d(-1.0, 0.0, 0.0)).norm(), 0.0, 1e-15);
}

TEST(CovarianceMap, UnbiasedCellIsItsSampleCovarianceOnly)
{
    // Truth (2, 0, 0). Readings (2.1, 0, 0), (1.9, 0.2, 0), (2, -0.2, 0.1),
    // (2, 0, -0.1): mean (2, 0, 0), so e = 0 and Cov_e = 0.
    // Deviations (0.1, 0, 0), (-0.1, 0.2, 0), (0, -0.2, 0.1), (0, 0, -0.1):
    // sums Sxx = 0.02, Syy = 0.08, Szz = 0.02, Sxy = -0.02, Syz = -0.02,
    // Sxz = 0; Cov_s = S / 3.
    // det S = 0.02 (0.08 * 0.02 - 0.02^2) - 0.02 * 0.02 * 0.02 = 1.6e-5,
    // det Cov_s = 1.6e-5 / 27 = 5.925926e-7, log10 = -6.227244.
    // Azimuths: 0, atan2(0.2, 1.9) = 6.009006, atan2(-0.2, 2) = -5.710593, 0;
    // elevations: 0, 0, asin(0.1 / |(2, -0.2, 0.1)|) = 2.848223,
    // asin(-0.1 / |(2, 0, -0.1)|) = -2.862405.
    CovarianceMap map;
    const SweepCellTruth cell{2.0, 0.0, 0.0};
    for (const Eigen::Vector3d &q : {Eigen::Vector3d(2.1, 0.0, 0.0), Eigen::Vector3d(1.9, 0.2, 0.0),
                                     Eigen::Vector3d(2.0, -0.2, 0.1), Eigen::Vector3d(2.0, 0.0, -0.1)})
        map.addReading(cell, q);
    const CellFigures f = onlyCell(map);
    EXPECT_EQ(f.readings, 4);
    EXPECT_EQ(f.noBearing, 0);
    ASSERT_TRUE(f.detCov && f.log10DetCov);
    EXPECT_NEAR(*f.detCov, 1.6e-5 / 27.0, kDetTol);
    EXPECT_NEAR(*f.log10DetCov, -6.2272438, 1e-6);
    EXPECT_NEAR(*f.azErrDeg, (6.0090060 - 5.7105931) / 4.0, 1e-6);
    EXPECT_NEAR(*f.elErrDeg, (2.8482231 - 2.8624052) / 4.0, 1e-6);
    EXPECT_NEAR(*f.azAbsErrDeg, (6.0090060 + 5.7105931) / 4.0, 1e-6);
    EXPECT_NEAR(*f.elAbsErrDeg, (2.8482231 + 2.8624052) / 4.0, 1e-6);
    // The great-circle errors: 0, 6.009006, |(-5.710593, 2.848223)| on the
    // sphere = 6.379..., and 2.862405: mean 3.812695.
    EXPECT_NEAR(*f.gcErrDeg, 3.8126953, 1e-6);

    CellFigures empty;
    empty.readings = 3;
    empty.noBearing = 3;
    const std::vector<CellFigures> cells{f, empty};
    const MapReadingCounts counts = countMapReadings(cells);
    EXPECT_EQ(counts.withPosition, 4);
    EXPECT_EQ(counts.noBearing, 3);
}

TEST(CovarianceMap, BiasedCellAddsTheSquaredMeanError)
{
    // Truth (0, 1, 0) (range 1, pan 90). Readings (0.1, 1, 0), (0.1, 1.2, 0),
    // (0.1, 1.1, 0.3): mean (0.1, 1.1, 0.1), e = (0.1, 0.1, 0.1),
    // Cov_e = diag(0.01, 0.01, 0.01). Deviations (0, -0.1, -0.1),
    // (0, 0.1, -0.1), (0, 0, 0.2): Syy = 0.02, Szz = 0.06, Syz = 0, so
    // Cov_s = diag(0, 0.01, 0.03) and Cov_e + Cov_s = diag(0.01, 0.02, 0.04):
    // det = 8e-6 m^6, log10 = -5.096910.
    // Azimuth errors: atan2(1, 0.1) - 90 = -5.710593, atan2(1.2, 0.1) - 90 =
    // -4.763642, atan2(1.1, 0.1) - 90 = -5.194429; elevations 0, 0,
    // asin(0.3 / sqrt(1.31)) = 15.195371.
    CovarianceMap map;
    const SweepCellTruth cell{1.0, 90.0, 0.0};
    map.addReading(cell, Eigen::Vector3d(0.1, 1.0, 0.0));
    map.addReading(cell, Eigen::Vector3d(0.1, 1.2, 0.0));
    map.addReading(cell, Eigen::Vector3d(0.1, 1.1, 0.3));
    const CellFigures f = onlyCell(map);
    EXPECT_EQ(f.readings, 3);
    ASSERT_TRUE(f.detCov && f.log10DetCov);
    EXPECT_NEAR(*f.detCov, 8e-6, kDetTol);
    EXPECT_NEAR(*f.log10DetCov, -5.0969100, 1e-6);
    EXPECT_NEAR(*f.azErrDeg, -(5.7105931 + 4.7636417 + 5.1944289) / 3.0, 1e-6);
    EXPECT_NEAR(*f.azAbsErrDeg, (5.7105931 + 4.7636417 + 5.1944289) / 3.0, 1e-6);
    EXPECT_NEAR(*f.elErrDeg, 15.1953712 / 3.0, 1e-6);
    // Great-circle: 5.710593, 4.763642 (in the plane) and 16.038874.
    EXPECT_NEAR(*f.gcErrDeg, (5.7105931 + 4.7636417 + 16.0388736) / 3.0, 1e-6);
}

TEST(CovarianceMap, AzimuthErrorsWrapAroundPlusMinus180)
{
    // Truth at pan 180: estimates at azimuth -175 and +178 are off by +5
    // and -2 degrees, not by -355.
    CovarianceMap map;
    const SweepCellTruth cell{1.0, 180.0, 0.0};
    map.addReading(cell, at(1.0, -175.0, 0.0));
    map.addReading(cell, at(1.0, 178.0, 0.0));
    const CellFigures f = onlyCell(map);
    EXPECT_NEAR(*f.azErrDeg, 1.5, kAngleTol);
    EXPECT_NEAR(*f.azAbsErrDeg, 3.5, kAngleTol);
    EXPECT_NEAR(*f.elErrDeg, 0.0, kAngleTol);
    EXPECT_NEAR(*f.gcErrDeg, 3.5, kAngleTol);
    // Every reading and the truth lie in z = 0: Cov_e + Cov_s is singular.
    ASSERT_TRUE(f.detCov);
    EXPECT_EQ(*f.detCov, 0.0);
    EXPECT_FALSE(f.log10DetCov) << "log10 of 0 is not a number";

    // The same from the other side: truth at pan -180.
    CovarianceMap other;
    const SweepCellTruth minus{1.0, -180.0, 0.0};
    other.addReading(minus, at(1.0, 176.0, 0.0));
    other.addReading(minus, at(1.0, -178.0, 0.0));
    EXPECT_NEAR(*onlyCell(other).azErrDeg, (-4.0 + 2.0) / 2.0, kAngleTol);
}

TEST(CovarianceMap, ElevationErrorIsSigned)
{
    CovarianceMap map;
    const SweepCellTruth cell{2.0, 30.0, -60.0};
    map.addReading(cell, at(2.0, 30.0, -50.0));
    map.addReading(cell, at(2.0, 30.0, -80.0));
    map.addReading(cell, at(2.0, 30.0, -60.0));
    const CellFigures f = onlyCell(map);
    EXPECT_NEAR(*f.elErrDeg, (10.0 - 20.0 + 0.0) / 3.0, kAngleTol);
    EXPECT_NEAR(*f.elAbsErrDeg, 10.0, kAngleTol);
    EXPECT_NEAR(*f.azErrDeg, 0.0, kAngleTol);
}

TEST(CovarianceMap, OneReadingHasErrorsButNoCovariance)
{
    // N = 1: the sample covariance (divide by N - 1) is undefined, so the
    // figure of merit is absent; the mean errors are the reading's own.
    CovarianceMap map;
    const SweepCellTruth cell{1.5, 0.0, 0.0};
    map.addReading(cell, at(1.5, 10.0, -5.0));
    map.addReading(cell, std::nullopt);
    const CellFigures f = onlyCell(map);
    EXPECT_EQ(f.readings, 2);
    EXPECT_EQ(f.noBearing, 1);
    EXPECT_EQ(f.withPosition(), 1);
    EXPECT_NEAR(*f.azErrDeg, 10.0, kAngleTol);
    EXPECT_NEAR(*f.elErrDeg, -5.0, kAngleTol);
    EXPECT_FALSE(f.detCov);
    EXPECT_FALSE(f.log10DetCov);
}

TEST(CovarianceMap, CellWithOnlyNoBearingReadingsHasCountsOnly)
{
    CovarianceMap map;
    const SweepCellTruth cell{7.5, -90.0, 90.0};
    map.addReading(cell, std::nullopt);
    map.addReading(cell, std::nullopt);
    map.addReading(cell, Eigen::Vector3d::Zero());                                         // no direction
    map.addReading(cell, Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0)); // not a position
    const CellFigures f = onlyCell(map);
    EXPECT_EQ(f.readings, 4);
    EXPECT_EQ(f.noBearing, 4);
    EXPECT_FALSE(f.azErrDeg || f.elErrDeg || f.gcErrDeg || f.azAbsErrDeg || f.elAbsErrDeg || f.detCov || f.log10DetCov);
    EXPECT_EQ(formatCellFiguresCsv(f), "7.5,-90,90,4,4,,,,,,,");
}

TEST(CovarianceMap, EmptyCellIsListedEmpty)
{
    CovarianceMap map;
    EXPECT_TRUE(map.figures().empty());
    map.addCell({2.5, 15.0, -30.0});
    const CellFigures f = onlyCell(map);
    EXPECT_EQ(f.readings, 0);
    EXPECT_EQ(f.noBearing, 0);
    EXPECT_FALSE(f.azErrDeg || f.detCov);
    EXPECT_EQ(formatCellFiguresCsv(f), "2.5,15,-30,0,0,,,,,,,");
}

TEST(CovarianceMap, CellsComeInSweepOrderRangeTiltPan)
{
    CovarianceMap map;
    for (const double range : {2.5, 1.5})
        for (const double tilt : {15.0, -15.0})
            for (const double pan : {90.0, -90.0, 0.0})
                map.addReading({range, pan, tilt}, at(range, pan, tilt));
    const std::vector<CellFigures> cells = map.figures();
    ASSERT_EQ(cells.size(), 12u);
    EXPECT_EQ(map.readingCount(), 12u);
    EXPECT_EQ(cells[0].cell, (SweepCellTruth{1.5, -90.0, -15.0}));
    EXPECT_EQ(cells[1].cell, (SweepCellTruth{1.5, 0.0, -15.0}));
    EXPECT_EQ(cells[3].cell, (SweepCellTruth{1.5, -90.0, 15.0}));
    EXPECT_EQ(cells[6].cell, (SweepCellTruth{2.5, -90.0, -15.0}));
    for (const CellFigures &f : cells)
        EXPECT_NEAR(*f.gcErrDeg, 0.0, kAngleTol);
}

TEST(CovarianceMap, CsvRowHasTheContractColumns)
{
    CovarianceMap map;
    const SweepCellTruth cell{1.0, 0.0, 0.0};
    map.addReading(cell, Eigen::Vector3d(1.0, 0.0, 0.0));
    map.addReading(cell, Eigen::Vector3d(1.0, 0.0, 0.0));
    const CellFigures f = onlyCell(map);
    // No bias, no spread: det 0, and no log10 of it.
    EXPECT_EQ(formatCellFiguresCsv(f), "1,0,0,2,0,0,0,0,0,,0,0");
    EXPECT_TRUE(kCovarianceMapHeader.starts_with(
        "range_m,pan_deg,tilt_deg,n,n_no_bearing,az_err_deg,el_err_deg,gc_err_deg,det_cov,log10_det_cov,"));
}

namespace {

CellFigures figuresWith(SweepCellTruth cell, std::optional<double> azErr, std::optional<double> elErr)
{
    CellFigures f;
    f.cell = cell;
    f.readings = 50;
    f.noBearing = azErr ? 0 : 50;
    f.azErrDeg = azErr;
    f.elErrDeg = elErr;
    return f;
}

} // namespace

TEST(CovarianceMap, ComparisonFollowsThePapersTenDegreeRule)
{
    const SweepCellTruth c1{1.5, 0.0, 0.0}, c2{1.5, 15.0, 0.0}, c3{1.5, 30.0, 0.0}, c4{1.5, 45.0, 0.0},
        c5{1.5, 60.0, 0.0}, c6{1.5, 75.0, 0.0}, c7{1.5, 90.0, 0.0};
    const std::vector<CellFigures> a{
        figuresWith(c1, 2.0, -3.0),  // E_A = 5
        figuresWith(c2, -25.0, 5.0), // E_A = 30
        figuresWith(c3, 12.0, 0.0),  // E_A = 12
        figuresWith(c4, 0.0, -1.0),  // E_A = 1
        figuresWith(c5, 1.0, 1.0),   // only in A
        figuresWith(c6, 1.0, 1.0),   // B has no bearing there
        figuresWith(c7, -10.0, 0.0), // E_A = 10
    };
    const std::vector<CellFigures> b{
        figuresWith(c1, 20.0, 0.0), // E_B = 20: D = -15, A better
        figuresWith(c2, 4.0, -1.0), // E_B = 5: D = 25, B better
        figuresWith(c3, 1.0, -1.0), // E_B = 2: D = 10, comparable (not above 10)
        figuresWith(c4, -5.0, 6.0), // E_B = 11: D = -10, comparable
        figuresWith(c6, std::nullopt, std::nullopt),
        figuresWith(c7, 0.0, 19.9), // E_B = 19.9: D = -9.9, comparable
    };
    const MapComparison comparison = compareMaps(a, b);
    ASSERT_EQ(comparison.cells.size(), 7u);
    EXPECT_EQ(comparison.cells[0].cellClass, CellClass::Green);
    EXPECT_NEAR(*comparison.cells[0].differenceDeg, -15.0, 1e-12);
    EXPECT_EQ(comparison.cells[1].cellClass, CellClass::Red);
    EXPECT_EQ(comparison.cells[2].cellClass, CellClass::Yellow);
    EXPECT_EQ(comparison.cells[3].cellClass, CellClass::Yellow);
    EXPECT_EQ(comparison.cells[4].cellClass, CellClass::None);
    EXPECT_FALSE(comparison.cells[4].b);
    EXPECT_EQ(comparison.cells[5].cellClass, CellClass::None);
    EXPECT_EQ(comparison.cells[6].cellClass, CellClass::Yellow);
    EXPECT_EQ(comparison.green, 1);
    EXPECT_EQ(comparison.red, 1);
    EXPECT_EQ(comparison.yellow, 3);
    EXPECT_EQ(comparison.none, 2);

    EXPECT_EQ(formatCellComparisonCsv(comparison.cells[0]), "1.5,0,0,50,0,2,-3,50,0,20,0,5,20,-15,green");
    EXPECT_EQ(formatCellComparisonCsv(comparison.cells[4]), "1.5,60,0,50,0,1,1,,,,,2,,,none");
    EXPECT_EQ(cellClassName(CellClass::Yellow), "yellow");
}
