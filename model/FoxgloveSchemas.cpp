#include "FoxgloveSchemas.h"

#include <nlohmann/json.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace reloki::foxglove {

namespace {

using Json = nlohmann::ordered_json;

constexpr std::uint64_t kNsPerS = 1'000'000'000;
/// The marker sphere's diameter, metres: about a board's size.
constexpr double kMarkerDiameterM = 0.08;

// The schema text is built from these pieces, each the well-known type of
// the same name, inline (no $ref): the panels read plain nested objects.
Json numberType() { return Json{{"type", "number"}}; }
Json integerType(int minimum) { return Json{{"type", "integer"}, {"minimum", minimum}}; }
Json stringType() { return Json{{"type", "string"}}; }
Json booleanType() { return Json{{"type", "boolean"}}; }

Json objectType(const char *title, Json properties)
{
    Json required = Json::array();
    for (const auto &item : properties.items())
        required.push_back(item.key());
    Json object{{"type", "object"}, {"properties", std::move(properties)}, {"required", std::move(required)}};
    if (title)
        object["title"] = title;
    return object;
}

Json arrayOf(Json items) { return Json{{"type", "array"}, {"items", std::move(items)}}; }

Json timeType()
{
    return Json{{"type", "object"},
                {"title", "time"},
                {"properties",
                 {{"sec", integerType(0)}, {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", kNsPerS - 1}}}}}};
}

Json durationType()
{
    return Json{
        {"type", "object"},
        {"title", "duration"},
        {"properties",
         {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", kNsPerS - 1}}}}}};
}

Json vector3Type(const char *title)
{
    return objectType(title, {{"x", numberType()}, {"y", numberType()}, {"z", numberType()}});
}

Json quaternionType()
{
    return objectType("foxglove.Quaternion",
                      {{"x", numberType()}, {"y", numberType()}, {"z", numberType()}, {"w", numberType()}});
}

Json poseType()
{
    return objectType("foxglove.Pose",
                      {{"position", vector3Type("foxglove.Vector3")}, {"orientation", quaternionType()}});
}

Json colourType()
{
    return objectType("foxglove.Color",
                      {{"r", numberType()}, {"g", numberType()}, {"b", numberType()}, {"a", numberType()}});
}

Json enumType(const char *title, int last)
{
    return Json{{"title", title}, {"type", "integer"}, {"minimum", 0}, {"maximum", last}};
}

Json sceneUpdateSchema()
{
    const Json sphere =
        objectType("foxglove.SpherePrimitive",
                   {{"pose", poseType()}, {"size", vector3Type("foxglove.Vector3")}, {"color", colourType()}});
    const Json text = objectType("foxglove.TextPrimitive", {{"pose", poseType()},
                                                            {"billboard", booleanType()},
                                                            {"font_size", numberType()},
                                                            {"scale_invariant", booleanType()},
                                                            {"color", colourType()},
                                                            {"text", stringType()}});
    const Json line = objectType("foxglove.LinePrimitive", {{"type", enumType("foxglove.LineType", 2)},
                                                            {"pose", poseType()},
                                                            {"thickness", numberType()},
                                                            {"scale_invariant", booleanType()},
                                                            {"points", arrayOf(vector3Type("foxglove.Point3"))},
                                                            {"color", colourType()},
                                                            {"colors", arrayOf(colourType())},
                                                            {"indices", arrayOf(integerType(0))}});
    // The primitives the station never sends are arrays of objects here.
    const Json unused = arrayOf(Json{{"type", "object"}});
    const Json entity = objectType(
        "foxglove.SceneEntity",
        {{"timestamp", timeType()},
         {"frame_id", stringType()},
         {"id", stringType()},
         {"lifetime", durationType()},
         {"frame_locked", booleanType()},
         {"metadata", arrayOf(objectType("foxglove.KeyValuePair", {{"key", stringType()}, {"value", stringType()}}))},
         {"arrows", unused},
         {"cubes", unused},
         {"spheres", arrayOf(sphere)},
         {"cylinders", unused},
         {"lines", arrayOf(line)},
         {"triangles", unused},
         {"texts", arrayOf(text)},
         {"models", unused}});
    const Json deletion = objectType(
        "foxglove.SceneEntityDeletion",
        {{"timestamp", timeType()}, {"type", enumType("foxglove.SceneEntityDeletionType", 1)}, {"id", stringType()}});
    return objectType("foxglove.SceneUpdate", {{"deletions", arrayOf(deletion)}, {"entities", arrayOf(entity)}});
}

Json frameTransformsSchema()
{
    const Json transform = objectType("foxglove.FrameTransform", {{"timestamp", timeType()},
                                                                  {"parent_frame_id", stringType()},
                                                                  {"child_frame_id", stringType()},
                                                                  {"translation", vector3Type("foxglove.Vector3")},
                                                                  {"rotation", quaternionType()}});
    return objectType("foxglove.FrameTransforms", {{"transforms", arrayOf(transform)}});
}

Json logSchema()
{
    return objectType("foxglove.Log", {{"timestamp", timeType()},
                                       {"level", enumType("foxglove.LogLevel", 5)},
                                       {"message", stringType()},
                                       {"name", stringType()},
                                       {"file", stringType()},
                                       {"line", integerType(0)}});
}

Json timeJson(std::uint64_t timeNs) { return Json{{"sec", timeNs / kNsPerS}, {"nsec", timeNs % kNsPerS}}; }

Json vector3Json(const Eigen::Vector3d &v) { return Json{{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }

Json quaternionJson(const Eigen::Quaterniond &q)
{
    return Json{{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}};
}

Json poseJson(const Eigen::Vector3d &position, const Eigen::Quaterniond &orientation = Eigen::Quaterniond::Identity())
{
    return Json{{"position", vector3Json(position)}, {"orientation", quaternionJson(orientation)}};
}

Json colourJson(const Colour &c) { return Json{{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}}; }

Json sphereJson(const Eigen::Vector3d &position, const Eigen::Quaterniond &orientation, const Eigen::Vector3d &size,
                const Colour &colour)
{
    return Json{{"pose", poseJson(position, orientation)}, {"size", vector3Json(size)}, {"color", colourJson(colour)}};
}

Json entityJson(std::uint64_t timeNs, std::string_view frameId, const SceneNeighbour &neighbour)
{
    const Colour colour = neighbourColour(neighbour.neighbourId);
    Json spheres = Json::array();
    spheres.push_back(sphereJson(neighbour.position, Eigen::Quaterniond::Identity(),
                                 Eigen::Vector3d::Constant(kMarkerDiameterM), colour));
    if (!neighbour.covariance.isZero()) {
        const Ellipsoid ellipsoid = uncertaintyEllipsoid(neighbour.covariance);
        Colour translucent = colour;
        translucent.a = 0.25;
        spheres.push_back(sphereJson(neighbour.position, ellipsoid.orientation, ellipsoid.diameters, translucent));
    }
    const std::string name = "neighbour " + std::to_string(neighbour.neighbourId);
    Json texts = Json::array();
    texts.push_back(Json{{"pose", poseJson(neighbour.position + Eigen::Vector3d(0.0, 0.0, kMarkerDiameterM))},
                         {"billboard", true},
                         {"font_size", 14.0},
                         {"scale_invariant", true},
                         {"color", colourJson(colour)},
                         {"text", name}});
    Json lines = Json::array();
    if (neighbour.trail.size() > 1) {
        Json points = Json::array();
        for (const Eigen::Vector3d &point : neighbour.trail)
            points.push_back(vector3Json(point));
        lines.push_back(Json{{"type", 0}, // LINE_STRIP
                             {"pose", poseJson(Eigen::Vector3d::Zero())},
                             {"thickness", 2.0},
                             {"scale_invariant", true},
                             {"points", std::move(points)},
                             {"color", colourJson(colour)},
                             {"colors", Json::array()},
                             {"indices", Json::array()}});
    }
    return Json{
        {"timestamp", timeJson(timeNs)},
        {"frame_id", frameId},
        {"id", "neighbour_" + std::to_string(neighbour.neighbourId)},
        {"lifetime", timeJson(kNeighbourLifetimeNs)},
        {"frame_locked", false},
        {"metadata", Json::array({Json{{"key", "neighbour_id"}, {"value", std::to_string(neighbour.neighbourId)}}})},
        {"arrows", Json::array()},
        {"cubes", Json::array()},
        {"spheres", std::move(spheres)},
        {"cylinders", Json::array()},
        {"lines", std::move(lines)},
        {"triangles", Json::array()},
        {"texts", std::move(texts)},
        {"models", Json::array()}};
}

} // namespace

std::string boardFrameId(int boardId) { return "board_" + std::to_string(boardId); }

const std::string &schemaText(std::string_view schemaName)
{
    const auto text = [](Json schema) {
        Json document{{"$schema", "https://json-schema.org/draft/2020-12/schema"}};
        document.update(schema);
        return document.dump();
    };
    static const std::string sceneUpdate = text(sceneUpdateSchema());
    static const std::string frameTransforms = text(frameTransformsSchema());
    static const std::string log = text(logSchema());
    static const std::string none;
    if (schemaName == kSceneUpdate)
        return sceneUpdate;
    if (schemaName == kFrameTransforms)
        return frameTransforms;
    if (schemaName == kLog)
        return log;
    return none;
}

Colour neighbourColour(int neighbourId)
{
    // Golden-ratio hue steps; HSV with full saturation and value.
    const double hue = std::fmod(0.6 + 0.618033988749895 * neighbourId, 1.0) * 6.0;
    const double f = hue - std::floor(hue);
    const double q = 1.0 - f;
    switch (static_cast<int>(hue) % 6) {
    case 0:
        return {1.0, f, 0.0, 1.0};
    case 1:
        return {q, 1.0, 0.0, 1.0};
    case 2:
        return {0.0, 1.0, f, 1.0};
    case 3:
        return {0.0, q, 1.0, 1.0};
    case 4:
        return {f, 0.0, 1.0, 1.0};
    default:
        return {1.0, 0.0, q, 1.0};
    }
}

Ellipsoid uncertaintyEllipsoid(const Eigen::Matrix3d &covariance, double sigmas)
{
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    Eigen::Matrix3d axes = solver.eigenvectors();
    if (axes.determinant() < 0.0)
        axes.col(2) = -axes.col(2); // a rotation, not a reflection
    Ellipsoid ellipsoid;
    for (int n = 0; n < 3; ++n)
        ellipsoid.diameters[n] = 2.0 * sigmas * std::sqrt(std::max(solver.eigenvalues()[n], 0.0));
    ellipsoid.orientation = Eigen::Quaterniond(axes).normalized();
    return ellipsoid;
}

std::string sceneUpdateJson(std::uint64_t timeNs, std::string_view frameId,
                            const std::vector<SceneNeighbour> &neighbours)
{
    Json entities = Json::array();
    for (const SceneNeighbour &neighbour : neighbours)
        entities.push_back(entityJson(timeNs, frameId, neighbour));
    return Json{{"deletions", Json::array()}, {"entities", std::move(entities)}}.dump();
}

std::vector<Eigen::Vector3d> NeighbourTrails::add(int neighbourId, const Eigen::Vector3d &position)
{
    std::deque<Eigen::Vector3d> &trail = m_trails[neighbourId];
    trail.push_back(position);
    while (trail.size() > m_capacity)
        trail.pop_front();
    return {trail.begin(), trail.end()};
}

std::string frameTransformsJson(std::uint64_t timeNs, const std::vector<FrameTransform> &transforms)
{
    Json list = Json::array();
    for (const FrameTransform &transform : transforms)
        list.push_back(Json{{"timestamp", timeJson(timeNs)},
                            {"parent_frame_id", transform.parentFrameId},
                            {"child_frame_id", transform.childFrameId},
                            {"translation", vector3Json(transform.translation)},
                            {"rotation", quaternionJson(transform.rotation)}});
    return Json{{"transforms", std::move(list)}}.dump();
}

std::string logJson(std::uint64_t timeNs, LogLevel level, std::string_view message, std::string_view name)
{
    const Json log{{"timestamp", timeJson(timeNs)},
                   {"level", static_cast<int>(level)},
                   {"message", message},
                   {"name", name},
                   {"file", ""},
                   {"line", 0}};
    return log.dump(-1, ' ', false, Json::error_handler_t::replace);
}

} // namespace reloki::foxglove
