// FoxgloveServer: the Foxglove WebSocket protocol as a client sees it, on
// loopback, with Qt WebSockets clients in this process. Waits are for
// events (generous deadlines), never for durations. And the server of a
// pipeline (FoxglovePipelineServer) with its swarm updates.
#include "FoxglovePipelineServer.h"
#include "FoxgloveServer.h"
#include "Pipeline.h"
#include "StationState.h"
#include "SwarmPose.h"
#include "WaitFor.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QWebSocket>
#include <QWebSocketHandshakeOptions>
#include <QtEndian>

#include <gtest/gtest.h>

#include <memory>
#include <vector>

using namespace reloki;
using test::waitFor;

namespace {

constexpr int kWaitMs = 20000;
constexpr std::uint64_t kFenceNs = 999999;

/// A client of the server that keeps what it hears.
struct TestClient {
    explicit TestClient(quint16 port, const QStringList &subprotocols = {QStringLiteral("foxglove.websocket.v1")})
    {
        QObject::connect(&socket, &QWebSocket::textMessageReceived, [this](const QString &text) {
            texts.push_back(QJsonDocument::fromJson(text.toUtf8()).object());
        });
        QObject::connect(&socket, &QWebSocket::binaryMessageReceived,
                         [this](const QByteArray &bytes) { binaries.push_back(bytes); });
        QObject::connect(&socket, &QWebSocket::disconnected, [this] { closed = true; });
        QWebSocketHandshakeOptions options;
        options.setSubprotocols(subprotocols);
        socket.open(QUrl(QStringLiteral("ws://127.0.0.1:%1").arg(port)), options);
    }

    /// The text messages of `op` heard so far.
    std::vector<QJsonObject> withOp(const char *op) const
    {
        std::vector<QJsonObject> found;
        for (const QJsonObject &text : texts) {
            if (text.value(QStringLiteral("op")).toString() == QLatin1String(op))
                found.push_back(text);
        }
        return found;
    }
    /// Whether a status message containing `words` came.
    bool heardStatus(const char *words) const
    {
        for (const QJsonObject &status : withOp("status")) {
            if (status.value(QStringLiteral("message")).toString().contains(QLatin1String(words)))
                return true;
        }
        return false;
    }
    /// The id of the advertised channel of `topic`, or -1.
    qint64 channelId(const char *topic) const
    {
        for (const QJsonObject &advertise : withOp("advertise")) {
            for (const QJsonValue &channel : advertise.value(QStringLiteral("channels")).toArray()) {
                if (channel[QStringLiteral("topic")].toString() == QLatin1String(topic))
                    return channel[QStringLiteral("id")].toInteger();
            }
        }
        return -1;
    }
    void subscribe(qint64 subscriptionId, qint64 channel)
    {
        socket.sendTextMessage(QStringLiteral(R"({"op":"subscribe","subscriptions":[{"id":%1,"channelId":%2}]})")
                                   .arg(subscriptionId)
                                   .arg(channel));
    }

    QWebSocket socket;
    std::vector<QJsonObject> texts;
    std::vector<QByteArray> binaries;
    bool closed = false;
};

FoxgloveChannel channel(const char *topic)
{
    FoxgloveChannel made;
    made.topic = topic;
    made.schemaName = "reloki.Test";
    made.schema = R"({"type":"object"})";
    return made;
}

FoxgloveMessage message(const char *topic, std::uint64_t timeNs, std::string payload)
{
    return FoxgloveMessage{topic, timeNs, std::move(payload)};
}

class FoxgloveServerTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        ASSERT_TRUE(server.listen(QHostAddress::LocalHost, 0)) << server.errorString().toStdString();
        server.addChannel(channel("/a"));
    }
    /// A client connected, told of the channels, subscribed to /a as 7.
    std::unique_ptr<TestClient> subscribedClient()
    {
        auto client = std::make_unique<TestClient>(server.port());
        EXPECT_TRUE(waitFor([&] { return client->channelId("/a") >= 0; }, kWaitMs));
        client->subscribe(7, client->channelId("/a"));
        // The subscription has arrived once a message on it comes through.
        EXPECT_TRUE(waitFor(
            [&] {
                server.publish(message("/a", 1, "{}"));
                return !client->binaries.empty();
            },
            kWaitMs));
        // Messages arrive in order: once a fence has come, so has every
        // warm-up message before it.
        server.publish(message("/a", kFenceNs, "{}"));
        EXPECT_TRUE(waitFor(
            [&] {
                return !client->binaries.empty() &&
                       qFromLittleEndian<quint64>(client->binaries.back().constData() + 5) == kFenceNs;
            },
            kWaitMs));
        client->binaries.clear();
        return client;
    }

    FoxgloveServer server{QStringLiteral("ReLoki Station test")};
};

} // namespace

TEST_F(FoxgloveServerTest, ANewClientHearsServerInfoThenTheChannels)
{
    TestClient client(server.port());
    ASSERT_TRUE(waitFor([&] { return client.texts.size() >= 2; }, kWaitMs));
    EXPECT_EQ(client.socket.subprotocol(), QStringLiteral("foxglove.websocket.v1"));
    EXPECT_EQ(client.texts[0].value(QStringLiteral("op")).toString(), QStringLiteral("serverInfo"));
    EXPECT_EQ(client.texts[0].value(QStringLiteral("name")).toString(), QStringLiteral("ReLoki Station test"));
    EXPECT_TRUE(client.texts[0].value(QStringLiteral("capabilities")).isArray());
    const QJsonArray channels = client.texts[1].value(QStringLiteral("channels")).toArray();
    ASSERT_EQ(channels.size(), 1);
    EXPECT_EQ(channels[0][QStringLiteral("topic")].toString(), QStringLiteral("/a"));
    EXPECT_EQ(channels[0][QStringLiteral("encoding")].toString(), QStringLiteral("json"));
    EXPECT_EQ(channels[0][QStringLiteral("schemaEncoding")].toString(), QStringLiteral("jsonschema"));
    EXPECT_EQ(server.clientCount(), 1);
}

TEST_F(FoxgloveServerTest, MessageDataCarriesTheSubscriptionIdTimestampAndPayload)
{
    auto client = subscribedClient();
    server.publish(message("/a", 0x0102030405060708ull, R"({"x":1})"));
    ASSERT_TRUE(waitFor([&] { return !client->binaries.empty(); }, kWaitMs));
    const QByteArray data = client->binaries.front();
    ASSERT_EQ(data.size(), 13 + 7);
    EXPECT_EQ(data[0], char(1));
    EXPECT_EQ(qFromLittleEndian<quint32>(data.constData() + 1), 7u);
    EXPECT_EQ(qFromLittleEndian<quint64>(data.constData() + 5), 0x0102030405060708ull);
    EXPECT_EQ(data.mid(13), QByteArray(R"({"x":1})"));
}

TEST_F(FoxgloveServerTest, AChannelAddedLaterIsAdvertisedAndARemovedOneUnadvertised)
{
    auto client = subscribedClient();
    server.addChannel(channel("/b"));
    ASSERT_TRUE(waitFor([&] { return client->channelId("/b") >= 0; }, kWaitMs));
    const qint64 a = client->channelId("/a");
    server.removeChannel("/a");
    ASSERT_TRUE(waitFor([&] { return !client->withOp("unadvertise").empty(); }, kWaitMs));
    EXPECT_EQ(client->withOp("unadvertise")[0][QStringLiteral("channelIds")].toArray()[0].toInteger(), a);
    const std::uint64_t sent = server.sentMessages();
    server.publish(message("/a", 2, "{}")); // no channel now: nothing is sent
    EXPECT_EQ(server.sentMessages(), sent);
}

TEST_F(FoxgloveServerTest, UnsubscribedChannelsSendNothingAndBadIdsAreTold)
{
    auto client = subscribedClient();
    client->socket.sendTextMessage(QStringLiteral(R"({"op":"unsubscribe","subscriptionIds":[7, 99]})"));
    ASSERT_TRUE(waitFor([&] { return client->heardStatus("no subscription 99"); }, kWaitMs));
    client->subscribe(8, 12345);
    ASSERT_TRUE(waitFor([&] { return client->heardStatus("no channel 12345"); }, kWaitMs));
    const std::uint64_t sent = server.sentMessages();
    server.publish(message("/a", 3, "{}"));
    EXPECT_EQ(server.sentMessages(), sent);
}

TEST_F(FoxgloveServerTest, ASlowClientLosesMessagesCountedAndTheServerHoldsNoMoreThanItsBudget)
{
    auto slow = subscribedClient();
    // Published without returning to the event loop, nothing is read: the
    // client's backlog fills to its budget and the rest is dropped.
    const std::string payload(64 * 1024, 'x');
    const int messages = 4 * int(FoxgloveServerLimits::kClientBacklogBytes / qint64(payload.size()));
    for (int n = 0; n < messages; ++n) {
        server.publish(message("/a", std::uint64_t(n), payload));
        ASSERT_LE(server.backlogBytes(), FoxgloveServerLimits::kClientBacklogBytes);
    }
    EXPECT_GT(server.droppedMessages(), 0u);
    EXPECT_LT(server.droppedMessages(), std::uint64_t(messages));
    // Once it reads, it is told how many it lost.
    ASSERT_TRUE(waitFor([&] { return slow->heardStatus("messages dropped"); }, kWaitMs));
    // Every large message either came or was counted dropped.
    ASSERT_TRUE(waitFor(
        [&] {
            std::size_t large = 0;
            for (const QByteArray &data : slow->binaries)
                large += data.size() > 1000 ? 1 : 0;
            return large + server.droppedMessages() == std::size_t(messages);
        },
        kWaitMs));
}

TEST_F(FoxgloveServerTest, MalformedMessagesGetAnErrorStatusAndRepeatedOnesCloseTheConnection)
{
    auto client = subscribedClient();
    client->socket.sendTextMessage(QStringLiteral("{not json"));
    ASSERT_TRUE(waitFor([&] { return client->heardStatus("not JSON"); }, kWaitMs));
    EXPECT_FALSE(client->closed);
    client->socket.sendTextMessage(QStringLiteral(R"({"op":"fetchAsset","uri":"x","requestId":1})"));
    ASSERT_TRUE(waitFor([&] { return client->heardStatus("assets"); }, kWaitMs));
    client->socket.sendTextMessage(QStringLiteral(R"({"op":"fly"})"));
    ASSERT_TRUE(waitFor([&] { return client->heardStatus("unrecognized client opcode"); }, kWaitMs));
    EXPECT_FALSE(client->closed);
    client->socket.sendBinaryMessage(QByteArray("\x01\x00\x00\x00\x00", 5));
    client->socket.sendTextMessage(QString(int(kMaxFoxgloveClientMessageBytes) + 10, QLatin1Char(' ')));
    ASSERT_TRUE(waitFor([&] { return client->closed; }, kWaitMs));
    EXPECT_TRUE(client->heardStatus("clientPublish"));
    EXPECT_TRUE(client->heardStatus("at most"));
    EXPECT_TRUE(waitFor([&] { return server.clientCount() == 0; }, kWaitMs));
}

TEST_F(FoxgloveServerTest, AClientPastTheLimitIsToldWhyAndDisconnected)
{
    std::vector<std::unique_ptr<TestClient>> clients;
    for (int n = 0; n < FoxgloveServerLimits::kMaxClients; ++n)
        clients.push_back(std::make_unique<TestClient>(server.port()));
    ASSERT_TRUE(waitFor([&] { return server.clientCount() == FoxgloveServerLimits::kMaxClients; }, kWaitMs));
    TestClient extra(server.port());
    ASSERT_TRUE(waitFor([&] { return extra.closed; }, kWaitMs));
    EXPECT_TRUE(extra.heardStatus("at most 8 clients"));
    EXPECT_TRUE(extra.withOp("serverInfo").empty());
    EXPECT_EQ(server.clientCount(), FoxgloveServerLimits::kMaxClients);
}

TEST_F(FoxgloveServerTest, AClientLeavingMidStreamLeavesTheOthersServed)
{
    auto leaving = subscribedClient();
    auto staying = subscribedClient();
    ASSERT_EQ(server.clientCount(), 2);
    server.publish(message("/a", 10, "{}"));
    leaving->socket.abort();
    server.publish(message("/a", 11, "{}"));
    ASSERT_TRUE(waitFor([&] { return server.clientCount() == 1; }, kWaitMs));
    server.publish(message("/a", 12, "{}"));
    ASSERT_TRUE(waitFor([&] { return staying->binaries.size() == 3; }, kWaitMs));
    EXPECT_EQ(qFromLittleEndian<quint64>(staying->binaries.back().constData() + 5), 12u);
}

TEST_F(FoxgloveServerTest, AClientWithoutTheSubprotocolIsRefused)
{
    TestClient client(server.port(), {});
    ASSERT_TRUE(waitFor([&] { return client.closed; }, kWaitMs));
    EXPECT_TRUE(client.withOp("serverInfo").empty());
    EXPECT_EQ(server.clientCount(), 0);
}

TEST(FoxglovePipelineServer, EachSwarmUpdateOfThePipelineIsOneSwarmTransformsMessage)
{
    StationState state;
    Pipeline pipeline(state);
    FoxglovePipelineServer served(pipeline, QStringLiteral("ReLoki Station test"));
    FoxgloveAddress address;
    ASSERT_TRUE(served.listen(address)) << served.errorString().toStdString();
    TestClient client(served.server().port());
    ASSERT_TRUE(waitFor([&] { return !client.withOp("serverInfo").empty(); }, kWaitMs));

    SwarmPose reference;
    reference.hostTimeS = 1'700'000'000.5;
    reference.boardId = 3;
    reference.referenceBoardId = 3;
    reference.status = SwarmStatus::Ok;
    SwarmPose placed = reference;
    placed.boardId = 1;
    placed.positionM = Eigen::Vector3d(2.0, 1.0, 0.0);
    emit pipeline.swarmUpdated({reference, placed});
    ASSERT_TRUE(waitFor([&] { return client.channelId("/swarm/transforms") >= 0; }, kWaitMs));
    EXPECT_GE(client.channelId("/swarm/poses"), 0);
    client.subscribe(4, client.channelId("/swarm/transforms"));
    // The latest update comes on subscribing; the next one after it.
    ASSERT_TRUE(waitFor([&] { return !client.binaries.empty(); }, kWaitMs));
    reference.hostTimeS += 0.2;
    placed.hostTimeS = reference.hostTimeS;
    emit pipeline.swarmUpdated({reference, placed});
    constexpr std::uint64_t kSecondNs = 1'700'000'000'700'000'000ull;
    ASSERT_TRUE(waitFor([&] { return qFromLittleEndian<quint64>(client.binaries.back().constData() + 5) == kSecondNs; },
                        kWaitMs));
    const QByteArray data = client.binaries.back();
    EXPECT_EQ(qFromLittleEndian<quint32>(data.constData() + 1), 4u);
    const QJsonObject transform =
        QJsonDocument::fromJson(data.mid(13)).object().value(QStringLiteral("transforms")).toArray().at(0).toObject();
    EXPECT_EQ(transform.value(QStringLiteral("parent_frame_id")).toString(), QStringLiteral("board_3"));
    EXPECT_EQ(transform.value(QStringLiteral("child_frame_id")).toString(), QStringLiteral("board_1"));
}
