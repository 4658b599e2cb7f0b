#pragma once

// Messages of Foxglove's well-known schemas, JSON-encoded with the
// schemas' own field names and types, and the JSON schema each channel
// advertises (docs/file-formats.md, "Foxglove channels"):
//   foxglove.SceneUpdate      the neighbours of a board in its frame
//   foxglove.FrameTransforms  where each board's frame is
//   foxglove.Log              a board's log lines
// Times are nanoseconds since the Unix epoch, written as {sec, nsec}.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace reloki::foxglove {

inline constexpr std::string_view kSceneUpdate = "foxglove.SceneUpdate";
inline constexpr std::string_view kFrameTransforms = "foxglove.FrameTransforms";
inline constexpr std::string_view kLog = "foxglove.Log";

/// The frame every board's frame is placed in.
inline constexpr std::string_view kStationFrameId = "station";
/// A board's frame (pdoa-math.md, "Frames and units"): "board_3".
std::string boardFrameId(int boardId);

/// The JSON schema a channel of `schemaName` advertises (draft 2020-12);
/// empty for a name this file does not build.
const std::string &schemaText(std::string_view schemaName);

struct Colour {
    double r = 1.0, g = 1.0, b = 1.0, a = 1.0;
};

/// A neighbour's colour: the same for its id wherever it is drawn, hues
/// far apart for consecutive ids.
Colour neighbourColour(int neighbourId);

/// An uncertainty ellipsoid as a scaled and rotated sphere: its diameters
/// along its principal axes and the rotation from the frame to those axes.
struct Ellipsoid {
    Eigen::Vector3d diameters = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/// The ellipsoid `sigmas` standard deviations out of a position covariance
/// (m^2); a negative eigenvalue (rounding) counts as zero.
Ellipsoid uncertaintyEllipsoid(const Eigen::Matrix3d &covariance, double sigmas = 1.0);

/// One neighbour as the 3D panel draws it: a sphere at its position, its
/// name beside it, its 1-sigma ellipsoid (none for a zero covariance) and
/// its trail, oldest point first.
struct SceneNeighbour {
    int neighbourId = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    std::vector<Eigen::Vector3d> trail;
};

/// How long a neighbour stays drawn after its last update: a board
/// reports a neighbour lost after 3 s without it.
inline constexpr std::uint64_t kNeighbourLifetimeNs = 3'000'000'000;

/// A foxglove.SceneUpdate with one entity per neighbour ("neighbour_7") in
/// `frameId`, replacing that entity's earlier state.
std::string sceneUpdateJson(std::uint64_t timeNs, std::string_view frameId,
                            const std::vector<SceneNeighbour> &neighbours);

/// The trails of one board's neighbours: the last `capacity` positions of
/// each.
class NeighbourTrails {
public:
    explicit NeighbourTrails(std::size_t capacity) : m_capacity(capacity) {}
    /// Adds `position` to the neighbour's trail and returns the trail.
    std::vector<Eigen::Vector3d> add(int neighbourId, const Eigen::Vector3d &position);

private:
    std::size_t m_capacity;
    std::map<int, std::deque<Eigen::Vector3d>> m_trails;
};

/// One frame placed in another: v_parent = rotation * v_child + translation.
struct FrameTransform {
    std::string parentFrameId;
    std::string childFrameId;
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

/// A foxglove.FrameTransforms of every transform at `timeNs`.
std::string frameTransformsJson(std::uint64_t timeNs, const std::vector<FrameTransform> &transforms);

/// foxglove.LogLevel.
enum class LogLevel : int { Unknown = 0, Debug = 1, Info = 2, Warning = 3, Error = 4, Fatal = 5 };

/// A foxglove.Log of one line from `name` (its bytes that are no UTF-8
/// shown as U+FFFD).
std::string logJson(std::uint64_t timeNs, LogLevel level, std::string_view message, std::string_view name);

} // namespace reloki::foxglove
