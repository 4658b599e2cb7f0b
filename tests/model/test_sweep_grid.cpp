// SweepGrid: the cells of a pan/tilt sweep in the order every part visits
// them, and the plan's JSON as a session file's sweep_plan marker holds it.
#include "Angles.h"
#include "SweepGrid.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace reloki;

TEST(SweepGrid, ThePapersGridHas2275CellsRangeMajorThenTiltThenPan)
{
    const SweepGrid grid;
    EXPECT_EQ(grid.problem(), std::nullopt);
    EXPECT_EQ(grid.pansDeg().size(), 25u);
    EXPECT_EQ(grid.tiltsDeg().size(), 13u);
    EXPECT_EQ(grid.rangesM().size(), 7u);
    EXPECT_EQ(grid.cellCount(), 2275u);
    const SweepCell first = grid.cell(0);
    EXPECT_DOUBLE_EQ(radToDeg(first.panRad), -180.0);
    EXPECT_DOUBLE_EQ(radToDeg(first.tiltRad), -90.0);
    EXPECT_DOUBLE_EQ(first.rangeM, 1.5);
    const SweepCell second = grid.cell(1);
    EXPECT_NEAR(radToDeg(second.panRad), -165.0, 1e-9);
    EXPECT_NEAR(radToDeg(second.tiltRad), -90.0, 1e-9);
    const SweepCell nextTilt = grid.cell(25);
    EXPECT_NEAR(radToDeg(nextTilt.panRad), -180.0, 1e-9);
    EXPECT_NEAR(radToDeg(nextTilt.tiltRad), -75.0, 1e-9);
    const SweepCell last = grid.cell(2274);
    EXPECT_EQ(last.index, 2274u);
    EXPECT_NEAR(radToDeg(last.panRad), 180.0, 1e-9);
    EXPECT_NEAR(radToDeg(last.tiltRad), 90.0, 1e-9);
    EXPECT_NEAR(last.rangeM, 7.5, 1e-12);
}

TEST(SweepGrid, TheNamedGridsAreThePapersTheCoarseAndTheOneBetweenThePapersNodes)
{
    EXPECT_EQ(SweepGrid::named("paper"), SweepGrid{});
    const std::optional<SweepGrid> coarse = SweepGrid::named("coarse");
    ASSERT_TRUE(coarse);
    EXPECT_EQ(coarse->cellCount(), 90u);
    const std::optional<SweepGrid> between = SweepGrid::named("between");
    ASSERT_TRUE(between);
    EXPECT_EQ(between->problem(), std::nullopt);
    EXPECT_EQ(between->pansDeg().size(), 24u);
    EXPECT_EQ(between->tiltsDeg().size(), 12u);
    EXPECT_EQ(between->cellCount(), 2016u);
    // Every cell is half a step from the paper grid's nodes in pan and tilt.
    for (const double pan : between->pansDeg())
        EXPECT_NEAR(std::fmod(pan + 180.0, 15.0), 7.5, 1e-9) << pan;
    for (const double tilt : between->tiltsDeg())
        EXPECT_NEAR(std::fmod(tilt + 90.0, 15.0), 7.5, 1e-9) << tilt;
    EXPECT_EQ(between->readingsPerCell, SweepGrid{}.readingsPerCell);
    EXPECT_FALSE(SweepGrid::named("fine"));
}

TEST(SweepGrid, ItsJsonReadsBackAsTheSameGrid)
{
    SweepGrid grid;
    grid.panStepDeg = 30.0;
    grid.tiltMinDeg = -60.0;
    grid.rangeMaxM = 3.5;
    grid.readingsPerCell = 12;
    const Result<SweepGrid> back = SweepGrid::fromJson(grid.toJson());
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(*back, grid);
    EXPECT_EQ(SweepGrid::fromJson(SweepGrid{}.toJson()).value(), SweepGrid{});
}

TEST(SweepPlan, ItsSourceReadsBackAndAPlanWithoutOneHasNone)
{
    SweepPlan plan;
    plan.grid.readingsPerCell = 7;
    plan.source = SweepSource{3, 2};
    const std::string json = plan.toJson();
    const Result<SweepPlan> back = SweepPlan::fromJson(json);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(*back, plan);
    EXPECT_NE(json.find(R"("source":{"board_id":3,"neighbour_id":2})"), std::string::npos) << json;
    // The grid's keys are as they were: a reader of the grid alone reads it.
    EXPECT_EQ(SweepGrid::fromJson(json).value(), plan.grid);
    EXPECT_EQ((SweepPlan{plan.grid, std::nullopt}.toJson()), plan.grid.toJson());
    // A plan recorded before sources were has none.
    const Result<SweepPlan> old = SweepPlan::fromJson(plan.grid.toJson());
    ASSERT_TRUE(old) << old.error();
    EXPECT_EQ(old->grid, plan.grid);
    EXPECT_FALSE(old->source);
}

TEST(SweepPlan, ASourceThatIsNotTwoIdsIsNamed)
{
    const std::string grid = SweepGrid{}.toJson();
    for (const char *source :
         {R"("source": 3)", R"("source": {"board_id": 3})", R"("source": {"neighbour_id": 2})",
          R"("source": {"board_id": 3, "neighbour_id": 70000})", R"("source": {"board_id": -1, "neighbour_id": 2})",
          R"("source": {"board_id": "3", "neighbour_id": 2})"}) {
        const std::string text = grid.substr(0, grid.size() - 1) + ", " + source + "}";
        const Result<SweepPlan> plan = SweepPlan::fromJson(text);
        ASSERT_FALSE(plan) << text;
        EXPECT_NE(plan.error().find("\"source\""), std::string::npos) << plan.error();
    }
    const Result<SweepPlan> broken = SweepPlan::fromJson("{");
    ASSERT_FALSE(broken);
    EXPECT_NE(broken.error().find("sweep plan"), std::string::npos) << broken.error();
}

TEST(SweepGrid, ABadPlanNamesWhatIsWrong)
{
    const auto errorOf = [](const char *text) {
        const Result<SweepGrid> grid = SweepGrid::fromJson(text);
        EXPECT_FALSE(grid) << text;
        return grid ? std::string() : grid.error();
    };
    EXPECT_NE(errorOf("").find("sweep plan"), std::string::npos);
    EXPECT_NE(errorOf("[1, 2]").find("not a JSON object"), std::string::npos);
    EXPECT_NE(
        errorOf(R"({"tilt_deg": [-90, 90, 15], "range_m": [1, 2, 1], "readings_per_cell": 5})").find("\"pan_deg\""),
        std::string::npos);
    EXPECT_NE(
        errorOf(R"({"pan_deg": [0, 10], "tilt_deg": [-90, 90, 15], "range_m": [1, 2, 1], "readings_per_cell": 5})")
            .find("[min, max, step]"),
        std::string::npos);
    EXPECT_NE(
        errorOf(R"({"pan_deg": [0, 10, 5], "tilt_deg": [-90, 90, 15], "range_m": [1, 2, 1], "readings_per_cell": 1.5})")
            .find("readings_per_cell"),
        std::string::npos);
    EXPECT_NE(
        errorOf(R"({"pan_deg": [0, 10, 5], "tilt_deg": [-100, 90, 15], "range_m": [1, 2, 1], "readings_per_cell": 5})")
            .find("tilt"),
        std::string::npos);
    EXPECT_NE(
        errorOf(R"({"pan_deg": [0, 10, -5], "tilt_deg": [0, 0, 15], "range_m": [1, 2, 1], "readings_per_cell": 5})")
            .find("pan"),
        std::string::npos);
    EXPECT_NE(
        errorOf(R"({"pan_deg": [0, 10, 5], "tilt_deg": [0, 0, 15], "range_m": [1, 2, 1], "readings_per_cell": 0})")
            .find("readings per cell"),
        std::string::npos);
    // A typo's grid of a billion cells is refused, not enumerated.
    EXPECT_NE(
        errorOf(
            R"({"pan_deg": [-180, 180, 0.0001], "tilt_deg": [-90, 90, 0.001], "range_m": [1, 2, 1], "readings_per_cell": 5})")
            .find("more than"),
        std::string::npos);
    EXPECT_NE(errorOf(std::string(100, '[').c_str()).find("sweep plan"), std::string::npos);
}
