#include "FoxglovePipelineServer.h"

#include "Pipeline.h"

namespace reloki {

FoxglovePipelineServer::FoxglovePipelineServer(Pipeline &pipeline, const QString &name, QObject *parent)
    : QObject(parent), m_server(name), m_feed(pipeline, m_server)
{
    for (int slot = 0; slot < pipeline.boardCount(); ++slot)
        m_feed.watchBoard(slot);
    connect(&pipeline, &Pipeline::boardAdded, &m_feed, &FoxgloveFeed::watchBoard);
    connect(&m_server, &FoxgloveServer::clientCountChanged, this, &FoxglovePipelineServer::reportCounts);
    m_countsTimer.setInterval(kCountsIntervalMs);
    connect(&m_countsTimer, &QTimer::timeout, this, &FoxglovePipelineServer::reportCounts);
}

bool FoxglovePipelineServer::listen(const FoxgloveAddress &address)
{
    if (!m_server.listen(address.address, address.port)) {
        m_error = QStringLiteral("cannot serve Foxglove on %1 (port %2): %3")
                      .arg(address.text())
                      .arg(address.port)
                      .arg(m_server.errorString());
        return false;
    }
    m_countsTimer.start();
    return true;
}

void FoxglovePipelineServer::close()
{
    m_countsTimer.stop();
    m_server.close();
    reportCounts();
}

void FoxglovePipelineServer::reportCounts()
{
    const int clients = m_server.clientCount();
    const std::uint64_t dropped = m_server.droppedMessages();
    if (clients == m_reportedClients && dropped == m_reportedDropped)
        return;
    m_reportedClients = clients;
    m_reportedDropped = dropped;
    emit countsChanged(clients, dropped);
}

} // namespace reloki
