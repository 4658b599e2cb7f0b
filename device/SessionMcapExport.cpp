#include "SessionMcapExport.h"

#include "BoardInfo.h"
#include "FoxgloveChannels.h"
#include "FrameDecoder.h"
#include "McapWriter.h"
#include "Messages.h"
#include "StationTopics.h"

#include <cstdio>
#include <limits>
#include <optional>
#include <utility>

namespace reloki {

namespace {

/// The recording's own topics, each schema written once up front in this
/// order (schema ids 1 to 4).
constexpr StationTopic kRecordedTopics[] = {StationTopic::Estimates, StationTopic::Measurements, StationTopic::Health,
                                            StationTopic::Info};

/// The channels of one export, made as boards appear.
class ChannelSet {
public:
    explicit ChannelSet(mcap::McapWriter &writer) : m_writer(writer)
    {
        for (StationTopic topic : kRecordedTopics) {
            const StationTopicInfo &info = stationTopicInfo(topic);
            m_schemaIds.emplace(info.schemaName, m_writer.addSchema(info.schemaName, "jsonschema", info.schema));
        }
    }

    /// "/board/3/estimates"; a board whose id never came as "/slot/1/health".
    void write(StationTopic kind, const std::string &boardPart, qint64 hostUs, const std::string &payload)
    {
        const StationTopicInfo &info = stationTopicInfo(kind);
        const std::uint64_t timeNs = hostUs > 0 ? static_cast<std::uint64_t>(hostUs) * 1000u : 0u;
        write(boardPart + "/" + info.topicSuffix, info.schemaName, info.schema, timeNs, payload);
    }

    /// The Foxglove channels' messages of a batch, their schemas and
    /// channels added as they first come.
    void write(const FoxgloveBatch &batch, const FoxgloveChannels &catalogue)
    {
        for (const FoxgloveMessage &message : batch.messages) {
            const FoxgloveChannel *channel = catalogue.channel(message.topic);
            write(message.topic, channel->schemaName, channel->schema, message.logTimeNs, message.payload);
        }
    }

    McapExportCounts counts() const { return m_counts; }

private:
    void write(const std::string &topic, const std::string &schemaName, const std::string &schema, std::uint64_t timeNs,
               const std::string &payload)
    {
        auto found = m_channels.find(topic);
        if (found == m_channels.end()) {
            auto schemaId = m_schemaIds.find(schemaName);
            if (schemaId == m_schemaIds.end())
                schemaId = m_schemaIds.emplace(schemaName, m_writer.addSchema(schemaName, "jsonschema", schema)).first;
            const std::uint16_t id = m_writer.addChannel(schemaId->second, topic, "json");
            found = m_channels.emplace(topic, Channel{id, 0}).first;
        }
        Channel &channel = found->second;
        m_writer.writeMessage(channel.id, channel.sequence++, timeNs, timeNs, payload);
        ++m_counts.messagesByTopic[topic];
        ++m_counts.messages;
    }

    struct Channel {
        std::uint16_t id = 0;
        std::uint32_t sequence = 0;
    };
    mcap::McapWriter &m_writer;
    std::map<std::string, std::uint16_t> m_schemaIds;
    std::map<std::string, Channel> m_channels;
    McapExportCounts m_counts;
};

std::string boardTopic(int boardId) { return boardTopicPrefix(boardId, 0); }

} // namespace

Result<McapExportCounts> exportSessionToMcap(SessionReader &reader, const std::string &outputPath,
                                             const OutputRules &rules)
{
    Result<std::vector<SessionBoard>> boards = reader.boards();
    if (!boards)
        return Error{boards.error()};
    std::map<int, int> boardIdBySlot;
    for (const SessionBoard &board : *boards) {
        if (board.boardId)
            boardIdBySlot[board.slot] = *board.boardId;
    }
    const auto boardOfSlot = [&](int slot) -> std::optional<int> {
        const auto found = boardIdBySlot.find(slot);
        return found == boardIdBySlot.end() ? std::nullopt : std::optional(found->second);
    };
    const auto topicOfSlot = [&](int slot, std::optional<int> boardId) {
        if (!boardId)
            boardId = boardOfSlot(slot);
        return boardTopicPrefix(boardId, slot);
    };

    // An OutputFile: a failed export leaves no half file under the name asked for.
    mcap::McapWriter::Options options;
    options.library = "reloki";
    Result<std::unique_ptr<mcap::McapWriter>> created = mcap::McapWriter::create(outputPath, options, rules);
    if (!created)
        return Error{created.error()};
    mcap::McapWriter &writer = *created.value();
    const auto fail = [&](std::string message) -> Result<McapExportCounts> {
        created.value().reset();
        return Error{std::move(message)};
    };

    ChannelSet channels(writer);
    // Each topic in time order; topics one after the other, so their chunks
    // overlap in time, which indexed readers merge by log time.
    if (std::optional<Error> error = reader.forEachEstimate([&](const SessionEstimate &row) {
            channels.write(StationTopic::Estimates, boardTopic(row.boardId), row.hostUs, estimateMessageJson(row));
            return true;
        }))
        return fail(error->message);
    // The swarm's poses, one update per host time (a few rows a second:
    // held whole), merged in time order with the scene below, so that each
    // board's frame on /transforms is where the swarm had placed it by then
    // (one parent per frame at every time).
    std::vector<std::pair<qint64, std::vector<SwarmPose>>> swarmUpdates;
    if (std::optional<Error> error = reader.forEachSwarmPose([&](const SessionSwarmPose &row) {
            if (swarmUpdates.empty() || swarmUpdates.back().first != row.hostUs)
                swarmUpdates.emplace_back(row.hostUs, std::vector<SwarmPose>{});
            swarmUpdates.back().second.push_back(row.pose);
            return true;
        }))
        return fail(error->message);
    FoxgloveChannels foxglove;
    std::size_t nextSwarmUpdate = 0;
    const auto writeSwarmUntil = [&](qint64 hostUs) {
        for (; nextSwarmUpdate < swarmUpdates.size() && swarmUpdates[nextSwarmUpdate].first <= hostUs;
             ++nextSwarmUpdate) {
            const auto &[updateUs, poses] = swarmUpdates[nextSwarmUpdate];
            channels.write(foxglove.addSwarmPoses(updateUs, poses), foxglove);
        }
    };
    // The neighbours in Foxglove's 3D panel, from the station's estimates,
    // and the swarm's transforms and rows.
    if (std::optional<Error> error = reader.forEachEstimate([&](const SessionEstimate &row) {
            writeSwarmUntil(row.hostUs);
            if (row.source == "station")
                channels.write(foxglove.addStationEstimate(row), foxglove);
            return true;
        }))
        return fail(error->message);
    writeSwarmUntil(std::numeric_limits<qint64>::max());
    if (std::optional<Error> error = reader.forEachMeasurement([&](const SessionMeasurement &row) {
            channels.write(StationTopic::Measurements, topicOfSlot(row.slot, row.boardId), row.hostUs,
                           measurementMessageJson(row));
            return true;
        }))
        return fail(error->message);

    Result<std::vector<SessionFrame>> frames =
        reader.framesOfTypes({static_cast<std::uint8_t>(proto::MessageType::Health),
                              static_cast<std::uint8_t>(proto::MessageType::BoardInfo)});
    if (!frames)
        return fail(frames.error());
    proto::FrameDecoder decoder;
    for (const SessionFrame &frame : *frames) {
        // A frame the decoder refuses (damaged in the file) is left out.
        decoder.resetStream();
        std::optional<proto::Message> message;
        decoder.feed(std::span(reinterpret_cast<const std::uint8_t *>(frame.bytes.constData()),
                               static_cast<std::size_t>(frame.bytes.size())),
                     [&](proto::DecodedFrame &&decoded) { message = std::move(decoded.message); });
        if (!message)
            continue;
        if (const auto *health = std::get_if<proto::Health>(&*message)) {
            const std::optional<int> boardId = boardOfSlot(frame.slot);
            channels.write(StationTopic::Health, topicOfSlot(frame.slot, boardId), frame.hostUs,
                           healthMessageJson(frame.hostUs, frame.deviceUs, boardId, *health));
        } else if (const auto *info = std::get_if<proto::BoardInfo>(&*message)) {
            channels.write(StationTopic::Info, boardTopic(info->boardId), frame.hostUs,
                           boardInfoMessageJson(*info, frame.hostUs, frame.deviceUs));
        }
    }

    if (std::optional<Error> error = writer.close())
        return fail(error->message);
    McapExportCounts counts = channels.counts();
    counts.bytes = writer.fileOffset();
    return counts;
}

} // namespace reloki
