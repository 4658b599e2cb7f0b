#pragma once

// What a recording's producers queue (any thread) and its worker writes
// (the recorder thread): the items and the bounded queue between them.

#include "Recorder.h"
#include "SessionSchema.h"
#include "SwarmPose.h"

#include <QString>

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <variant>
#include <vector>

namespace reloki {

struct RecorderBoardItem {
    int slot = 0;
    qint64 hostUs = 0;
    QString link;
    std::optional<proto::BoardInfo> info;
};

/// What a recording keeps of the station's sample of one RPP (a fraction
/// of a NeighbourSample, so the queue stays small).
struct RecordedStationEstimate {
    std::uint16_t boardId = 0;
    std::array<double, 4> phaseRad{};
    BearingStatus status = BearingStatus::TooFewRows;
    std::uint8_t mask = 0;
    AzEl azEl;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    bool hasPosition = false; ///< a bearing and a range

    explicit RecordedStationEstimate(const NeighbourSample &sample);
};

struct RecorderFrameItem {
    int slot = 0;
    BoardFrame frame;
    std::optional<RecordedStationEstimate> station;
};

struct RecorderMarkerItem {
    qint64 hostUs = 0;
    std::optional<int> slot;
    QString note;
    const char *kind = session::kMarkerUser;
    /// The cell fields (rig_cell, sweep_cell_end); NULL when unset.
    std::optional<std::uint32_t> cellIndex = std::nullopt;
    std::optional<double> trueRangeM = std::nullopt;
    std::optional<double> panDeg = std::nullopt;
    std::optional<double> tiltDeg = std::nullopt;
};

/// One board's pose in the swarm frame (a swarm_poses row).
struct RecorderSwarmPoseItem {
    SwarmPose pose;
};

using RecorderItem = std::variant<RecorderBoardItem, RecorderFrameItem, RecorderMarkerItem, RecorderSwarmPoseItem>;

/// What the producers (any thread) and the worker share.
struct RecorderInbox {
    /// False until the file is open, and again once stopped or failed: then
    /// the producers' calls return at once.
    std::atomic<bool> accepting{false};

    std::mutex itemsMutex;
    std::vector<RecorderItem> items; ///< in arrival order
    bool overflowed = false;
    /// Asks the worker for a batch before its timer does (set and cleared
    /// under itemsMutex by the Recorder, so it never outlives the worker).
    std::function<void()> wakeWorker; ///< at Recorder::kWakeItems waiting

    mutable std::mutex statsMutex;
    RecorderStats stats;
    qint64 startedUs = 0;
    qint64 stoppedUs = 0;

    /// Queues one item unless stopped; past the bound, stops accepting and
    /// flags the overflow for the worker to report.
    void push(RecorderItem item);
    RecorderStats snapshot() const;
};

} // namespace reloki
