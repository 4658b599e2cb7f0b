#pragma once

#include "FoxgloveChannels.h"
#include "FoxgloveClientMessage.h"

#include <QHostAddress>
#include <QObject>
#include <QString>

#include <cstdint>
#include <map>
#include <memory>
#include <string>

class QWebSocket;
class QWebSocketServer;

namespace reloki {

/// The limits of the Foxglove WebSocket server (docs/foxglove.md).
struct FoxgloveServerLimits {
    /// Clients served at once; one more is told so and disconnected.
    static constexpr int kMaxClients = 8;
    /// Bytes a client may leave unread on its socket; past it, that
    /// client's messages are dropped (counted, and it is told) until it
    /// catches up, so a slow client never makes the station's memory grow.
    static constexpr qint64 kClientBacklogBytes = 8 * 1024 * 1024;
    /// A client's message larger than this closes its connection at once
    /// (Qt WebSockets stops reading it); one above the parser's limit,
    /// kMaxFoxgloveClientMessageBytes, only gets an error status.
    static constexpr quint64 kMaxIncomingMessageBytes = 1024 * 1024;
    /// Malformed, oversized or binary messages a client may send before its
    /// connection is closed.
    static constexpr int kBadMessagesBeforeClose = 3;
    /// A channel's latest message up to this size is kept and sent to a
    /// client when it subscribes, so a board's info or last log line reaches
    /// a client that connects later; one message per channel at most.
    static constexpr std::size_t kLatestMessageBytes = 256 * 1024;
};

/// Serves channels to Foxglove clients over the Foxglove WebSocket
/// protocol (subprotocol foxglove.websocket.v1): server info and the
/// channels advertised on connect, subscribe and unsubscribe, each message
/// sent as binary message data to the clients subscribed to its channel.
/// Lives in, and is called from, one thread (the pipeline thread of the
/// station, the main thread of `reloki bridge`); it never blocks it.
class FoxgloveServer : public QObject {
    Q_OBJECT
public:
    /// `name`: what serverInfo tells clients ("ReLoki Station 0.1.0").
    explicit FoxgloveServer(const QString &name, QObject *parent = nullptr);
    ~FoxgloveServer() override;

    /// Starts listening; false with errorString() if the address cannot be
    /// used. `port` 0 picks a free one (port() tells which).
    bool listen(const QHostAddress &address, quint16 port);
    QString errorString() const { return m_error; }
    quint16 port() const;
    /// Disconnects every client and stops listening.
    void close();

    /// Advertises a channel to every client (now and later); a topic given
    /// again keeps its channel.
    void addChannel(const FoxgloveChannel &channel);
    /// Unadvertises the channel of `topic`, ending its subscriptions.
    void removeChannel(const std::string &topic);
    /// Sends `message` to every client subscribed to its topic's channel.
    void publish(const FoxgloveMessage &message);

    int clientCount() const { return static_cast<int>(m_clients.size()); }
    /// Messages dropped for clients that read too slowly, since the start.
    std::uint64_t droppedMessages() const { return m_dropped; }
    /// Messages sent, to all clients, since the start.
    std::uint64_t sentMessages() const { return m_sent; }
    /// Bytes waiting on every client's socket: what the server holds.
    qint64 backlogBytes() const;

signals:
    void clientCountChanged(int clients);

private:
    struct Client;
    void onNewConnection();
    void onText(Client &client, const QString &text);
    void onBinary(Client &client, const QByteArray &bytes);
    void subscribe(Client &client, const FoxgloveClientMessage &message);
    void unsubscribe(Client &client, const FoxgloveClientMessage &message);
    void refuseBadMessage(Client &client, const QString &problem);
    void tellDrops(Client &client);
    /// Sends `message` on `subscriptionId` unless the client's backlog is full
    /// (then counts it dropped).
    void sendTo(Client &client, std::uint32_t subscriptionId, const FoxgloveMessage &message);
    void dropClient(QWebSocket *socket);

    std::unique_ptr<QWebSocketServer> m_server;
    QString m_name;
    QString m_error;
    std::map<std::string, std::uint32_t> m_channelByTopic;
    std::map<std::uint32_t, FoxgloveChannel> m_channels;
    std::map<std::uint32_t, FoxgloveMessage> m_latestByChannel;
    std::uint32_t m_nextChannelId = 1;
    std::map<QWebSocket *, std::unique_ptr<Client>> m_clients;
    std::uint64_t m_dropped = 0;
    std::uint64_t m_sent = 0;
};

} // namespace reloki
