// Values typed or computed for a board, checked against its schema before
// anything is written (reloki config set, reloki calibrate, the wizard).
#include "ParameterWrites.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

using namespace reloki;

namespace {

bool contains(const std::string &text, const std::string &part) { return text.find(part) != std::string::npos; }

} // namespace

TEST(ParameterWrites, TypedValuesInDisplayUnitsBecomeWritesInTheOrderGiven)
{
    const TypedParameterWrites typed =
        parseParameterWrites({{"pdoa.threshold_deg", "150"}, {"twr.range_offset_m", "-12.5"}});
    ASSERT_TRUE(typed.problems.empty());
    ASSERT_EQ(typed.writes.size(), 2U);
    EXPECT_EQ(typed.writes[0].spec->name, "pdoa.threshold_deg");
    EXPECT_EQ(typed.writes[1].spec->name, "twr.range_offset_m");
    // Typed in centimetres, stored in metres.
    EXPECT_DOUBLE_EQ(std::get<double>(typed.writes[1].value), -0.125);
}

TEST(ParameterWrites, EveryProblemIsFoundNotOnlyTheFirst)
{
    const TypedParameterWrites typed = parseParameterWrites({{"no.such", "1"},
                                                             {"pdoa.threshold_deg", "150"},
                                                             {"pdoa.threshold_deg", "160"},
                                                             {"board.schema_version", "1"},
                                                             {"pdoa.threshold_deg_x", "1"}});
    ASSERT_EQ(typed.problems.size(), 4U);
    EXPECT_EQ(typed.problems[0], "unknown parameter 'no.such'");
    EXPECT_EQ(typed.problems[1], "pdoa.threshold_deg is given more than once");
    EXPECT_EQ(typed.problems[2], "board.schema_version is read-only");
    EXPECT_EQ(typed.problems[3], "unknown parameter 'pdoa.threshold_deg_x'");
}

TEST(ParameterWrites, AValueOutsideItsLimitsIsToldInTheUnitTyped)
{
    const TypedParameterWrites unparsed = parseParameterWrites({{"pdoa.threshold_deg", "wide"}});
    ASSERT_EQ(unparsed.problems.size(), 1U);
    EXPECT_TRUE(contains(unparsed.problems[0], "(limits 90 deg to 180 deg)")) << unparsed.problems[0];

    const TypedParameterWrites scaled = parseParameterWrites({{"twr.range_offset_m", "300"}});
    ASSERT_EQ(scaled.problems.size(), 1U);
    EXPECT_TRUE(contains(scaled.problems[0], "(limits -200 cm to 200 cm, got 300 cm)")) << scaled.problems[0];
    EXPECT_TRUE(scaled.writes.empty());

    // Booleans name what they take in the parse error itself.
    const TypedParameterWrites flag = parseParameterWrites({{"report.raw_iq", "maybe"}});
    ASSERT_EQ(flag.problems.size(), 1U);
    EXPECT_FALSE(contains(flag.problems[0], "limits")) << flag.problems[0];
}

TEST(ParameterWrites, ComputedValuesAreWrittenAllOrNothing)
{
    const Result<std::vector<ParameterWrite>> fits =
        checkedParameterWrites({{"pdoa.threshold_deg", 150.0}, {"twr.range_offset_m", 0.05}});
    ASSERT_TRUE(fits);
    ASSERT_EQ(fits->size(), 2U);
    EXPECT_EQ((*fits)[1].spec->name, "twr.range_offset_m");

    const Result<std::vector<ParameterWrite>> beyond =
        checkedParameterWrites({{"pdoa.threshold_deg", 150.0}, {"twr.range_offset_m", 5.0}});
    ASSERT_FALSE(beyond);
    EXPECT_TRUE(contains(beyond.error(), "twr.range_offset_m")) << beyond.error();
}

TEST(ParameterWrites, ApplyingAFileWritesItsChangedWritableParametersOnly)
{
    ParameterValues board;
    for (const ParameterSpec &spec : ParameterSchema::board().parameters())
        board[spec.name] = spec.defaultValue;
    ConfigFile file;
    file.parameters = {{"pdoa.threshold_deg", 150.0}, {"twr.range_offset_m", 0.0}};
    file.unknownParameters["x.future"] = "1";
    const std::vector<ParameterWrite> writes = changedParameterWrites(diffConfig(board, file));
    ASSERT_EQ(writes.size(), 1U);
    EXPECT_EQ(writes[0].spec->name, "pdoa.threshold_deg");
    EXPECT_EQ(writes[0].value, ParameterValue{150.0});
}
