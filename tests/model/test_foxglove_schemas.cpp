// Foxglove's well-known messages as the station builds them: the field
// names and types of foxglove.SceneUpdate, FrameTransforms and Log, the
// uncertainty ellipsoid's principal axes, and the schema each channel
// advertises. tests/e2e/test_export_foxglove validates whole messages
// against @foxglove/schemas.
#include "FoxgloveSchemas.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace reloki::foxglove;
using Json = nlohmann::json;

namespace {

constexpr std::uint64_t kTimeNs = 1'700'000'123'456'789'012ull;

Eigen::Matrix3d matrixOf(const Ellipsoid &ellipsoid)
{
    const Eigen::Matrix3d rotation = ellipsoid.orientation.toRotationMatrix();
    const Eigen::Vector3d semiAxes = ellipsoid.diameters / 2.0;
    return rotation * semiAxes.cwiseAbs2().asDiagonal() * rotation.transpose();
}

SceneNeighbour neighbourSeven()
{
    SceneNeighbour neighbour;
    neighbour.neighbourId = 7;
    neighbour.position = {1.0, 2.0, 0.5};
    neighbour.covariance = Eigen::Vector3d(0.04, 0.01, 0.0025).asDiagonal();
    neighbour.trail = {{0.9, 2.0, 0.5}, {1.0, 2.0, 0.5}};
    return neighbour;
}

} // namespace

TEST(FoxgloveSchemas, EllipsoidDiametersAreTwoSigmasAlongThePrincipalAxes)
{
    const Ellipsoid ellipsoid = uncertaintyEllipsoid(Eigen::Vector3d(4.0, 1.0, 0.25).asDiagonal());
    Eigen::Vector3d sorted = ellipsoid.diameters;
    std::sort(sorted.data(), sorted.data() + 3);
    EXPECT_NEAR(sorted[0], 1.0, 1e-12);
    EXPECT_NEAR(sorted[1], 2.0, 1e-12);
    EXPECT_NEAR(sorted[2], 4.0, 1e-12);
    EXPECT_NEAR(ellipsoid.orientation.norm(), 1.0, 1e-12);
}

TEST(FoxgloveSchemas, EllipsoidOfARotatedCovarianceIsThatCovariance)
{
    const Eigen::Matrix3d rotation =
        (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
    const Eigen::Matrix3d covariance = rotation * Eigen::Vector3d(0.09, 0.04, 0.01).asDiagonal() * rotation.transpose();
    const Ellipsoid ellipsoid = uncertaintyEllipsoid(covariance);
    EXPECT_TRUE(matrixOf(ellipsoid).isApprox(covariance, 1e-9)) << matrixOf(ellipsoid);
    // A rotation, never a reflection: Foxglove takes a unit quaternion.
    EXPECT_NEAR(ellipsoid.orientation.toRotationMatrix().determinant(), 1.0, 1e-12);
}

TEST(FoxgloveSchemas, EllipsoidScalesWithSigmasAndIgnoresRoundingBelowZero)
{
    Eigen::Matrix3d covariance = Eigen::Vector3d(1.0, 1.0, -1e-18).asDiagonal();
    const Ellipsoid ellipsoid = uncertaintyEllipsoid(covariance, 2.0);
    Eigen::Vector3d sorted = ellipsoid.diameters;
    std::sort(sorted.data(), sorted.data() + 3);
    EXPECT_EQ(sorted[0], 0.0);
    EXPECT_NEAR(sorted[2], 4.0, 1e-12);
}

TEST(FoxgloveSchemas, SceneUpdateHasOneEntityPerNeighbourWithEveryField)
{
    const Json update = Json::parse(sceneUpdateJson(kTimeNs, "board_3", {neighbourSeven()}));
    ASSERT_TRUE(update.at("deletions").is_array());
    ASSERT_EQ(update.at("entities").size(), 1u);
    const Json &entity = update["entities"][0];
    EXPECT_EQ(entity.at("timestamp").at("sec"), 1'700'000'123u);
    EXPECT_EQ(entity.at("timestamp").at("nsec"), 456'789'012u);
    EXPECT_EQ(entity.at("frame_id"), "board_3");
    EXPECT_EQ(entity.at("id"), "neighbour_7");
    EXPECT_EQ(entity.at("lifetime").at("sec"), 3);
    EXPECT_EQ(entity.at("frame_locked"), false);
    for (const char *field :
         {"metadata", "arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"})
        EXPECT_TRUE(entity.at(field).is_array()) << field;
    // The marker and the ellipsoid, both at the neighbour.
    ASSERT_EQ(entity["spheres"].size(), 2u);
    for (const Json &sphere : entity["spheres"]) {
        EXPECT_EQ(sphere.at("pose").at("position").at("x"), 1.0);
        EXPECT_EQ(sphere.at("pose").at("position").at("y"), 2.0);
        EXPECT_TRUE(sphere.at("pose").at("orientation").contains("w"));
        EXPECT_TRUE(sphere.at("color").contains("a"));
    }
    EXPECT_NEAR(entity["spheres"][1]["size"]["x"].get<double>() + entity["spheres"][1]["size"]["y"].get<double>() +
                    entity["spheres"][1]["size"]["z"].get<double>(),
                0.4 + 0.2 + 0.1, 1e-9);
    ASSERT_EQ(entity["texts"].size(), 1u);
    EXPECT_EQ(entity["texts"][0].at("text"), "neighbour 7");
    EXPECT_EQ(entity["texts"][0].at("billboard"), true);
    ASSERT_EQ(entity["lines"].size(), 1u);
    const Json &trail = entity["lines"][0];
    EXPECT_EQ(trail.at("type"), 0); // LINE_STRIP
    EXPECT_EQ(trail.at("points").size(), 2u);
    EXPECT_EQ(trail.at("points")[0].at("x"), 0.9);
    EXPECT_TRUE(trail.at("colors").is_array());
    EXPECT_TRUE(trail.at("indices").is_array());
}

TEST(FoxgloveSchemas, NoEllipsoidWithoutACovarianceAndNoLineWithoutATrail)
{
    SceneNeighbour neighbour = neighbourSeven();
    neighbour.covariance.setZero();
    neighbour.trail = {neighbour.position};
    const Json entity = Json::parse(sceneUpdateJson(kTimeNs, "board_3", {neighbour}))["entities"][0];
    EXPECT_EQ(entity["spheres"].size(), 1u);
    EXPECT_EQ(entity["lines"].size(), 0u);
}

TEST(FoxgloveSchemas, TrailsKeepTheLastPointsOfEachNeighbour)
{
    NeighbourTrails trails(3);
    for (int n = 0; n < 5; ++n)
        trails.add(1, Eigen::Vector3d(n, 0, 0));
    const std::vector<Eigen::Vector3d> trail = trails.add(1, Eigen::Vector3d(5, 0, 0));
    ASSERT_EQ(trail.size(), 3u);
    EXPECT_EQ(trail.front().x(), 3.0);
    EXPECT_EQ(trail.back().x(), 5.0);
    EXPECT_EQ(trails.add(2, Eigen::Vector3d::Zero()).size(), 1u);
}

TEST(FoxgloveSchemas, FrameTransformsPlaceTheChildInTheParent)
{
    FrameTransform transform;
    transform.parentFrameId = std::string(kStationFrameId);
    transform.childFrameId = boardFrameId(3);
    transform.translation = {1.0, -2.0, 0.0};
    const Json message = Json::parse(frameTransformsJson(kTimeNs, {transform}));
    ASSERT_EQ(message.at("transforms").size(), 1u);
    const Json &t = message["transforms"][0];
    EXPECT_EQ(t.at("parent_frame_id"), "station");
    EXPECT_EQ(t.at("child_frame_id"), "board_3");
    EXPECT_EQ(t.at("translation").at("y"), -2.0);
    EXPECT_EQ(t.at("rotation").at("w"), 1.0);
    EXPECT_EQ(t.at("timestamp").at("nsec"), 456'789'012u);
}

TEST(FoxgloveSchemas, LogCarriesTheLevelAndReplacesBytesThatAreNoUtf8)
{
    const Json log = Json::parse(logJson(kTimeNs, LogLevel::Warning, "queue \xff full", "board 3"));
    EXPECT_EQ(log.at("level"), 3);
    EXPECT_EQ(log.at("message"), "queue \xEF\xBF\xBD full");
    EXPECT_EQ(log.at("name"), "board 3");
    EXPECT_EQ(log.at("file"), "");
    EXPECT_EQ(log.at("line"), 0);
}

TEST(FoxgloveSchemas, EachChannelAdvertisesTheSchemaOfItsName)
{
    for (std::string_view name : {kSceneUpdate, kFrameTransforms, kLog}) {
        const Json schema = Json::parse(schemaText(name));
        EXPECT_EQ(schema.at("title"), std::string(name));
        EXPECT_EQ(schema.at("type"), "object");
        EXPECT_EQ(schema.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
    }
    const Json log = Json::parse(schemaText(kLog));
    EXPECT_EQ(log.at("required"), Json::parse(R"(["timestamp","level","message","name","file","line"])"));
    const Json entity = Json::parse(schemaText(kSceneUpdate))["properties"]["entities"]["items"];
    EXPECT_EQ(entity.at("properties").at("spheres").at("items").at("title"), "foxglove.SpherePrimitive");
    EXPECT_TRUE(schemaText("reloki.Estimate").empty());
}

TEST(FoxgloveSchemas, NeighbourColoursAreColoursAndDifferForNeighbours)
{
    for (int id = 0; id < 40; ++id) {
        const Colour c = neighbourColour(id);
        for (double channel : {c.r, c.g, c.b, c.a}) {
            EXPECT_GE(channel, 0.0);
            EXPECT_LE(channel, 1.0);
        }
        const Colour next = neighbourColour(id + 1);
        EXPECT_GT(std::abs(c.r - next.r) + std::abs(c.g - next.g) + std::abs(c.b - next.b), 0.2) << id;
    }
}
