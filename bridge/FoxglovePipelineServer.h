#pragma once

#include "FoxgloveAddress.h"
#include "FoxgloveFeed.h"
#include "FoxgloveServer.h"

#include <QObject>
#include <QString>
#include <QTimer>

#include <cstdint>

namespace reloki {

class Pipeline;

/// A pipeline's boards served live to Foxglove: the server and its feed,
/// watching every board the pipeline has and every one it adds later (a
/// replay's boards too). Lives in, and is called from, the pipeline's
/// thread: the main thread of `reloki bridge`, the station's pipeline thread.
class FoxglovePipelineServer : public QObject {
    Q_OBJECT
public:
    /// How often the dropped-message count is looked at for countsChanged.
    static constexpr int kCountsIntervalMs = 500;

    /// `name`: what serverInfo tells clients ("ReLoki Station 0.1.0").
    FoxglovePipelineServer(Pipeline &pipeline, const QString &name, QObject *parent = nullptr);

    /// Starts listening on `address`; false with errorString() (which names
    /// the address and its port) if it cannot be used.
    bool listen(const FoxgloveAddress &address);
    QString errorString() const { return m_error; }
    /// Disconnects every client and stops listening.
    void close();

    const FoxgloveServer &server() const { return m_server; }

signals:
    /// The clients connected or the messages dropped for slow clients
    /// changed.
    void countsChanged(int clients, quint64 dropped);

private:
    void reportCounts();

    FoxgloveServer m_server;
    FoxgloveFeed m_feed;
    QTimer m_countsTimer;
    QString m_error;
    int m_reportedClients = 0;
    std::uint64_t m_reportedDropped = 0;
};

} // namespace reloki
