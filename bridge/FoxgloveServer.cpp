#include "FoxgloveServer.h"

#include <QDateTime>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QWebSocket>
#include <QWebSocketServer>
#include <QtEndian>

#include <utility>

namespace reloki {

namespace {

const QString kSubprotocol = QStringLiteral("foxglove.websocket.v1");

/// A status message's level, as the protocol numbers them.
enum class StatusLevel { Info = 0, Warning = 1, Error = 2 };

QString jsonText(const QJsonObject &object)
{
    return QString::fromUtf8(QJsonDocument(object).toJson(QJsonDocument::Compact));
}

QString statusText(StatusLevel level, const QString &message)
{
    return jsonText({{QStringLiteral("op"), QStringLiteral("status")},
                     {QStringLiteral("level"), int(level)},
                     {QStringLiteral("message"), message}});
}

QJsonObject channelJson(std::uint32_t id, const FoxgloveChannel &channel)
{
    return {{QStringLiteral("id"), qint64(id)},
            {QStringLiteral("topic"), QString::fromStdString(channel.topic)},
            {QStringLiteral("encoding"), QString::fromStdString(channel.encoding)},
            {QStringLiteral("schemaName"), QString::fromStdString(channel.schemaName)},
            {QStringLiteral("schemaEncoding"), QString::fromStdString(channel.schemaEncoding)},
            {QStringLiteral("schema"), QString::fromStdString(channel.schema)}};
}

QString advertiseText(const QJsonArray &channels)
{
    return jsonText({{QStringLiteral("op"), QStringLiteral("advertise")}, {QStringLiteral("channels"), channels}});
}

/// Message data: opcode 1, the subscription id, the timestamp, the payload
/// (integers little-endian).
QByteArray messageData(std::uint32_t subscriptionId, std::uint64_t timeNs, const std::string &payload)
{
    QByteArray frame(1 + 4 + 8, Qt::Uninitialized);
    frame[0] = char(0x01);
    qToLittleEndian<quint32>(subscriptionId, frame.data() + 1);
    qToLittleEndian<quint64>(timeNs, frame.data() + 5);
    frame.append(payload.data(), qsizetype(payload.size()));
    return frame;
}

} // namespace

struct FoxgloveServer::Client {
    QWebSocket *socket = nullptr;
    std::map<std::uint32_t, std::uint32_t> channelBySubscription;
    std::map<std::uint32_t, std::uint32_t> subscriptionByChannel;
    int badMessages = 0;
    std::uint64_t dropped = 0;
    std::uint64_t droppedUntold = 0;
};

FoxgloveServer::FoxgloveServer(const QString &name, QObject *parent)
    : QObject(parent),
      m_server(std::make_unique<QWebSocketServer>(QStringLiteral("ReLoki"), QWebSocketServer::NonSecureMode)),
      m_name(name)
{
    m_server->setSupportedSubprotocols({kSubprotocol});
    connect(m_server.get(), &QWebSocketServer::newConnection, this, &FoxgloveServer::onNewConnection);
}

FoxgloveServer::~FoxgloveServer() { close(); }

bool FoxgloveServer::listen(const QHostAddress &address, quint16 port)
{
    if (m_server->listen(address, port))
        return true;
    m_error = m_server->errorString();
    return false;
}

quint16 FoxgloveServer::port() const { return m_server->serverPort(); }

void FoxgloveServer::close()
{
    m_server->close();
    std::map<QWebSocket *, std::unique_ptr<Client>> clients;
    clients.swap(m_clients);
    for (auto &[socket, client] : clients) {
        socket->disconnect(this);
        socket->close(QWebSocketProtocol::CloseCodeGoingAway, QStringLiteral("the station stopped serving"));
        socket->deleteLater();
    }
    if (!clients.empty())
        emit clientCountChanged(0);
}

qint64 FoxgloveServer::backlogBytes() const
{
    qint64 bytes = 0;
    for (const auto &[socket, client] : m_clients)
        bytes += socket->bytesToWrite();
    return bytes;
}

void FoxgloveServer::addChannel(const FoxgloveChannel &channel)
{
    if (m_channelByTopic.contains(channel.topic))
        return;
    const std::uint32_t id = m_nextChannelId++;
    m_channelByTopic[channel.topic] = id;
    m_channels[id] = channel;
    const QString text = advertiseText(QJsonArray{channelJson(id, channel)});
    for (auto &[socket, client] : m_clients)
        socket->sendTextMessage(text);
}

void FoxgloveServer::removeChannel(const std::string &topic)
{
    const auto found = m_channelByTopic.find(topic);
    if (found == m_channelByTopic.end())
        return;
    const std::uint32_t id = found->second;
    m_channelByTopic.erase(found);
    m_channels.erase(id);
    m_latestByChannel.erase(id);
    const QString text = jsonText({{QStringLiteral("op"), QStringLiteral("unadvertise")},
                                   {QStringLiteral("channelIds"), QJsonArray{qint64(id)}}});
    for (auto &[socket, client] : m_clients) {
        if (const auto subscribed = client->subscriptionByChannel.find(id);
            subscribed != client->subscriptionByChannel.end()) {
            client->channelBySubscription.erase(subscribed->second);
            client->subscriptionByChannel.erase(subscribed);
        }
        socket->sendTextMessage(text);
    }
}

void FoxgloveServer::publish(const FoxgloveMessage &message)
{
    const auto channel = m_channelByTopic.find(message.topic);
    if (channel == m_channelByTopic.end())
        return;
    if (message.payload.size() <= FoxgloveServerLimits::kLatestMessageBytes)
        m_latestByChannel[channel->second] = message;
    else
        m_latestByChannel.erase(channel->second);
    for (auto &[socket, client] : m_clients) {
        const auto subscription = client->subscriptionByChannel.find(channel->second);
        if (subscription != client->subscriptionByChannel.end())
            sendTo(*client, subscription->second, message);
    }
}

void FoxgloveServer::sendTo(Client &client, std::uint32_t subscriptionId, const FoxgloveMessage &message)
{
    // The budget counts what the client has not read yet: past it, the
    // message is dropped rather than queued.
    const qint64 size = qint64(message.payload.size()) + 13;
    if (client.socket->bytesToWrite() + size > FoxgloveServerLimits::kClientBacklogBytes) {
        ++client.dropped;
        ++client.droppedUntold;
        ++m_dropped;
        return;
    }
    client.socket->sendBinaryMessage(messageData(subscriptionId, message.logTimeNs, message.payload));
    ++m_sent;
}

void FoxgloveServer::onNewConnection()
{
    while (QWebSocket *socket = m_server->nextPendingConnection()) {
        socket->setMaxAllowedIncomingMessageSize(FoxgloveServerLimits::kMaxIncomingMessageBytes);
        socket->setMaxAllowedIncomingFrameSize(FoxgloveServerLimits::kMaxIncomingMessageBytes);
        // Queued: a socket may disconnect inside a send, while its client is in use.
        connect(
            socket, &QWebSocket::disconnected, this, [this, socket] { dropClient(socket); }, Qt::QueuedConnection);
        if (socket->subprotocol() != kSubprotocol) {
            socket->close(QWebSocketProtocol::CloseCodeProtocolError,
                          QStringLiteral("this server speaks the subprotocol foxglove.websocket.v1 only"));
            continue;
        }
        if (clientCount() >= FoxgloveServerLimits::kMaxClients) {
            const QString why = QStringLiteral("the station serves at most %1 clients at once; try again when one "
                                               "leaves")
                                    .arg(FoxgloveServerLimits::kMaxClients);
            socket->sendTextMessage(statusText(StatusLevel::Error, why));
            socket->close(QWebSocketProtocol::CloseCodePolicyViolated, QStringLiteral("too many clients"));
            continue;
        }
        auto client = std::make_unique<Client>();
        client->socket = socket;
        Client &added = *client;
        m_clients[socket] = std::move(client);
        connect(socket, &QWebSocket::textMessageReceived, this,
                [this, &added](const QString &text) { onText(added, text); });
        connect(socket, &QWebSocket::binaryMessageReceived, this,
                [this, &added](const QByteArray &bytes) { onBinary(added, bytes); });
        connect(socket, &QWebSocket::bytesWritten, this, [this, &added] { tellDrops(added); });

        socket->sendTextMessage(
            jsonText({{QStringLiteral("op"), QStringLiteral("serverInfo")},
                      {QStringLiteral("name"), m_name},
                      {QStringLiteral("capabilities"), QJsonArray{}},
                      {QStringLiteral("metadata"), QJsonObject{}},
                      {QStringLiteral("sessionId"), QString::number(QDateTime::currentMSecsSinceEpoch())}}));
        QJsonArray channels;
        for (const auto &[id, channel] : m_channels)
            channels.append(channelJson(id, channel));
        socket->sendTextMessage(advertiseText(channels));
        emit clientCountChanged(clientCount());
    }
}

void FoxgloveServer::dropClient(QWebSocket *socket)
{
    socket->deleteLater();
    if (m_clients.erase(socket))
        emit clientCountChanged(clientCount());
}

void FoxgloveServer::onText(Client &client, const QString &text)
{
    const QByteArray utf8 = text.toUtf8();
    const FoxgloveClientMessage message = parseFoxgloveClientMessage(std::string_view(utf8.data(), utf8.size()));
    switch (message.kind) {
    case FoxgloveClientMessage::Kind::Subscribe:
        subscribe(client, message);
        return;
    case FoxgloveClientMessage::Kind::Unsubscribe:
        unsubscribe(client, message);
        return;
    case FoxgloveClientMessage::Kind::Unsupported:
        client.socket->sendTextMessage(statusText(
            StatusLevel::Error, QStringLiteral("\"%1\" needs the capability \"%2\", which this server does not have")
                                    .arg(QString::fromStdString(message.op),
                                         QString::fromUtf8(foxgloveCapabilityOf(message.op).data(),
                                                           qsizetype(foxgloveCapabilityOf(message.op).size())))));
        return;
    case FoxgloveClientMessage::Kind::Unknown:
        client.socket->sendTextMessage(
            statusText(StatusLevel::Error,
                       QStringLiteral("unrecognized client opcode \"%1\"").arg(QString::fromStdString(message.op))));
        return;
    case FoxgloveClientMessage::Kind::Malformed:
        refuseBadMessage(client, QString::fromStdString(message.problem));
        return;
    }
}

void FoxgloveServer::onBinary(Client &client, const QByteArray &)
{
    refuseBadMessage(client, QStringLiteral("binary messages need the capability \"clientPublish\" or \"services\", "
                                            "which this server does not have"));
}

void FoxgloveServer::refuseBadMessage(Client &client, const QString &problem)
{
    ++client.badMessages;
    client.socket->sendTextMessage(statusText(StatusLevel::Error, problem));
    if (client.badMessages >= FoxgloveServerLimits::kBadMessagesBeforeClose)
        client.socket->close(QWebSocketProtocol::CloseCodePolicyViolated,
                             QStringLiteral("%1 malformed messages").arg(client.badMessages));
}

void FoxgloveServer::subscribe(Client &client, const FoxgloveClientMessage &message)
{
    QStringList problems;
    for (const FoxgloveSubscription &wanted : message.subscriptions) {
        if (!m_channels.contains(wanted.channelId))
            problems << QStringLiteral("no channel %1").arg(wanted.channelId);
        else if (client.channelBySubscription.contains(wanted.id))
            problems << QStringLiteral("subscription id %1 is in use").arg(wanted.id);
        else if (client.subscriptionByChannel.contains(wanted.channelId))
            problems << QStringLiteral("channel %1 is subscribed already").arg(wanted.channelId);
        else if (client.channelBySubscription.size() >= kMaxFoxgloveSubscriptionsPerClient)
            problems << QStringLiteral("a client may hold at most %1 subscriptions")
                            .arg(qulonglong(kMaxFoxgloveSubscriptionsPerClient));
        else {
            client.channelBySubscription[wanted.id] = wanted.channelId;
            client.subscriptionByChannel[wanted.channelId] = wanted.id;
            if (const auto latest = m_latestByChannel.find(wanted.channelId); latest != m_latestByChannel.end())
                sendTo(client, wanted.id, latest->second);
        }
    }
    if (!problems.isEmpty())
        client.socket->sendTextMessage(
            statusText(StatusLevel::Error, QStringLiteral("subscribe: ") + problems.join(QStringLiteral("; "))));
}

void FoxgloveServer::unsubscribe(Client &client, const FoxgloveClientMessage &message)
{
    QStringList unknown;
    for (const std::uint32_t id : message.subscriptionIds) {
        const auto found = client.channelBySubscription.find(id);
        if (found == client.channelBySubscription.end()) {
            unknown << QString::number(id);
            continue;
        }
        client.subscriptionByChannel.erase(found->second);
        client.channelBySubscription.erase(found);
    }
    if (!unknown.isEmpty())
        client.socket->sendTextMessage(
            statusText(StatusLevel::Warning,
                       QStringLiteral("unsubscribe: no subscription ") + unknown.join(QStringLiteral(", "))));
}

void FoxgloveServer::tellDrops(Client &client)
{
    // Once the client has read half its backlog, it hears what it lost.
    if (client.droppedUntold == 0 || client.socket->bytesToWrite() > FoxgloveServerLimits::kClientBacklogBytes / 2)
        return;
    client.socket->sendTextMessage(statusText(
        StatusLevel::Warning, QStringLiteral("%1 messages dropped (%2 in all): this client reads slower than the "
                                             "station sends")
                                  .arg(client.droppedUntold)
                                  .arg(client.dropped)));
    client.droppedUntold = 0;
}

} // namespace reloki
