#include "ArrayFile.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

using namespace reloki;

TEST(ArrayFile, ReadsFourPositions)
{
    const auto positions =
        parsePositionsJson(R"({"positions_m": [[0.01,0,0],[0,0.01,0],[0,0,0.01],[0,0,0]], "name": "bench array"})");
    ASSERT_TRUE(positions) << positions.error();
    EXPECT_EQ((*positions)[0], Eigen::Vector3d(0.01, 0, 0));
    EXPECT_EQ((*positions)[3], Eigen::Vector3d::Zero());
}

TEST(ArrayFile, ProblemsAreNamed)
{
    struct Case {
        const char *text;
        const char *reason;
    };
    for (const Case &c : {
             Case{"", "not valid JSON"},
             Case{R"({"positions_m": [[0,0,0],)", "not valid JSON"},
             Case{"[1,2,3]", "expected a JSON object"},
             Case{R"({"positions": []})", "missing the key \"positions_m\""},
             Case{R"({"positions_m": [[0,0,0],[1,0,0],[0,1,0]]})", "list of 4 positions"},
             Case{R"({"positions_m": "four"})", "list of 4 positions"},
             Case{R"({"positions_m": [[0,0,0],[1,0,0],[0,1],[0,0,1]]})", "[2] (antenna 3) must be [x, y, z]"},
             Case{R"({"positions_m": [[0,0,0],[1,0,0],[0,1,0],[0,"z",1]]})",
                  "antenna 4) holds a value that is not a number"},
         }) {
        const auto positions = parsePositionsJson(c.text);
        ASSERT_FALSE(positions) << c.text;
        EXPECT_NE(positions.error().find(c.reason), std::string::npos) << c.text << " -> " << positions.error();
    }
}

// The regression input of the config file fuzzer, as an array file.
TEST(ArrayFile, DeeplyNestedJsonIsRefused)
{
    const std::size_t depth = 200'000;
    const std::string text = R"({"positions_m": )" + std::string(depth, '[') + std::string(depth, ']') + "}";
    const auto positions = parsePositionsJson(text);
    ASSERT_FALSE(positions);
    EXPECT_NE(positions.error().find("nested deeper than"), std::string::npos) << positions.error();
}

TEST(ArrayFile, ADuplicateKeyIsRefusedNamingIt)
{
    const auto positions = parsePositionsJson(
        R"({"positions_m": [[0,0,0],[0.01,0,0],[0,0.01,0],[0,0,0.01]], "positions_m": [[1,0,0],[0,1,0],[0,0,1],[0,0,0]]})");
    ASSERT_FALSE(positions);
    EXPECT_NE(positions.error().find("\"positions_m\" appears twice"), std::string::npos) << positions.error();
}

// A board config file (`reloki config get`) holds the positions in "array".
TEST(ArrayFile, ReadsThePositionsOfABoardConfigFile)
{
    const auto positions = parsePositionsJson(
        R"({"array": {"positions_m": [[0,0,0],[0.01,0,0],[0,0.01,0],[0,0,0.01]]}, "schema_version": 1, "parameters": {}})");
    ASSERT_TRUE(positions) << positions.error();
    EXPECT_DOUBLE_EQ((*positions)[3].z(), 0.01);
}

TEST(ArrayFile, ANumberBeyondADoubleIsAnErrorNotACrash)
{
    const auto positions = parsePositionsJson(R"({"positions_m": [[1e400,0,0],[0,0.01,0],[0,0,0.01],[0,0,0]]})");
    ASSERT_FALSE(positions);
    EXPECT_NE(positions.error().find("not valid JSON"), std::string::npos) << positions.error();
}

TEST(ArrayFile, ReadTextFileRefusesMissingAndOversizedFiles)
{
    EXPECT_FALSE(readTextFile("/nonexistent/array.json"));
    const std::string path = testing::TempDir() + "reloki_big_array.json";
    {
        std::ofstream file(path);
        file << std::string(2048, ' ');
    }
    const auto small = readTextFile(path, 1024);
    ASSERT_FALSE(small);
    EXPECT_NE(small.error().find("larger than 1024 bytes"), std::string::npos);
    EXPECT_TRUE(readTextFile(path, 4096));
    std::remove(path.c_str());
}

TEST(ArrayFile, ANameBuildsTheBuiltInArrayAtTheSpacing)
{
    const Carrier carrier = *Carrier::forChannel(5);
    const auto rta = arrayFromNameOrFile("rta", carrier, 0.8);
    ASSERT_TRUE(rta) << rta.error();
    EXPECT_EQ(rta->kind(), ArrayKind::Rta);
    EXPECT_EQ(rta->positions(), ArrayGeometry::rta(carrier, 0.8)->positions());
    const auto orthogonal = arrayFromNameOrFile("orthogonal", carrier, 0.95);
    ASSERT_TRUE(orthogonal) << orthogonal.error();
    EXPECT_EQ(orthogonal->kind(), ArrayKind::Orthogonal);
    EXPECT_FALSE(arrayFromNameOrFile("rta", carrier, 0.0));
}

TEST(ArrayFile, AnyOtherWordIsAnArrayFileWhoseErrorsNameIt)
{
    const Carrier carrier = *Carrier::forChannel(9);
    const std::string path = testing::TempDir() + "reloki_named_array.json";
    {
        std::ofstream file(path);
        file << R"({"positions_m": [[0.01,0,0],[0,0.01,0],[0,0,0.01],[0,0,0]]})";
    }
    const auto custom = arrayFromNameOrFile(path, carrier, 0.95);
    ASSERT_TRUE(custom) << custom.error();
    EXPECT_EQ(custom->kind(), ArrayKind::Custom);
    EXPECT_EQ(custom->positions()[1], Eigen::Vector3d(0, 0.01, 0));
    {
        std::ofstream file(path);
        file << R"({"positions_m": [[0,0,0],[0,0,0],[0,0,0],[0,0,0]]})";
    }
    const auto coincident = arrayFromNameOrFile(path, carrier, 0.95);
    ASSERT_FALSE(coincident);
    EXPECT_EQ(coincident.error().rfind(path + ": ", 0), 0U) << coincident.error();
    std::remove(path.c_str());
    EXPECT_FALSE(arrayFromNameOrFile("custom", carrier, 0.95));
}

TEST(ArrayFile, OnlyRtaAndOrthogonalAreBuiltIn)
{
    EXPECT_EQ(builtInArrayKind("rta"), ArrayKind::Rta);
    EXPECT_EQ(builtInArrayKind("orthogonal"), ArrayKind::Orthogonal);
    EXPECT_EQ(builtInArrayKind("custom"), std::nullopt);
    EXPECT_EQ(builtInArrayKind("RTA"), std::nullopt);
    EXPECT_EQ(arrayKindFromName("custom"), ArrayKind::Custom);
    EXPECT_FALSE(ArrayGeometry::builtIn(ArrayKind::Custom, *Carrier::forChannel(5)));
}
