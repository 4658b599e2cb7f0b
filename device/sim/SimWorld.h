#pragma once

#include "Rng.h"
#include "RppTiming.h"
#include "ScenarioConfig.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

namespace reloki::sim {

/// Where a board is and how it is turned: yaw about z, then pitch about
/// the turned y, then roll about the turned x (the board frame is x
/// forward, y left, z up, and the world frame the same at zero angles).
struct Pose {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    double yawRad = 0.0;
    double pitchRad = 0.0;
    double rollRad = 0.0;

    /// Board frame to world: Rz(yaw) Ry(pitch) Rx(roll).
    Eigen::Matrix3d rotation() const;
    Eigen::Quaterniond orientation() const;
    /// A world-frame vector in the board's frame (the transposed rotation);
    /// a board turned about z alone takes the same arithmetic it always
    /// did, so its readings stay what they were.
    Eigen::Vector3d toBoardFrame(const Eigen::Vector3d &world) const;
};

/// Board B as board A sees it: B's origin in A's board frame, and the
/// rotation from B's board frame to A's.
struct RelativePose {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/// The sweep rig's pose for a cell: at the origin, panned (yaw) and tilted
/// (pitch) so that a source on its world x axis sits at (pan, tilt) in the
/// board's frame.
Pose sweepRigPose(const SweepCell &cell);

/// Application data an agent sends inside an RPP's data packets.
struct AppPayload {
    std::uint16_t messageId = 0;
    std::vector<std::uint8_t> data;
};

/// One relative position ping on the air: who sent it, when, how long
/// each phase took, what data it carried and, in a sweep, which cell the
/// rig was in.
struct RppEvent {
    std::uint64_t startUs = 0; ///< simulation time the message init went out
    std::uint64_t endUs = 0;   ///< simulation time the bearing phase ended
    std::uint16_t senderId = 0;
    std::uint16_t rppSeq = 0; ///< the sender's RPP counter
    int dataPackets = 1;
    RppDurations durations;
    std::optional<AppPayload> app;
    std::optional<SweepCell> cell;
};

/// The sender as a receiver sees it: unit direction in the receiver's
/// board frame and the distance between the two board origins.
struct RelativeGeometry {
    Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
    double rangeM = 1.0;
};

/// The simulated world of one scenario: the boards' trajectories and the
/// shared air, where CSMA with random backoff lets one RPP at a time
/// through (in bench-load every agent sends on its own clock instead, and
/// RPPs overlap). Deterministic: the same config and seed (and the same
/// calls) give the same events. Events are generated lazily, one ahead.
class SimWorld {
public:
    explicit SimWorld(const ScenarioConfig &config);

    const ScenarioConfig &config() const { return m_config; }

    /// Applies to RPPs not yet on the air.
    void setSwarmSettings(const SwarmSettings &settings);
    const SwarmSettings &swarmSettings() const { return m_settings; }
    /// A silent board initiates no RPPs (it is off or booting).
    void setSilent(std::uint16_t boardId, bool silent);

    /// The next RPP that ends at or before `untilUs`, or nullptr.
    const RppEvent *peek(std::uint64_t untilUs);
    /// Consumes the event peek() returned.
    void pop();

    /// Where `boardId` is and how it is turned at `timeUs` (world frame).
    /// The sweep's boards are where the rig's current cell puts them.
    Pose poseAt(std::uint16_t boardId, std::uint64_t timeUs) const;
    /// Every board's pose at `timeUs`, by board id: the ground truth a
    /// swarm's estimated poses are compared with.
    std::map<std::uint16_t, Pose> posesAt(std::uint64_t timeUs) const;
    /// `boardId`'s pose in `referenceId`'s board frame at `timeUs`.
    RelativePose poseInFrameOf(std::uint16_t referenceId, std::uint16_t boardId, std::uint64_t timeUs) const;
    RelativeGeometry relative(std::uint16_t receiverId, const RppEvent &event) const;
    /// Where `senderId` is from `receiverId` at `timeUs` (receiver's board
    /// frame), off the sweep rig: the truth a receiver's estimates are
    /// compared with.
    RelativeGeometry relativeAt(std::uint16_t receiverId, std::uint16_t senderId, std::uint64_t timeUs) const;

    /// Times `boardId` found the air busy and deferred its RPP.
    std::uint64_t csmaBackoffs(std::uint16_t boardId) const;
    /// The rig's receiver reported a reading of the current cell: the rig
    /// moves on once the cell has its readings (or after four times as
    /// many attempts, so that an out-of-range cell cannot hold it forever).
    /// A reading of another cell than the rig's (one under way when the
    /// rig restarted) does not count.
    void noteSweepReading(std::uint32_t cellIndex);
    /// True once a sweep's last cell is done.
    bool sweepFinished() const;
    /// The rig goes back to the sweep's first cell (its board rebooted: a
    /// rig that homes at power-on, so a sweep can be run again).
    void restartSweep();

private:
    void scheduleNext(std::uint64_t untilUs);
    void scheduleBenchLoad();
    /// The RPP `sender` starts at `startUs`: its sequence, data and phases.
    RppEvent startRpp(std::uint16_t sender, std::uint64_t startUs);
    std::optional<AppPayload> takeAppPayload(std::uint16_t sender, std::uint64_t startUs);

    ScenarioConfig m_config;
    SwarmSettings m_settings;
    Rng m_rng;
    std::optional<RppEvent> m_next;
    std::uint64_t m_airFreeUs = 0;
    std::vector<std::uint16_t> m_rppSeq;
    std::vector<bool> m_silent;
    std::vector<std::uint64_t> m_backoffs;
    std::vector<std::uint64_t> m_nextAppUs;
    std::vector<std::uint16_t> m_appCount;
    // bench-load: each agent's next start and the RPP it has under way.
    std::vector<std::uint64_t> m_benchNextStartUs;
    std::vector<std::optional<RppEvent>> m_benchPending;
    std::size_t m_cellCount = 0;
    std::size_t m_cell = 0;
    int m_attemptsInCell = 0;
    int m_readingsInCell = 0;
};

} // namespace reloki::sim
