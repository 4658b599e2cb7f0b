// The channel catalogue: which channels a board's frames open, the
// messages on them (the MCAP export's own builders for the station's
// topics), the board's frame at most once a second, and that the shipped
// Foxglove layout and docs/file-formats.md name only channels it advertises.
#include "FoxgloveChannels.h"

#include "StationTopics.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <string>

using namespace reloki;

namespace {

constexpr qint64 kStartUs = 1'700'000'000'000'000;

BoardFrame frameOf(qint64 hostUs, proto::Message message)
{
    BoardFrame frame;
    frame.hostTimeUs = hostUs;
    frame.frame.deviceTimeUs = static_cast<std::uint64_t>(hostUs - kStartUs + 5000);
    frame.frame.message = std::move(message);
    return frame;
}

proto::BoardInfo boardOne()
{
    proto::BoardInfo info;
    info.boardId = 1;
    info.usbSerial = "RLK-0001";
    info.firmwareVersion = {1, 2, 3};
    return info;
}

proto::RppReport rppFrom(std::uint16_t neighbourId)
{
    proto::RppReport rpp;
    rpp.sourceId = neighbourId;
    rpp.twrOk = true;
    rpp.rangeM = 2.0f;
    for (proto::AntennaSample &antenna : rpp.antennas) {
        antenna.i = 120;
        antenna.q = -40;
        antenna.firstPathIndex = 745 << 6;
    }
    return rpp;
}

NeighbourSample sampleFrom(std::uint16_t neighbourId, qint64 hostUs)
{
    NeighbourSample sample;
    sample.hostTimeUs = hostUs;
    sample.deviceTimeUs = static_cast<std::uint64_t>(hostUs - kStartUs + 5000);
    sample.boardId = 1;
    sample.neighbourId = neighbourId;
    sample.twrOk = true;
    sample.rangeM = 2.0;
    sample.station.status = BearingStatus::Ok;
    sample.station.mask = 0b111000;
    sample.station.direction = Eigen::Vector3d(0.6, 0.8, 0.0);
    sample.station.azEl = {0.927295218, 0.0};
    sample.station.rows[0].phaseDifferenceRad = 0.5;
    sample.station.rows[1].state = RowState::MaskedThreshold;
    sample.position = sample.rangeM * sample.station.direction;
    return sample;
}

std::set<std::string> topicsOf(const std::vector<FoxgloveChannel> &channels)
{
    std::set<std::string> topics;
    for (const FoxgloveChannel &channel : channels)
        topics.insert(channel.topic);
    return topics;
}

/// A catalogue that has seen board 1 identify itself, report health, log a
/// line and hear neighbour 2.
FoxgloveChannels boardOneCatalogue()
{
    FoxgloveChannels catalogue;
    catalogue.addFrame(0, frameOf(kStartUs, boardOne()));
    catalogue.addFrame(0, frameOf(kStartUs + 1000, proto::Health{}));
    catalogue.addFrame(0, frameOf(kStartUs + 2000, proto::LogLine{proto::Severity::Warning, "queue full"}));
    const NeighbourSample sample = sampleFrom(2, kStartUs + 3000);
    catalogue.addFrame(0, frameOf(kStartUs + 3000, rppFrom(2)), &sample);
    return catalogue;
}

QJsonObject parse(const std::string &payload)
{
    return QJsonDocument::fromJson(QByteArray::fromStdString(payload)).object();
}

} // namespace

TEST(FoxgloveChannels, ABoardsFramesOpenItsChannelsWithTheirSchemas)
{
    const FoxgloveChannels catalogue = boardOneCatalogue();
    const std::map<std::string, std::string> expected{
        {"/board/1/info", "reloki.BoardInfo"},      {"/board/1/health", "reloki.Health"},
        {"/board/1/log", "foxglove.Log"},           {"/board/1/measurements", "reloki.Measurement"},
        {"/board/1/estimates", "reloki.Estimate"},  {"/board/1/phases", "reloki.PairPhases"},
        {"/board/1/scene", "foxglove.SceneUpdate"}, {"/transforms", "foxglove.FrameTransforms"},
    };
    ASSERT_EQ(catalogue.channels().size(), expected.size());
    for (const FoxgloveChannel &channel : catalogue.channels()) {
        ASSERT_EQ(expected.count(channel.topic), 1u) << channel.topic;
        EXPECT_EQ(channel.schemaName, expected.at(channel.topic)) << channel.topic;
        EXPECT_EQ(channel.encoding, "json");
        EXPECT_EQ(channel.schemaEncoding, "jsonschema");
        const QJsonDocument schema = QJsonDocument::fromJson(QByteArray::fromStdString(channel.schema));
        EXPECT_EQ(schema.object().value(QStringLiteral("title")).toString().toStdString(), channel.schemaName)
            << channel.topic;
    }
}

TEST(FoxgloveChannels, AChannelIsNewOnlyWithItsFirstMessage)
{
    FoxgloveChannels catalogue = boardOneCatalogue();
    const FoxgloveBatch again = catalogue.addFrame(0, frameOf(kStartUs + 9000, proto::Health{}));
    EXPECT_TRUE(again.newChannels.empty());
    ASSERT_EQ(again.messages.size(), 1u);
    EXPECT_EQ(again.messages[0].topic, "/board/1/health");
    EXPECT_EQ(again.messages[0].logTimeNs, static_cast<std::uint64_t>(kStartUs + 9000) * 1000u);
    ASSERT_NE(catalogue.channel("/board/1/health"), nullptr);
    EXPECT_EQ(catalogue.channel("/board/9/health"), nullptr);
}

TEST(FoxgloveChannels, AnRppSendsWhatTheRecordingHoldsAndTheScene)
{
    FoxgloveChannels catalogue = boardOneCatalogue();
    const NeighbourSample sample = sampleFrom(3, kStartUs + 4000);
    const BoardFrame frame = frameOf(kStartUs + 4000, rppFrom(3));
    const FoxgloveBatch batch = catalogue.addFrame(0, frame, &sample);
    std::vector<std::string> topics;
    for (const FoxgloveMessage &message : batch.messages)
        topics.push_back(message.topic);
    EXPECT_EQ(topics, (std::vector<std::string>{"/board/1/measurements", "/board/1/estimates", "/board/1/estimates",
                                                "/board/1/phases", "/board/1/scene"}));
    ASSERT_EQ(batch.messages.size(), 5u);
    // The MCAP export's builders, so a message reads the same live and in a file.
    SessionMeasurement measurement = measurementOf(0, frame, rppFrom(3), &sample);
    measurement.boardId = 1;
    EXPECT_EQ(batch.messages[0].payload, measurementMessageJson(measurement));
    EXPECT_EQ(batch.messages[1].payload, estimateMessageJson(boardEstimateOf(sample, 1)));
    EXPECT_EQ(batch.messages[2].payload, estimateMessageJson(stationEstimateOf(sample, 1)));

    const QJsonObject phases = parse(batch.messages[3].payload);
    EXPECT_EQ(phases.value(QStringLiteral("neighbour_id")).toInt(), 3);
    EXPECT_EQ(phases.value(QStringLiteral("mask")).toInt(), 0b111000);
    const QJsonArray pairs = phases.value(QStringLiteral("pairs")).toArray();
    ASSERT_EQ(pairs.size(), 6);
    EXPECT_EQ(pairs[0].toObject().value(QStringLiteral("pair")).toString(), QStringLiteral("(2,1)"));
    EXPECT_NEAR(pairs[0].toObject().value(QStringLiteral("phase_difference_deg")).toDouble(), 28.6479, 1e-3);
    EXPECT_EQ(pairs[1].toObject().value(QStringLiteral("state")).toString(), QStringLiteral("masked_threshold"));

    const QJsonObject entity =
        parse(batch.messages[4].payload).value(QStringLiteral("entities")).toArray().at(0).toObject();
    EXPECT_EQ(entity.value(QStringLiteral("frame_id")).toString(), QStringLiteral("board_1"));
    EXPECT_EQ(entity.value(QStringLiteral("id")).toString(), QStringLiteral("neighbour_3"));
    const QJsonObject position = entity.value(QStringLiteral("spheres"))
                                     .toArray()
                                     .at(0)
                                     .toObject()
                                     .value(QStringLiteral("pose"))
                                     .toObject()
                                     .value(QStringLiteral("position"))
                                     .toObject();
    EXPECT_NEAR(position.value(QStringLiteral("x")).toDouble(), 1.2, 1e-12);
    EXPECT_NEAR(position.value(QStringLiteral("y")).toDouble(), 1.6, 1e-12);
}

TEST(FoxgloveChannels, ABoardWithoutItsIdYetIsItsSlotAndHasNoScene)
{
    FoxgloveChannels catalogue;
    NeighbourSample sample = sampleFrom(2, kStartUs);
    sample.boardId = 0;
    const FoxgloveBatch batch = catalogue.addFrame(4, frameOf(kStartUs, rppFrom(2)), &sample);
    for (const FoxgloveMessage &message : batch.messages) {
        EXPECT_EQ(message.topic.rfind("/slot/4/", 0), 0u) << message.topic;
        EXPECT_EQ(message.topic.find("scene"), std::string::npos);
    }
    catalogue.addFrame(4, frameOf(kStartUs + 1000, boardOne()));
    const FoxgloveBatch health = catalogue.addFrame(4, frameOf(kStartUs + 2000, proto::Health{}));
    ASSERT_EQ(health.messages.size(), 1u);
    EXPECT_EQ(health.messages[0].topic, "/board/1/health");
}

TEST(FoxgloveChannels, TheBoardsFrameIsSentAtMostOnceASecondAndWhereItWasPlaced)
{
    FoxgloveChannels catalogue = boardOneCatalogue();
    const auto transformsIn = [](const FoxgloveBatch &batch) {
        int count = 0;
        for (const FoxgloveMessage &message : batch.messages)
            count += message.topic == "/transforms" ? 1 : 0;
        return count;
    };
    SessionEstimate row = stationEstimateOf(sampleFrom(2, kStartUs + 500'000), 1);
    EXPECT_EQ(transformsIn(catalogue.addStationEstimate(row)), 0);
    row.hostUs = kStartUs + 1'000'000;
    const FoxgloveBatch second = catalogue.addStationEstimate(row);
    ASSERT_EQ(transformsIn(second), 1);
    const QJsonObject transform =
        parse(second.messages[0].payload).value(QStringLiteral("transforms")).toArray().at(0).toObject();
    EXPECT_EQ(transform.value(QStringLiteral("parent_frame_id")).toString(), QStringLiteral("station"));
    EXPECT_EQ(transform.value(QStringLiteral("child_frame_id")).toString(), QStringLiteral("board_1"));

    foxglove::FrameTransform placed;
    placed.parentFrameId = foxglove::boardFrameId(2);
    placed.childFrameId = foxglove::boardFrameId(1);
    placed.translation = {3.0, 0.0, 0.0};
    catalogue.setBoardFrame(1, placed);
    row.hostUs += 1000;
    const FoxgloveBatch moved = catalogue.addStationEstimate(row);
    ASSERT_EQ(transformsIn(moved), 1);
    const QJsonObject swarm =
        parse(moved.messages[0].payload).value(QStringLiteral("transforms")).toArray().at(0).toObject();
    EXPECT_EQ(swarm.value(QStringLiteral("parent_frame_id")).toString(), QStringLiteral("board_2"));
    EXPECT_EQ(swarm.value(QStringLiteral("translation")).toObject().value(QStringLiteral("x")).toDouble(), 3.0);
}

TEST(FoxgloveChannels, ASwarmUpdateIsOneTransformsMessageOfThePlacedBoardsAndARowPerBoard)
{
    FoxgloveChannels catalogue;
    const auto poseOf = [](std::uint16_t boardId, SwarmStatus status) {
        SwarmPose pose;
        pose.hostTimeS = 1'700'000'001.0;
        pose.boardId = boardId;
        pose.referenceBoardId = 3;
        pose.positionM = Eigen::Vector3d(1.0 * boardId, 2.0, 0.0);
        pose.orientation = quaternionFromYawPitchRoll({30.0, 0.0, 0.0});
        pose.sigmaPositionM = 0.1;
        pose.status = status;
        return pose;
    };
    const FoxgloveBatch batch = catalogue.addSwarmPoses(
        kStartUs, {poseOf(3, SwarmStatus::Ok), poseOf(1, SwarmStatus::Ok), poseOf(2, SwarmStatus::Unplaced)});
    ASSERT_EQ(batch.newChannels.size(), 2u);
    EXPECT_EQ(batch.newChannels[0].topic, "/swarm/transforms");
    EXPECT_EQ(batch.newChannels[0].schemaName, "foxglove.FrameTransforms");
    EXPECT_EQ(batch.newChannels[1].topic, "/swarm/poses");
    EXPECT_EQ(batch.newChannels[1].schemaName, "reloki.SwarmPose");
    ASSERT_EQ(batch.messages.size(), 4u);
    const QJsonArray transforms = parse(batch.messages[0].payload).value(QStringLiteral("transforms")).toArray();
    ASSERT_EQ(transforms.size(), 1); // the reference board and the unplaced one are not placed in it
    const QJsonObject board1 = transforms.at(0).toObject();
    EXPECT_EQ(board1.value(QStringLiteral("parent_frame_id")).toString(), QStringLiteral("board_3"));
    EXPECT_EQ(board1.value(QStringLiteral("child_frame_id")).toString(), QStringLiteral("board_1"));
    EXPECT_EQ(board1.value(QStringLiteral("translation")).toObject().value(QStringLiteral("x")).toDouble(), 1.0);
    EXPECT_NEAR(board1.value(QStringLiteral("rotation")).toObject().value(QStringLiteral("z")).toDouble(),
                std::sin(15.0 * M_PI / 180.0), 1e-12);
    EXPECT_EQ(batch.messages[0].logTimeNs, static_cast<std::uint64_t>(kStartUs) * 1000u);
    const QJsonObject unplaced = parse(batch.messages[3].payload);
    EXPECT_EQ(unplaced.value(QStringLiteral("board_id")).toInt(), 2);
    EXPECT_EQ(unplaced.value(QStringLiteral("status")).toString(), QStringLiteral("unplaced"));
    EXPECT_TRUE(unplaced.value(QStringLiteral("x_m")).isNull());
    const QJsonObject placed = parse(batch.messages[2].payload);
    EXPECT_NEAR(placed.value(QStringLiteral("yaw_deg")).toDouble(), 30.0, 1e-9);
    EXPECT_EQ(placed.value(QStringLiteral("sigma_pos_m")).toDouble(), 0.1);

    // Nothing placed but the reference: the rows alone.
    const FoxgloveBatch alone = catalogue.addSwarmPoses(kStartUs + 1, {poseOf(3, SwarmStatus::Ok)});
    ASSERT_EQ(alone.messages.size(), 1u);
    EXPECT_EQ(alone.messages[0].topic, "/swarm/poses");
}

TEST(FoxgloveChannels, ABoardPlacedByTheSwarmHasOneParentOnBothTransformsTopics)
{
    FoxgloveChannels catalogue;
    const auto poseOf = [](std::uint16_t boardId, std::uint16_t referenceId) {
        SwarmPose pose;
        pose.boardId = boardId;
        pose.referenceBoardId = referenceId;
        pose.positionM = Eigen::Vector3d(2.0, 0.0, 0.0);
        pose.status = SwarmStatus::Ok;
        return pose;
    };
    const auto parentOn = [](const FoxgloveBatch &batch, const std::string &topic, const QString &child) {
        for (const FoxgloveMessage &message : batch.messages) {
            if (message.topic != topic)
                continue;
            for (const QJsonValue &transform : parse(message.payload).value(QStringLiteral("transforms")).toArray())
                if (transform.toObject().value(QStringLiteral("child_frame_id")).toString() == child)
                    return transform.toObject().value(QStringLiteral("parent_frame_id")).toString();
        }
        return QString();
    };
    SessionEstimate row = stationEstimateOf(sampleFrom(2, kStartUs), 1);
    EXPECT_EQ(parentOn(catalogue.addStationEstimate(row), "/transforms", QStringLiteral("board_1")),
              QStringLiteral("station"));

    // Placed in board 3's frame: /transforms says so at once, as /swarm/transforms does.
    const FoxgloveBatch update = catalogue.addSwarmPoses(kStartUs + 1000, {poseOf(3, 3), poseOf(1, 3)});
    EXPECT_EQ(parentOn(update, "/swarm/transforms", QStringLiteral("board_1")), QStringLiteral("board_3"));
    row.hostUs = kStartUs + 2000;
    EXPECT_EQ(parentOn(catalogue.addStationEstimate(row), "/transforms", QStringLiteral("board_1")),
              QStringLiteral("board_3"));
    // Later updates move it at /transforms' own rate (at most once a second).
    catalogue.addSwarmPoses(kStartUs + 3000, {poseOf(3, 3), poseOf(1, 3)});
    row.hostUs = kStartUs + 4000;
    EXPECT_EQ(parentOn(catalogue.addStationEstimate(row), "/transforms", QStringLiteral("board_1")), QString());

    // Board 1 the reference now: it goes back to the station frame, board 3 under it, no loop.
    catalogue.addSwarmPoses(kStartUs + 5000, {poseOf(1, 1), poseOf(3, 1)});
    row.hostUs = kStartUs + 6000;
    EXPECT_EQ(parentOn(catalogue.addStationEstimate(row), "/transforms", QStringLiteral("board_1")),
              QStringLiteral("station"));
}

TEST(FoxgloveChannels, TheShippedLayoutNamesOnlyAdvertisedTopicsAndTheBoardsFrame)
{
    QFile file(QStringLiteral(RELOKI_DOCS_DIR "/../resources/foxglove-layout.json"));
    ASSERT_TRUE(file.open(QIODevice::ReadOnly)) << file.fileName().toStdString();
    QJsonParseError error;
    const QJsonDocument layout = QJsonDocument::fromJson(file.readAll(), &error);
    ASSERT_EQ(error.error, QJsonParseError::NoError) << error.errorString().toStdString();
    const QJsonObject panels = layout.object().value(QStringLiteral("configById")).toObject();
    const std::set<std::string> advertised = topicsOf(boardOneCatalogue().channels());

    std::set<std::string> named;
    std::set<QString> kinds;
    for (auto panel = panels.begin(); panel != panels.end(); ++panel) {
        const QString kind = panel.key().section(QLatin1Char('!'), 0, 0);
        kinds.insert(kind);
        const QJsonObject config = panel.value().toObject();
        if (kind == QStringLiteral("3D")) {
            EXPECT_EQ(config.value(QStringLiteral("followTf")).toString().toStdString(), foxglove::boardFrameId(1));
            for (const QString &topic : config.value(QStringLiteral("topics")).toObject().keys())
                named.insert(topic.toStdString());
        } else if (kind == QStringLiteral("Plot")) {
            const QJsonArray paths = config.value(QStringLiteral("paths")).toArray();
            EXPECT_EQ(paths.size(), 6);
            for (const QJsonValue &path : paths) {
                // A message path: the topic, then a filter or a field.
                const QString value = path.toObject().value(QStringLiteral("value")).toString();
                named.insert(value.section(QRegularExpression(QStringLiteral("[{.]")), 0, 0).toStdString());
            }
        } else if (kind == QStringLiteral("RosOut")) {
            named.insert(config.value(QStringLiteral("topicToRender")).toString().toStdString());
        }
    }
    EXPECT_EQ(kinds, (std::set<QString>{QStringLiteral("3D"), QStringLiteral("Plot"), QStringLiteral("RosOut")}));
    EXPECT_EQ(named, (std::set<std::string>{"/board/1/scene", "/board/1/phases", "/board/1/log"}));
    for (const std::string &topic : named)
        EXPECT_EQ(advertised.count(topic), 1u) << topic << " is not advertised";
    // Every panel the layout's tree shows is configured.
    const QString tree = QString::fromUtf8(
        QJsonDocument(layout.object().value(QStringLiteral("layout")).toObject()).toJson(QJsonDocument::Compact));
    for (const QString &id : panels.keys())
        EXPECT_TRUE(tree.contains(id)) << id.toStdString();
}

TEST(FoxgloveChannels, FileFormatsListsEveryChannelWithItsSchema)
{
    std::ifstream file(RELOKI_DOCS_DIR "/file-formats.md");
    ASSERT_TRUE(file.good());
    std::map<std::string, std::string> documented;
    bool inSection = false;
    for (std::string line; std::getline(file, line);) {
        if (line.rfind("## ", 0) == 0)
            inSection = line == "## Foxglove channels";
        static const QRegularExpression row(QStringLiteral("^\\| `([^`]+)` \\| `([^`]+)` \\|"));
        const QRegularExpressionMatch match = row.match(QString::fromStdString(line));
        if (inSection && match.hasMatch())
            documented[match.captured(1).replace(QStringLiteral("<id>"), QStringLiteral("1")).toStdString()] =
                match.captured(2).toStdString();
    }
    std::map<std::string, std::string> advertised;
    const FoxgloveChannels catalogue = boardOneCatalogue();
    for (const FoxgloveChannel &channel : catalogue.channels())
        advertised[channel.topic] = channel.schemaName;
    EXPECT_EQ(documented, advertised);
}
