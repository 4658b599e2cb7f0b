#include "Angles.h"
#include "EstimationSettings.h"

#include <gtest/gtest.h>

using namespace reloki;

TEST(EstimationSettings, DefaultsAreThePapersRtaOnChannel5)
{
    const Result<EstimationSettings> settings = estimationSettingsFromParameters({});
    ASSERT_TRUE(settings) << settings.error();
    EXPECT_EQ(settings->geometry.kind(), ArrayKind::Rta);
    EXPECT_EQ(settings->geometry.carrier().channel, 5);
    EXPECT_NEAR(settings->geometry.baselineLengths()(0), 0.95 * Carrier::forChannel(5)->wavelength() / 2.0, 1e-12);
    EXPECT_NEAR(radToDeg(settings->estimator.thresholdRad), 165.0, 1e-12);
    EXPECT_EQ(settings->estimator.incidence, IncidenceModel::Exact);
    for (double bias : settings->estimator.biasRad)
        EXPECT_EQ(bias, 0.0);
}

TEST(EstimationSettings, ParametersShapeTheEstimator)
{
    ParameterValues values{
        {"radio.channel", std::int32_t{1}}, {"array.kind", std::int32_t{1}},           {"array.spacing_factor", 0.8},
        {"pdoa.threshold_deg", 150.0},      {"pdoa.incidence_model", std::int32_t{1}}, {biasParameterName(3), 12.5}};
    const Result<EstimationSettings> settings = estimationSettingsFromParameters(values);
    ASSERT_TRUE(settings) << settings.error();
    EXPECT_EQ(settings->geometry.kind(), ArrayKind::Orthogonal);
    EXPECT_EQ(settings->geometry.carrier().channel, 9);
    EXPECT_NEAR(settings->geometry.baselineLengths()(3), 0.8 * Carrier::forChannel(9)->wavelength() / 2.0, 1e-12);
    EXPECT_NEAR(radToDeg(settings->estimator.thresholdRad), 150.0, 1e-12);
    EXPECT_EQ(settings->estimator.incidence, IncidenceModel::Paper);
    EXPECT_NEAR(radToDeg(settings->estimator.biasRad[3]), 12.5, 1e-12);
}

TEST(EstimationSettings, CustomArraysComeFromThePositionParameters)
{
    ParameterValues values{{"array.kind", std::int32_t{2}}};
    const double mm[4][3] = {{11, 0, -2}, {-4, 9, 0}, {-6, -8, 1}, {1, 0, 12}};
    for (std::size_t a = 0; a < 4; ++a)
        for (std::size_t axis = 0; axis < 3; ++axis)
            values[antennaPositionParameterName(a, axis)] = mm[a][axis];
    const Result<EstimationSettings> settings = estimationSettingsFromParameters(values);
    ASSERT_TRUE(settings) << settings.error();
    EXPECT_EQ(settings->geometry.kind(), ArrayKind::Custom);
    EXPECT_NEAR(settings->geometry.positions()[3].z(), 0.012, 1e-15);

    // A flat array is refused with the geometry's reason.
    for (std::size_t a = 0; a < 4; ++a)
        values[antennaPositionParameterName(a, 2)] = 0.0;
    const Result<EstimationSettings> flat = estimationSettingsFromParameters(values);
    ASSERT_FALSE(flat);
    EXPECT_NE(flat.error().find("do not span 3D"), std::string::npos) << flat.error();
}

TEST(EstimationSettings, WrongTypesAreNamed)
{
    const Result<EstimationSettings> settings = estimationSettingsFromParameters({{"pdoa.threshold_deg", true}});
    ASSERT_FALSE(settings);
    EXPECT_NE(settings.error().find("pdoa.threshold_deg"), std::string::npos);
}
