// NiceNumbers: the round numbers of the charts' ticks and the 3D view's
// enlargement, 1, 2 or 5 times a power of ten.
#include "NiceNumbers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace reloki;

TEST(NiceNumbers, AtLeastIsTheNextRoundNumberUp)
{
    EXPECT_DOUBLE_EQ(niceNumberAtLeast(0.37), 0.5);
    EXPECT_DOUBLE_EQ(niceNumberAtLeast(1.2), 2.0);
    EXPECT_DOUBLE_EQ(niceNumberAtLeast(2.0), 2.0);
    EXPECT_DOUBLE_EQ(niceNumberAtLeast(4.99), 5.0);
    EXPECT_DOUBLE_EQ(niceNumberAtLeast(7.0), 10.0);
    EXPECT_DOUBLE_EQ(niceNumberAtLeast(72.0), 100.0);
    EXPECT_DOUBLE_EQ(niceNumberAtLeast(0.011), 0.02);
}

TEST(NiceNumbers, AtMostIsTheNextRoundNumberDown)
{
    EXPECT_DOUBLE_EQ(niceNumberAtMost(0.37), 0.2);
    EXPECT_DOUBLE_EQ(niceNumberAtMost(1.9), 1.0);
    EXPECT_DOUBLE_EQ(niceNumberAtMost(5.0), 5.0);
    EXPECT_DOUBLE_EQ(niceNumberAtMost(9.99), 5.0);
    EXPECT_DOUBLE_EQ(niceNumberAtMost(50.0), 50.0);
}

TEST(NiceNumbers, ExactPowersOfTenStayThemselvesDespiteLogRounding)
{
    for (int exponent = -6; exponent <= 6; ++exponent) {
        const double power = std::pow(10.0, exponent);
        EXPECT_DOUBLE_EQ(niceNumberAtLeast(power), power) << exponent;
        EXPECT_DOUBLE_EQ(niceNumberAtMost(power), power) << exponent;
    }
}

TEST(NiceNumbers, WhatIsNoPositiveNumberComesBackAsItIs)
{
    EXPECT_EQ(niceNumberAtLeast(0.0), 0.0);
    EXPECT_EQ(niceNumberAtMost(-3.0), -3.0);
    EXPECT_TRUE(std::isnan(niceNumberAtLeast(std::numeric_limits<double>::quiet_NaN())));
    EXPECT_TRUE(std::isinf(niceNumberAtMost(std::numeric_limits<double>::infinity())));
}
