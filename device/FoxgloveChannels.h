#pragma once

// What the station sends to Foxglove (docs/file-formats.md, "Foxglove
// channels"): JSON-encoded channels with JSON schemas, per board
//   /board/<id>/estimates     reloki.Estimate, as the MCAP export has them
//   /board/<id>/measurements  reloki.Measurement, likewise
//   /board/<id>/health        reloki.Health, likewise
//   /board/<id>/info          reloki.BoardInfo, likewise
//   /board/<id>/phases        reloki.PairPhases: the station's per-pair phase differences and mask
//   /board/<id>/scene         foxglove.SceneUpdate: the neighbours in the board's frame
//   /board/<id>/log           foxglove.Log: the board's log lines
// and, for every board,
//   /transforms               foxglove.FrameTransforms: each board's frame in the
//                             station frame (or its swarm pose)
// and, for the swarm,
//   /swarm/transforms         foxglove.FrameTransforms: each placed board's frame in
//                             the reference board's, one message per update
//   /swarm/poses              reloki.SwarmPose: every board's pose of an update
// A board whose id has not come yet is "/slot/<n>" until it does.
// It is fed what the pipeline's recording tap sees (each frame of a board,
// with the station's sample of an RPP report) and hands back the channels
// to advertise and the messages to send.

#include "BoardSession.h"
#include "FoxgloveSchemas.h"
#include "NeighbourSample.h"
#include "SessionReader.h"

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace reloki {

/// One channel as a Foxglove client is told of it.
struct FoxgloveChannel {
    std::string topic;
    std::string encoding = "json";
    std::string schemaName;
    std::string schemaEncoding = "jsonschema";
    std::string schema; ///< the JSON schema's text
};

/// One message on a channel.
struct FoxgloveMessage {
    std::string topic;
    std::uint64_t logTimeNs = 0; ///< the host time, nanoseconds since the Unix epoch
    std::string payload;         ///< JSON
};

/// What one frame adds: channels seen for the first time (advertise them
/// before sending the messages) and the messages, in order.
struct FoxgloveBatch {
    std::vector<FoxgloveChannel> newChannels;
    std::vector<FoxgloveMessage> messages;
};

/// The channel catalogue of one station. Not thread-safe: one thread owns
/// it and makes every call (the pipeline thread, where the recording tap
/// runs, or the thread a replay runs in); hand its batches to other threads
/// by value.
class FoxgloveChannels {
public:
    /// How many trail points a neighbour's scene entity keeps.
    static constexpr std::size_t kTrailPoints = 100;

    /// Every channel advertised so far, in the order they came (what a
    /// client that connects later is told of).
    const std::vector<FoxgloveChannel> &channels() const { return m_channels; }
    /// The channel of `topic`, or nullptr before it came.
    const FoxgloveChannel *channel(const std::string &topic) const;

    /// A frame of the board in `slot`; `sample` is the station's sample of
    /// an RPP report (nullptr for other frames, or when there is none).
    FoxgloveBatch addFrame(int slot, const BoardFrame &frame, const NeighbourSample *sample = nullptr);

    /// The scene of a station estimate (its neighbour moved; nothing without
    /// a position) and, at most once a second per board, the board's frame
    /// on /transforms. `bearingCovariance` is the estimator's (az, el) one,
    /// zero when it gives none. addFrame calls it for every RPP; the MCAP
    /// export, for every station estimate of a recording.
    FoxgloveBatch addStationEstimate(const SessionEstimate &row,
                                     const Eigen::Matrix2d &bearingCovariance = Eigen::Matrix2d::Zero());

    /// One update of the swarm's poses (every board's, in the reference
    /// board's frame, at host time `hostUs`): on /swarm/transforms one
    /// foxglove.FrameTransforms of each placed board's frame `board_<id>` in
    /// the reference board's, and on /swarm/poses a reloki.SwarmPose per
    /// board, placed or not.
    FoxgloveBatch addSwarmPoses(qint64 hostUs, const std::vector<SwarmPose> &poses);

    /// Where a board's frame is from now on (a swarm pose: its parent the
    /// reference board's frame); until then it is the station frame.
    void setBoardFrame(int boardId, const foxglove::FrameTransform &transform);

private:
    struct Board {
        std::optional<int> boardId;
    };
    std::string topicOf(int slot, std::optional<int> boardId, const char *suffix) const;
    void send(FoxgloveBatch &batch, const std::string &topic, std::string_view schemaName, std::string_view schema,
              std::uint64_t logTimeNs, std::string payload);
    void sendTransforms(FoxgloveBatch &batch, int boardId, qint64 hostUs);

    std::vector<FoxgloveChannel> m_channels;
    std::map<std::string, std::size_t> m_channelByTopic;
    std::map<int, Board> m_boards;
    std::map<int, foxglove::NeighbourTrails> m_trailsByBoard;
    std::map<int, foxglove::FrameTransform> m_frameByBoard;
    std::map<int, qint64> m_lastTransformsUsByBoard;
};

} // namespace reloki
