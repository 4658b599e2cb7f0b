#pragma once

#include "BoardSession.h"
#include "FrameDecoder.h"
#include "Messages.h"
#include "NeighbourSample.h"
#include "SwarmPose.h"

#include <QString>

#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

namespace reloki {

/// A log line from a board or from the station itself.
struct StationLogEntry {
    qint64 hostTimeUs = 0;
    int slot = -1; ///< -1: the station
    proto::Severity severity = proto::Severity::Info;
    QString text;
};

/// What the views show about one connected board.
struct BoardView {
    int slot = 0;
    QString link;
    BoardState state = BoardState::Connecting;
    std::optional<proto::BoardInfo> info;
    std::optional<proto::Health> health;
    proto::LinkCounters counters;
    int reconnects = 0;
    QString lastError;
    /// The host time of the board's last valid frame (0: none yet).
    qint64 lastFrameHostUs = 0;
    /// This connection found a board that has a slot already (back under
    /// another port name) and handed it to that slot: -1 when not.
    int handedToSlot = -1;
    /// The PDoA threshold the station's recomputation uses for this board
    /// (the board's pdoa.threshold_deg once it has reported it).
    double thresholdDeg = 165.0;
};

/// A neighbour as seen by one board: the latest sample, its rate and its
/// trail.
struct NeighbourView {
    int slot = 0;
    std::uint16_t neighbourId = 0;
    NeighbourSample latest;
    double rateHz = 0.0; ///< over the last few seconds
    qint64 lastSeenHostUs = 0;
    std::uint64_t totalSamples = 0;
    struct TrailPoint {
        qint64 hostTimeUs;
        Eigen::Vector3d position;
        /// The filtered track's position then (NaN before the track starts).
        Eigen::Vector3d filtered;
    };
    std::vector<TrailPoint> trail; ///< samples with a bearing, oldest first
};

/// One message type on one board, for the message inspector.
struct MessageTypeStats {
    int slot = 0;
    std::uint8_t type = 0;
    std::uint64_t count = 0;
    qint64 firstHostUs = 0;
    qint64 lastHostUs = 0;
    std::uint16_t lastSeq = 0;
    qint64 describedHostUs = 0; ///< when lastValue and lastHex were made
    QString lastValue;          ///< the last decoded message, as text
    QString lastHex;            ///< the last frame's bytes, as sent (re-encoded from the decoded message)
};

/// A board's path in the swarm frame.
struct SwarmTrail {
    std::uint16_t boardId = 0;
    /// Oldest first, in the reference board's frame, bounded like the
    /// neighbours' trails (by age and by spacing).
    std::vector<Eigen::Vector3d> positionsM;
};

/// The swarm frame as the views show it: every board's pose in the frame
/// of a reference board.
struct SwarmView {
    std::uint16_t referenceBoardId = 0;
    bool upright = false;
    double updatedHostS = 0.0; ///< host time of the newest update (0: none yet)
    /// The newest update: one per board known (ok, underdetermined or
    /// unplaced), the reference board included.
    std::vector<SwarmPose> poses;
    /// One per board that had a position (ok or underdetermined) within the trail's span.
    std::vector<SwarmTrail> trails;
};

struct StationSnapshot {
    qint64 takenHostUs = 0;
    std::uint64_t version = 0; ///< grows with every change
    /// How often the history was cut back (a replay went back in time), and
    /// the host time it was last cut back to: a view that keeps its own
    /// history drops what it holds from then on.
    std::uint64_t rewinds = 0;
    qint64 rewoundToUs = 0;
    std::vector<BoardView> boards;
    std::vector<NeighbourView> neighbours;
    std::vector<StationLogEntry> logs; ///< the most recent, oldest first
    std::vector<MessageTypeStats> messages;
    /// Set while the swarm frame is on.
    std::optional<SwarmView> swarm;

    /// The board in `slot`, or nullptr.
    const BoardView *board(int slot) const
    {
        for (const BoardView &view : boards)
            if (view.slot == slot)
                return &view;
        return nullptr;
    }
};

/// The one owner of live station data: the pipeline writes, the views read
/// snapshots. Thread-safe; every buffer is bounded (by age and by count).
class StationState {
public:
    struct Limits {
        qint64 retentionUs = 120'000'000; ///< samples kept per neighbour, by age
        std::size_t maxSamplesPerNeighbour = 20'000;
        std::size_t maxLogs = 2000;
        qint64 rateWindowUs = 5'000'000;
        /// A trail keeps at most one sample per span of this length (the
        /// newest of each). One radio channel carries at most 20 RPP/s in
        /// all, so a real board's trail keeps every sample; a faster stream
        /// (a replay, a stress load) is thinned to what the eye can follow,
        /// which 60 s trails of 16 neighbours at 50 RPP/s need.
        qint64 trailSpacingUs = 50'000;
    };

    StationState();
    explicit StationState(Limits limits);

    void updateBoard(const BoardView &board);
    void addSample(const NeighbourSample &sample);
    void addLog(const StationLogEntry &entry);
    /// Counts a frame for the message inspector; its text and hex are
    /// refreshed at most five times a second per type.
    void countMessage(int slot, qint64 hostTimeUs, const proto::DecodedFrame &frame);
    /// A board rebooted: its neighbours' history ends (no stale state across
    /// the reboot).
    void startNewSegment(int slot);
    /// A replay went back to `hostUs`: every sample from then on is dropped,
    /// so the history again ends where the replay is.
    void rewind(qint64 hostUs);
    /// The swarm frame on, in the frame of `referenceBoardId` (with every
    /// board upright or not), or off (nullopt). Either way the poses and
    /// trails so far are dropped.
    void setSwarm(std::optional<std::uint16_t> referenceBoardId, bool upright = false);
    /// One update's poses (SwarmFeed); ignored while the swarm frame is off
    /// and when empty.
    void addSwarmUpdate(const std::vector<SwarmPose> &poses);
    const Limits &limits() const { return m_limits; }

    /// Trails hold samples newer than `trailUs` before `nowUs`.
    StationSnapshot snapshot(qint64 nowUs, qint64 trailUs) const;
    /// Samples of one neighbour newer than `sinceHostUs` (charts, tables).
    std::vector<NeighbourSample> samples(int slot, std::uint16_t neighbourId, qint64 sinceHostUs) const;

private:
    struct Track {
        std::deque<NeighbourSample> samples;
        /// The trail as snapshots show it, kept as samples come: the newest
        /// sample with a bearing of each trail span, in a few tens of bytes
        /// each, so a snapshot copies it instead of walking the samples.
        std::deque<NeighbourView::TrailPoint> trail;
        std::uint64_t total = 0;
    };
    void addTrailPoint(Track &track, const NeighbourSample &sample) const;
    void trim(Track &track, qint64 nowUs);
    struct SwarmTrailPoint {
        qint64 hostTimeUs;
        Eigen::Vector3d positionM;
    };
    struct SwarmFrame {
        SwarmView latest; ///< its trails empty: they are built per snapshot
        std::map<std::uint16_t, std::deque<SwarmTrailPoint>> trails;
    };
    void addSwarmTrailPoints(SwarmFrame &frame, const std::vector<SwarmPose> &poses);
    SwarmView swarmView(const SwarmFrame &frame, qint64 nowUs, qint64 trailUs) const;

    Limits m_limits;
    mutable std::mutex m_mutex;
    std::map<int, BoardView> m_boards;
    std::map<std::pair<int, std::uint16_t>, Track> m_tracks;
    std::deque<StationLogEntry> m_logs;
    std::map<std::pair<int, std::uint8_t>, MessageTypeStats> m_messages;
    std::uint64_t m_version = 0;
    std::uint64_t m_rewinds = 0;
    qint64 m_rewoundToUs = 0;
    std::optional<SwarmFrame> m_swarm;
};

} // namespace reloki
