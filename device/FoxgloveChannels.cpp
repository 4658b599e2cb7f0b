#include "FoxgloveChannels.h"

#include "BoardInfo.h"
#include "Direction.h"
#include "NeighbourTracker.h"
#include "StationTopics.h"

#include <utility>

namespace reloki {

namespace {

/// A board's frame is sent again after this long, so a client that
/// joins, or a player that seeks, finds it soon.
constexpr qint64 kTransformsEveryUs = 1'000'000;

std::uint64_t nanoseconds(qint64 hostUs) { return hostUs > 0 ? static_cast<std::uint64_t>(hostUs) * 1000u : 0u; }

foxglove::LogLevel logLevelOf(proto::Severity severity)
{
    switch (severity) {
    case proto::Severity::Debug:
        return foxglove::LogLevel::Debug;
    case proto::Severity::Info:
        return foxglove::LogLevel::Info;
    case proto::Severity::Warning:
        return foxglove::LogLevel::Warning;
    case proto::Severity::Error:
        return foxglove::LogLevel::Error;
    }
    return foxglove::LogLevel::Unknown;
}

} // namespace

const FoxgloveChannel *FoxgloveChannels::channel(const std::string &topic) const
{
    const auto found = m_channelByTopic.find(topic);
    return found == m_channelByTopic.end() ? nullptr : &m_channels[found->second];
}

std::string FoxgloveChannels::topicOf(int slot, std::optional<int> boardId, const char *suffix) const
{
    if (!boardId) {
        const auto found = m_boards.find(slot);
        if (found != m_boards.end())
            boardId = found->second.boardId;
    }
    return boardTopicPrefix(boardId, slot) + "/" + suffix;
}

void FoxgloveChannels::send(FoxgloveBatch &batch, const std::string &topic, std::string_view schemaName,
                            std::string_view schema, std::uint64_t logTimeNs, std::string payload)
{
    if (m_channelByTopic.find(topic) == m_channelByTopic.end()) {
        FoxgloveChannel channel;
        channel.topic = topic;
        channel.schemaName = schemaName;
        channel.schema = schema;
        m_channelByTopic.emplace(topic, m_channels.size());
        m_channels.push_back(channel);
        batch.newChannels.push_back(std::move(channel));
    }
    batch.messages.push_back(FoxgloveMessage{topic, logTimeNs, std::move(payload)});
}

FoxgloveBatch FoxgloveChannels::addFrame(int slot, const BoardFrame &frame, const NeighbourSample *sample)
{
    FoxgloveBatch batch;
    Board &board = m_boards[slot];
    const std::uint64_t timeNs = nanoseconds(frame.hostTimeUs);
    const auto deviceUs = static_cast<qint64>(frame.frame.deviceTimeUs);
    const auto sendStation = [&](StationTopic kind, std::string payload) {
        const StationTopicInfo &info = stationTopicInfo(kind);
        send(batch, topicOf(slot, board.boardId, info.topicSuffix), info.schemaName, info.schema, timeNs,
             std::move(payload));
    };
    if (const auto *info = std::get_if<proto::BoardInfo>(&frame.frame.message)) {
        board.boardId = info->boardId;
        sendStation(StationTopic::Info, boardInfoMessageJson(*info, frame.hostTimeUs, deviceUs));
        sendTransforms(batch, info->boardId, frame.hostTimeUs);
    } else if (const auto *health = std::get_if<proto::Health>(&frame.frame.message)) {
        sendStation(StationTopic::Health, healthMessageJson(frame.hostTimeUs, deviceUs, board.boardId, *health));
    } else if (const auto *line = std::get_if<proto::LogLine>(&frame.frame.message)) {
        const std::string name =
            board.boardId ? "board " + std::to_string(*board.boardId) : "slot " + std::to_string(slot);
        send(batch, topicOf(slot, board.boardId, "log"), foxglove::kLog, foxglove::schemaText(foxglove::kLog), timeNs,
             foxglove::logJson(timeNs, logLevelOf(line->severity), line->text, name));
    } else if (const auto *rpp = std::get_if<proto::RppReport>(&frame.frame.message)) {
        if (!board.boardId && sample && sample->boardId != 0)
            board.boardId = sample->boardId;
        SessionMeasurement measurement = measurementOf(slot, frame, *rpp, sample);
        if (board.boardId)
            measurement.boardId = board.boardId;
        sendStation(StationTopic::Measurements, measurementMessageJson(measurement));
        if (sample) {
            // The recording's order: the board's estimate, then the station's.
            const int boardId = board.boardId.value_or(0);
            const SessionEstimate station = stationEstimateOf(*sample, boardId);
            sendStation(StationTopic::Estimates, estimateMessageJson(boardEstimateOf(*sample, boardId)));
            sendStation(StationTopic::Estimates, estimateMessageJson(station));
            sendStation(StationTopic::PairPhases, pairPhasesMessageJson(*sample));
            if (board.boardId) {
                FoxgloveBatch scene = addStationEstimate(station, sample->station.covariance);
                for (FoxgloveChannel &channel : scene.newChannels)
                    batch.newChannels.push_back(std::move(channel));
                for (FoxgloveMessage &message : scene.messages)
                    batch.messages.push_back(std::move(message));
            }
        }
    }
    return batch;
}

FoxgloveBatch FoxgloveChannels::addStationEstimate(const SessionEstimate &row, const Eigen::Matrix2d &bearingCovariance)
{
    FoxgloveBatch batch;
    if (!row.xM || !row.yM || !row.zM || !row.rangeM)
        return batch;
    sendTransforms(batch, row.boardId, row.hostUs);
    foxglove::SceneNeighbour neighbour;
    neighbour.neighbourId = row.neighbourId;
    neighbour.position = Eigen::Vector3d(*row.xM, *row.yM, *row.zM);
    const Eigen::Vector3d direction =
        neighbour.position.norm() > 0.0 ? Eigen::Vector3d(neighbour.position.normalized()) : Eigen::Vector3d::UnitX();
    neighbour.covariance = positionCovariance(*row.rangeM, kDefaultRangeSigmaM, direction, bearingCovariance);
    auto trails = m_trailsByBoard.try_emplace(row.boardId, kTrailPoints).first;
    neighbour.trail = trails->second.add(row.neighbourId, neighbour.position);
    const std::uint64_t timeNs = nanoseconds(row.hostUs);
    send(batch, "/board/" + std::to_string(row.boardId) + "/scene", foxglove::kSceneUpdate,
         foxglove::schemaText(foxglove::kSceneUpdate), timeNs,
         foxglove::sceneUpdateJson(timeNs, foxglove::boardFrameId(row.boardId), {neighbour}));
    return batch;
}

FoxgloveBatch FoxgloveChannels::addSwarmPoses(qint64 hostUs, const std::vector<SwarmPose> &poses)
{
    FoxgloveBatch batch;
    const std::uint64_t timeNs = nanoseconds(hostUs);
    std::vector<foxglove::FrameTransform> transforms;
    for (const SwarmPose &pose : poses) {
        // One parent per frame: a board's frame on /transforms is where the
        // swarm put it last (a board not placed in this update keeps it),
        // and the reference board stays in the station frame. A frame still
        // under an earlier reference board goes back there too, so that no
        // two frames are each other's parent.
        const std::string reference = foxglove::boardFrameId(pose.referenceBoardId);
        const auto earlier = m_frameByBoard.find(pose.boardId);
        if (earlier != m_frameByBoard.end() &&
            (pose.boardId == pose.referenceBoardId || earlier->second.parentFrameId != reference)) {
            m_frameByBoard.erase(earlier);
            m_lastTransformsUsByBoard.erase(pose.boardId);
        }
        if (pose.status != SwarmStatus::Ok || pose.boardId == pose.referenceBoardId)
            continue;
        foxglove::FrameTransform transform;
        transform.parentFrameId = reference;
        transform.childFrameId = foxglove::boardFrameId(pose.boardId);
        transform.translation = pose.positionM;
        transform.rotation = pose.orientation;
        // Sent on /transforms at once when it comes under the reference
        // board's frame, then at the board's usual rate.
        if (m_frameByBoard.contains(pose.boardId))
            m_frameByBoard[pose.boardId] = transform;
        else
            setBoardFrame(pose.boardId, transform);
        transforms.push_back(std::move(transform));
    }
    if (!transforms.empty())
        send(batch, "/swarm/transforms", foxglove::kFrameTransforms, foxglove::schemaText(foxglove::kFrameTransforms),
             timeNs, foxglove::frameTransformsJson(timeNs, transforms));
    const StationTopicInfo &info = stationTopicInfo(StationTopic::SwarmPoses);
    for (const SwarmPose &pose : poses)
        send(batch, std::string("/swarm/") + info.topicSuffix, info.schemaName, info.schema, timeNs,
             swarmPoseMessageJson(pose));
    return batch;
}

void FoxgloveChannels::setBoardFrame(int boardId, const foxglove::FrameTransform &transform)
{
    m_frameByBoard[boardId] = transform;
    m_lastTransformsUsByBoard.erase(boardId); // sent with the board's next message
}

void FoxgloveChannels::sendTransforms(FoxgloveBatch &batch, int boardId, qint64 hostUs)
{
    const auto last = m_lastTransformsUsByBoard.find(boardId);
    if (last != m_lastTransformsUsByBoard.end() && hostUs >= last->second && hostUs - last->second < kTransformsEveryUs)
        return;
    m_lastTransformsUsByBoard[boardId] = hostUs;
    foxglove::FrameTransform transform;
    const auto placed = m_frameByBoard.find(boardId);
    if (placed != m_frameByBoard.end()) {
        transform = placed->second;
    } else {
        transform.parentFrameId = foxglove::kStationFrameId;
        transform.childFrameId = foxglove::boardFrameId(boardId);
    }
    const std::uint64_t timeNs = nanoseconds(hostUs);
    send(batch, "/transforms", foxglove::kFrameTransforms, foxglove::schemaText(foxglove::kFrameTransforms), timeNs,
         foxglove::frameTransformsJson(timeNs, {transform}));
}

} // namespace reloki
