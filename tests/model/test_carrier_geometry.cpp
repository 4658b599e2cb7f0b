#include "Angles.h"
#include "ArrayGeometry.h"
#include "Carrier.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <utility>
#include <vector>

using namespace reloki;

namespace {

Carrier channel5() { return *Carrier::forChannel(5); }

ArrayGeometry::Positions rtaPositionsCh5() { return ArrayGeometry::rtaPositions(0.95 * channel5().wavelength() / 2.0); }

} // namespace

TEST(Carrier, Channel5And9WavelengthsMatchTheReference)
{
    EXPECT_NEAR(Carrier::forChannel(5)->wavelength() * 1e3, 46.196, 5e-4);
    EXPECT_NEAR(Carrier::forChannel(9)->wavelength() * 1e3, 37.534, 5e-4);
    EXPECT_NEAR(channel5().wavenumber(), 2.0 * kPi / channel5().wavelength(), 1e-12);
}

TEST(Carrier, OtherChannelsAreRefused)
{
    for (int channel : {0, 1, 2, 3, 4, 6, 7, 8, 10, -5})
        EXPECT_FALSE(Carrier::forChannel(channel).has_value()) << channel;
}

TEST(ArrayGeometry, RtaIsARegularTetrahedronCentredOnTheOrigin)
{
    const Result<ArrayGeometry> rta = ArrayGeometry::rta(channel5());
    ASSERT_TRUE(rta) << rta.error();
    const double edge = 0.95 * channel5().wavelength() / 2.0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        EXPECT_NEAR(rta->baselineLengths()(static_cast<Eigen::Index>(pair)), edge, 1e-15) << pair;
        EXPECT_FALSE(rta->isAmbiguous(pair)) << pair;
    }
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d &p : rta->positions())
        centroid += p / 4.0;
    EXPECT_LT(centroid.norm(), 1e-15);
    // A4 protrudes on top, the other three share one plane below it.
    EXPECT_NEAR(rta->positions()[3].z(), 0.75 * edge * std::sqrt(2.0 / 3.0), 1e-15);
    EXPECT_DOUBLE_EQ(rta->positions()[0].z(), rta->positions()[1].z());
    EXPECT_DOUBLE_EQ(rta->positions()[1].z(), rta->positions()[2].z());
    EXPECT_EQ(rta->kind(), ArrayKind::Rta);
}

TEST(ArrayGeometry, RowsAreDerivedFromPositionsInPairOrder)
{
    const Result<ArrayGeometry> rta = ArrayGeometry::rta(channel5());
    ASSERT_TRUE(rta);
    const ArrayGeometry::Positions &p = rta->positions();
    // (2,1), (3,2), (1,3), (4,1), (4,2), (4,3)
    const std::array<std::pair<int, int>, 6> pairs{{{2, 1}, {3, 2}, {1, 3}, {4, 1}, {4, 2}, {4, 3}}};
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const Eigen::Vector3d b = p[pairs[i].first - 1] - p[pairs[i].second - 1];
        EXPECT_LT((rta->baselines().row(static_cast<Eigen::Index>(i)).transpose() - b).norm(), 1e-18);
        EXPECT_LT((rta->rows().row(static_cast<Eigen::Index>(i)).transpose() - b.normalized()).norm(), 1e-15);
    }
    EXPECT_EQ(pairLabel(0), "(2,1)");
    EXPECT_EQ(pairLabel(5), "(4,3)");
}

TEST(ArrayGeometry, OrthogonalBasePairsAreAmbiguous)
{
    const Result<ArrayGeometry> orthogonal = ArrayGeometry::orthogonal(channel5());
    ASSERT_TRUE(orthogonal) << orthogonal.error();
    // The pairs between two arms are d * sqrt(2) > lambda / 2 long.
    for (std::size_t pair = 0; pair < 3; ++pair)
        EXPECT_TRUE(orthogonal->isAmbiguous(pair)) << pair;
    for (std::size_t pair = 3; pair < 6; ++pair)
        EXPECT_FALSE(orthogonal->isAmbiguous(pair)) << pair;
    EXPECT_EQ(orthogonal->positions()[3], Eigen::Vector3d::Zero());
}

TEST(ArrayGeometry, AmbiguityFollowsTheCarrier)
{
    // Channel 5 positions are too far apart for channel 9's shorter wavelength.
    const Result<ArrayGeometry> onChannel9 = ArrayGeometry::fromPositions(rtaPositionsCh5(), *Carrier::forChannel(9));
    ASSERT_TRUE(onChannel9);
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        EXPECT_TRUE(onChannel9->isAmbiguous(pair));
    // Scaled to channel 9 they are fine again.
    const Result<ArrayGeometry> scaled = ArrayGeometry::rta(*Carrier::forChannel(9));
    ASSERT_TRUE(scaled);
    EXPECT_FALSE(scaled->isAmbiguous(0));
}

TEST(ArrayGeometry, HalfWavelengthEdgeIsNotAmbiguousButLongerIs)
{
    EXPECT_FALSE(ArrayGeometry::rta(channel5(), 1.0)->isAmbiguous(0));
    EXPECT_TRUE(ArrayGeometry::rta(channel5(), 1.001)->isAmbiguous(0));
}

TEST(ArrayGeometry, RefusesNonFinitePositionsNamingTheAntenna)
{
    for (std::size_t antenna = 0; antenna < 4; ++antenna) {
        for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
            ArrayGeometry::Positions positions = rtaPositionsCh5();
            positions[antenna].y() = bad;
            const Result<ArrayGeometry> geometry = ArrayGeometry::fromPositions(positions, channel5());
            ASSERT_FALSE(geometry);
            EXPECT_NE(geometry.error().find("antenna " + std::to_string(antenna + 1)), std::string::npos)
                << geometry.error();
            EXPECT_NE(geometry.error().find("not finite"), std::string::npos) << geometry.error();
        }
    }
}

TEST(ArrayGeometry, RefusesCoincidingAntennasNamingThePair)
{
    ArrayGeometry::Positions positions = rtaPositionsCh5();
    positions[3] = positions[1];
    const Result<ArrayGeometry> geometry = ArrayGeometry::fromPositions(positions, channel5());
    ASSERT_FALSE(geometry);
    EXPECT_NE(geometry.error().find("antennas 2 and 4 coincide"), std::string::npos) << geometry.error();
}

TEST(ArrayGeometry, RefusesPlanarAndCollinearArrays)
{
    ArrayGeometry::Positions planar = rtaPositionsCh5();
    planar[3].z() = planar[0].z();
    planar[3].x() = 0.004;
    const Result<ArrayGeometry> flat = ArrayGeometry::fromPositions(planar, channel5());
    ASSERT_FALSE(flat);
    EXPECT_NE(flat.error().find("do not span 3D"), std::string::npos) << flat.error();
    EXPECT_NE(flat.error().find("plane"), std::string::npos) << flat.error();

    const ArrayGeometry::Positions line{{{0, 0, 0}, {0.01, 0, 0}, {0.02, 0, 0}, {0.03, 0, 0}}};
    const Result<ArrayGeometry> collinear = ArrayGeometry::fromPositions(line, channel5());
    ASSERT_FALSE(collinear);
    EXPECT_NE(collinear.error().find("line"), std::string::npos) << collinear.error();
}

TEST(ArrayGeometry, RefusesABadSpacingFactor)
{
    for (double spacing :
         {0.0, -0.95, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        const Result<ArrayGeometry> rta = ArrayGeometry::rta(channel5(), spacing);
        ASSERT_FALSE(rta);
        EXPECT_NE(rta.error().find("spacing"), std::string::npos);
    }
}

TEST(ArrayGeometry, NumericalRankCountsIndependentRows)
{
    ArrayGeometry::PairMatrix rows = ArrayGeometry::PairMatrix::Zero();
    EXPECT_EQ(numericalRank(rows), 0);
    rows.row(0) << 1, 0, 0;
    rows.row(1) << -1, 0, 0;
    EXPECT_EQ(numericalRank(rows), 1);
    rows.row(2) << 0, 1, 0;
    EXPECT_EQ(numericalRank(rows), 2);
    rows.row(5) << 0, 0, 1;
    EXPECT_EQ(numericalRank(rows), 3);
}

TEST(Angles, WrapIsHalfOpenAtMinusPi)
{
    EXPECT_DOUBLE_EQ(wrapAngle(kPi), kPi);
    EXPECT_DOUBLE_EQ(wrapAngle(-kPi), kPi);
    EXPECT_NEAR(wrapAngle(3.0 * kPi), kPi, 1e-12);
    EXPECT_NEAR(wrapAngle(2.0 * kPi + 0.25), 0.25, 1e-12);
    EXPECT_NEAR(wrapAngle(-2.0 * kPi - 0.25), -0.25, 1e-12);
    EXPECT_DOUBLE_EQ(wrapAngle(0.0), 0.0);
    EXPECT_NEAR(radToDeg(degToRad(165.0)), 165.0, 1e-12);
}

TEST(Angles, WrapWithinATurnIsRemaindersResultBitForBit)
{
    // The short cut for angles a turn or so out of range gives what the
    // remainder gives, to the last bit, at the edges and in between.
    auto byRemainder = [](double rad) {
        double wrapped = std::remainder(rad, 2.0 * kPi);
        return wrapped <= -kPi ? wrapped + 2.0 * kPi : wrapped;
    };
    std::vector<double> angles = {kPi,
                                  -kPi,
                                  3.0 * kPi,
                                  -3.0 * kPi,
                                  9.0,
                                  -9.0,
                                  9.000001,
                                  -9.000001,
                                  std::nextafter(kPi, 10.0),
                                  std::nextafter(-kPi, -10.0),
                                  2.0 * kPi,
                                  -2.0 * kPi};
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> any(-20.0, 20.0);
    for (int i = 0; i < 100000; ++i)
        angles.push_back(any(rng));
    for (const double rad : angles)
        EXPECT_EQ(wrapAngle(rad), byRemainder(rad)) << std::hexfloat << rad;
}

namespace {

// How many doubles lie between a and b (0 when equal; signed zeros equal).
std::int64_t unitsInTheLastPlace(double a, double b)
{
    auto ordered = [](double value) {
        std::int64_t bits = 0;
        std::memcpy(&bits, &value, sizeof bits);
        return bits < 0 ? std::numeric_limits<std::int64_t>::min() - bits : bits;
    };
    const std::int64_t x = ordered(a);
    const std::int64_t y = ordered(b);
    return x > y ? x - y : y - x;
}

} // namespace

TEST(Angles, VectorisableAtan2IsWithinTwoUnitsInTheLastPlaceOfStdAtan2)
{
    // Every quadrant, both sides of the tan(pi/8) turn, tiny and huge
    // ratios, and the signed zeros and axes, as one (y, x) at a time and
    // as the six the correction takes at once.
    std::vector<std::pair<double, double>> points = {{0.0, 0.0},
                                                     {-0.0, 0.0},
                                                     {0.0, -0.0},
                                                     {-0.0, -0.0},
                                                     {1.0, 0.0},
                                                     {-1.0, 0.0},
                                                     {0.0, 1.0},
                                                     {0.0, -1.0},
                                                     {1.0, 1.0},
                                                     {-1.0, -1.0},
                                                     {1e-300, 1.0},
                                                     {1.0, 1e-300},
                                                     {-1.0, 1.0},
                                                     {1.0, -1.0},
                                                     {3.0, -2.0},
                                                     {-2.0, 3.0},
                                                     {0.41421356237309504880, 1.0}};
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_real_distribution<double> exponent(-30.0, 30.0);
    for (int i = 0; i < 200000; ++i)
        points.emplace_back(unit(rng) * std::exp2(exponent(rng)),
                            unit(rng) * std::exp2(i % 2 == 0 ? exponent(rng) : 0.0));
    for (const auto &[y, x] : points)
        EXPECT_LE(unitsInTheLastPlace(vectorisableAtan2(y, x), std::atan2(y, x)), 2) << std::hexfloat << y << " " << x;

    const std::array<double, 6> ys = {0.5, -0.5, 2.0, -2.0, 0.0, 1e-9};
    const std::array<double, 6> xs = {1.0, -1.0, -0.25, 0.25, -3.0, -1.0};
    const std::array<double, 6> angles = vectorisableAtan2(ys, xs);
    for (std::size_t i = 0; i < ys.size(); ++i)
        EXPECT_LE(unitsInTheLastPlace(angles[i], std::atan2(ys[i], xs[i])), 2) << i;
}

TEST(Angles, VectorisableCosIsWithinOneEMinus15OfStdCos)
{
    std::vector<double> angles = {0.0, -0.0, kPi, -kPi, 0.5 * kPi, -0.5 * kPi, 2.0 * kPi, 1e-300, 1e5, -1e5};
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> near(-20.0, 20.0);
    std::uniform_real_distribution<double> far(-1e5, 1e5);
    for (int i = 0; i < 200000; ++i)
        angles.push_back(i % 10 == 0 ? far(rng) : near(rng));
    for (const double rad : angles)
        EXPECT_NEAR(vectorisableCos(rad), std::cos(rad), 1e-15) << std::hexfloat << rad;
    // Beyond its range it still gives a cosine's value, never more.
    for (const double rad : {1e300, -1e300, 1e20})
        EXPECT_LE(std::abs(vectorisableCos(rad)), 1.0) << rad;
    EXPECT_TRUE(std::isnan(vectorisableCos(std::numeric_limits<double>::quiet_NaN())));

    const std::array<double, 6> some = {0.1, -1.2, 2.9, -3.4, 7.0, -12.5};
    const std::array<double, 6> cosines = vectorisableCos(some);
    for (std::size_t i = 0; i < some.size(); ++i)
        EXPECT_NEAR(cosines[i], std::cos(some[i]), 1e-15) << i;
}
