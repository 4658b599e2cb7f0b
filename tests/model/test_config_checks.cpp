#include "ConfigChecks.h"

#include <gtest/gtest.h>

#include <string>

using namespace reloki;

namespace {

ParameterValues customArray(const std::array<std::array<double, 3>, 4> &positionsMm)
{
    ParameterValues values{{"array.kind", std::int32_t{2}}};
    for (std::size_t antenna = 0; antenna < 4; ++antenna)
        for (std::size_t axis = 0; axis < 3; ++axis)
            values[antennaPositionParameterName(antenna, axis)] = positionsMm[antenna][axis];
    return values;
}

// Four antennas on one plane (z = 0).
const std::array<std::array<double, 3>, 4> kFlat{{{10, 0, 0}, {0, 10, 0}, {-10, 0, 0}, {0, -10, 0}}};

std::string allMessages(const std::vector<ConfigIssue> &issues)
{
    std::string text;
    for (const ConfigIssue &issue : issues)
        text += issue.message + "\n";
    return text;
}

} // namespace

TEST(ConfigChecks, TheSchemaDefaultsPassWithoutFindings)
{
    const ConfigCheckResult result = checkConfig({});
    EXPECT_FALSE(result.hasErrors()) << allMessages(result.errors);
    EXPECT_TRUE(result.warnings.empty()) << allMessages(result.warnings);

    ParameterValues every;
    for (const ParameterSpec &spec : ParameterSchema::board().parameters())
        every[spec.name] = spec.defaultValue;
    EXPECT_FALSE(checkConfig(every).hasErrors());
    EXPECT_TRUE(checkConfig(every).warnings.empty());
}

TEST(ConfigChecks, AThresholdOutside90To180IsAnErrorNamingIt)
{
    for (double degrees : {60.0, 89.9, 180.5}) {
        const ConfigCheckResult result = checkConfig({{"pdoa.threshold_deg", degrees}});
        ASSERT_EQ(result.errors.size(), 1u) << degrees;
        EXPECT_EQ(result.errors[0].parameters, std::vector<std::string>{"pdoa.threshold_deg"});
        EXPECT_NE(result.errors[0].message.find("90..180 deg"), std::string::npos) << result.errors[0].message;
    }
    for (double degrees : {90.0, 120.0, 180.0})
        EXPECT_FALSE(checkConfig({{"pdoa.threshold_deg", degrees}}).hasErrors()) << degrees;
}

TEST(ConfigChecks, AValueOfTheWrongTypeIsAnError)
{
    const ConfigCheckResult result = checkConfig({{"pdoa.threshold_deg", std::int32_t{150}}});
    ASSERT_EQ(result.errors.size(), 1u);
    EXPECT_TRUE(result.errors[0].involves("pdoa.threshold_deg"));
    EXPECT_NE(result.errors[0].message.find("real number"), std::string::npos) << result.errors[0].message;
}

TEST(ConfigChecks, CoplanarCustomPositionsDoNotSpan3D)
{
    const ConfigCheckResult result = checkConfig(customArray(kFlat));
    ASSERT_EQ(result.errors.size(), 1u) << allMessages(result.errors);
    const ConfigIssue &issue = result.errors[0];
    EXPECT_NE(issue.message.find("one plane (rank 2)"), std::string::npos) << issue.message;
    EXPECT_NE(issue.message.find("array.a1_x_mm .. array.a4_z_mm"), std::string::npos) << issue.message;
    EXPECT_TRUE(issue.involves("array.kind"));
    for (std::size_t antenna = 0; antenna < 4; ++antenna)
        for (std::size_t axis = 0; axis < 3; ++axis)
            EXPECT_TRUE(issue.involves(antennaPositionParameterName(antenna, axis)));
    EXPECT_EQ(issue.parameters.front(), "array.kind") << "schema order";
}

TEST(ConfigChecks, CollinearPositionsSayOneLine)
{
    const ConfigCheckResult result = checkConfig(customArray({{{0, 0, 0}, {5, 0, 0}, {10, 0, 0}, {15, 0, 0}}}));
    ASSERT_EQ(result.errors.size(), 1u);
    EXPECT_NE(result.errors[0].message.find("one line"), std::string::npos) << result.errors[0].message;
}

TEST(ConfigChecks, CoincidingAntennasAreNamed)
{
    const ConfigCheckResult result = checkConfig(customArray({{{5, 5, 0}, {5, 5, 0}, {-10, 0, 0}, {0, 0, 15}}}));
    ASSERT_EQ(result.errors.size(), 1u) << allMessages(result.errors);
    const ConfigIssue &issue = result.errors[0];
    EXPECT_NE(issue.message.find("antennas A1 and A2 coincide at (5.00, 5.00, 0.00) mm"), std::string::npos)
        << issue.message;
    EXPECT_TRUE(issue.involves("array.a1_y_mm"));
    EXPECT_TRUE(issue.involves("array.a2_z_mm"));
    EXPECT_FALSE(issue.involves("array.a3_x_mm"));
    EXPECT_TRUE(issue.involves("array.kind"));
}

TEST(ConfigChecks, BadCustomPositionsAreOnlyAWarningWhileTheKindDoesNotUseThem)
{
    ParameterValues values = customArray(kFlat);
    values["array.kind"] = std::int32_t{0}; // rta
    const ConfigCheckResult result = checkConfig(values);
    EXPECT_FALSE(result.hasErrors()) << allMessages(result.errors);
    ASSERT_EQ(result.warnings.size(), 1u);
    EXPECT_NE(result.warnings[0].message.find("not used while array.kind is rta"), std::string::npos)
        << result.warnings[0].message;
}

TEST(ConfigChecks, TheOrthogonalArrayWarnsThatItsDiagonalPairsAreAmbiguous)
{
    const ConfigCheckResult result = checkConfig({{"array.kind", std::int32_t{1}}});
    EXPECT_FALSE(result.hasErrors()) << allMessages(result.errors);
    ASSERT_EQ(result.warnings.size(), 1u) << allMessages(result.warnings);
    const ConfigIssue &issue = result.warnings[0];
    // d = 0.95 lambda/2 = 21.94 mm on the axes; the diagonals are sqrt(2) d.
    EXPECT_NE(issue.message.find("pairs (2,1) (31.03 mm), (3,2) (31.03 mm) and (1,3) (31.03 mm) are longer than "
                                 "lambda/2 = 23.10 mm on channel 5"),
              std::string::npos)
        << issue.message;
    EXPECT_EQ(issue.message.find("(4,1)"), std::string::npos) << issue.message;
    EXPECT_TRUE(issue.involves("radio.channel"));
    EXPECT_TRUE(issue.involves("array.kind"));
    EXPECT_TRUE(issue.involves("array.spacing_factor"));
    EXPECT_FALSE(issue.involves("array.a1_x_mm"));
}

TEST(ConfigChecks, AnArrayWithNoUnambiguousSpanCanNeverGiveABearing)
{
    // Every edge of this tetrahedron is longer than lambda/2.
    const ConfigCheckResult result = checkConfig({{"array.spacing_factor", 1.2}});
    ASSERT_EQ(result.errors.size(), 1u) << allMessages(result.errors);
    EXPECT_NE(result.errors[0].message.find("no pair is shorter than lambda/2"), std::string::npos)
        << result.errors[0].message;
    EXPECT_NE(result.errors[0].message.find("never compute a bearing"), std::string::npos);
    EXPECT_TRUE(result.errors[0].involves("array.spacing_factor"));
    ASSERT_EQ(result.warnings.size(), 1u);
    EXPECT_NE(result.warnings[0].message.find("(4,3)"), std::string::npos) << result.warnings[0].message;

    // Orthogonal beyond spacing 1: the axis pairs are ambiguous too.
    EXPECT_TRUE(checkConfig({{"array.kind", std::int32_t{1}}, {"array.spacing_factor", 1.05}}).hasErrors());
    EXPECT_FALSE(checkConfig({{"array.kind", std::int32_t{1}}, {"array.spacing_factor", 1.0}}).hasErrors());
}

TEST(ConfigChecks, Channel5CustomPositionsOnChannel9AreRefusedNamingTheChannel)
{
    // The default custom positions are the channel-5 RTA.
    ParameterValues values{{"array.kind", std::int32_t{2}}};
    EXPECT_FALSE(checkConfig(values).hasErrors());
    values["radio.channel"] = std::int32_t{1};
    const ConfigCheckResult result = checkConfig(values);
    ASSERT_EQ(result.errors.size(), 1u) << allMessages(result.errors);
    EXPECT_TRUE(result.errors[0].involves("radio.channel"));
    EXPECT_NE(result.errors[0].message.find("on channel 9"), std::string::npos) << result.errors[0].message;
    // The rta kind scales with the channel: fine on 9.
    EXPECT_FALSE(checkConfig({{"radio.channel", std::int32_t{1}}}).hasErrors());
}

TEST(ConfigChecks, ARefusedValueIsReportedOnceNotAgainAsAGeometryFinding)
{
    const ConfigCheckResult result = checkConfig({{"array.spacing_factor", 3.0}});
    ASSERT_EQ(result.errors.size(), 1u) << allMessages(result.errors);
    EXPECT_NE(result.errors[0].message.find("0.5..1.5"), std::string::npos) << result.errors[0].message;
    EXPECT_TRUE(result.warnings.empty()) << allMessages(result.warnings);
}

TEST(ConfigChecks, ThePaperIncidenceModelWarnsOffItsArray)
{
    EXPECT_TRUE(checkConfig({{"pdoa.incidence_model", std::int32_t{1}}}).warnings.empty());
    const ConfigCheckResult spaced =
        checkConfig({{"pdoa.incidence_model", std::int32_t{1}}, {"array.spacing_factor", 0.8}});
    ASSERT_EQ(spaced.warnings.size(), 1u) << allMessages(spaced.warnings);
    EXPECT_TRUE(spaced.warnings[0].involves("pdoa.incidence_model"));
    EXPECT_TRUE(spaced.warnings[0].involves("array.spacing_factor"));
    EXPECT_NE(spaced.warnings[0].message.find("not 0.8"), std::string::npos) << spaced.warnings[0].message;

    const ConfigCheckResult custom =
        checkConfig({{"pdoa.incidence_model", std::int32_t{1}}, {"array.kind", std::int32_t{2}}});
    ASSERT_EQ(custom.warnings.size(), 1u) << allMessages(custom.warnings);
    EXPECT_TRUE(custom.warnings[0].involves("array.kind"));
}

TEST(ConfigChecks, OtherWarnings)
{
    const ConfigCheckResult backoff =
        checkConfig({{"csma.backoff_min_ms", std::int32_t{20}}, {"csma.backoff_max_ms", std::int32_t{10}}});
    ASSERT_EQ(backoff.warnings.size(), 1u);
    EXPECT_NE(backoff.warnings[0].message.find("csma.backoff_min_ms (20 ms) is above csma.backoff_max_ms (10 ms)"),
              std::string::npos)
        << backoff.warnings[0].message;
    EXPECT_TRUE(checkConfig({{"csma.backoff_min_ms", std::int32_t{12}}}).warnings.empty()) << "equal is fine";

    const ConfigCheckResult sfd = checkConfig({{"pdoa.sfd_correction", false}});
    ASSERT_EQ(sfd.warnings.size(), 1u);
    EXPECT_EQ(sfd.warnings[0].parameters, std::vector<std::string>{"pdoa.sfd_correction"});

    const ConfigCheckResult iq = checkConfig({{"report.raw_iq", false}});
    ASSERT_EQ(iq.warnings.size(), 1u);
    EXPECT_NE(iq.warnings[0].message.find("calibrate"), std::string::npos);

    const ConfigCheckResult unknown = checkConfig({{"vendor.extra", 1.0}});
    EXPECT_FALSE(unknown.hasErrors());
    ASSERT_EQ(unknown.warnings.size(), 1u);
    EXPECT_TRUE(unknown.warnings[0].involves("vendor.extra"));
}

TEST(ConfigChecks, ARequestIsRefusedOnlyForAnErrorItTakesPartIn)
{
    const ParameterValues board{{"pdoa.threshold_deg", 150.0}};
    const ConfigRequestCheck refused = checkConfigRequest(board, {{"pdoa.threshold_deg", 60.0}});
    EXPECT_TRUE(refused.refused());
    ASSERT_EQ(refused.issues.size(), 1u);
    EXPECT_EQ(refused.issues[0].finding, ConfigRequestFinding::Refusing);
    EXPECT_TRUE(refused.issues[0].issue.involves("pdoa.threshold_deg"));

    const ConfigRequestCheck fixed =
        checkConfigRequest({{"pdoa.threshold_deg", 60.0}}, {{"pdoa.threshold_deg", 120.0}});
    EXPECT_FALSE(fixed.refused());
    EXPECT_TRUE(fixed.issues.empty());
}

TEST(ConfigChecks, AProblemTheRequestDoesNotTouchIsPreExistingNotARefusal)
{
    const ParameterValues board{{"pdoa.threshold_deg", 60.0}, {"report.raw_iq", false}};
    const ConfigRequestCheck check = checkConfigRequest(board, {{"pdoa.sfd_correction", false}});
    EXPECT_FALSE(check.refused());
    ASSERT_EQ(check.issues.size(), 2u);
    EXPECT_EQ(check.issues[0].finding, ConfigRequestFinding::PreExisting);
    EXPECT_TRUE(check.issues[0].issue.involves("pdoa.threshold_deg"));
    // The request's own warning; the board's report.raw_iq warning is not the request's.
    EXPECT_EQ(check.issues[1].finding, ConfigRequestFinding::Warning);
    EXPECT_TRUE(check.issues[1].issue.involves("pdoa.sfd_correction"));
}

TEST(ConfigChecks, ARequestIsCheckedWithTheBoardsOtherValues)
{
    // The backoff warning needs both values: the board's maximum and the requested minimum.
    const ConfigRequestCheck check =
        checkConfigRequest({{"csma.backoff_max_ms", std::int32_t{10}}}, {{"csma.backoff_min_ms", std::int32_t{20}}});
    EXPECT_FALSE(check.refused());
    ASSERT_EQ(check.issues.size(), 1u);
    EXPECT_EQ(check.issues[0].finding, ConfigRequestFinding::Warning);
}
