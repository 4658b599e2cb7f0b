#include "BoardParameterSession.h"

#include "SerialLink.h"

#include <memory>

namespace reloki {

BoardParameterSession::BoardParameterSession(std::unique_ptr<Link> link, int connectTimeoutMs, QObject *parent)
    : QObject(parent), m_session(std::move(link)), m_client(m_session), m_connectTimeoutMs(connectTimeoutMs)
{
    connect(&m_session, &BoardSession::stateChanged, this, &BoardParameterSession::onState);
    connect(&m_client, &ParameterClient::setFinished, this, &BoardParameterSession::onSetFinished);
    m_connectTimer.setSingleShot(true);
    connect(&m_connectTimer, &QTimer::timeout, this, &BoardParameterSession::noAnswer);
}

std::unique_ptr<Link> BoardParameterSession::serialLink(const QString &port)
{
    return std::make_unique<SerialLink>(SerialLinkSettings{port, {}, 921600, 64 * 1024});
}

void BoardParameterSession::start()
{
    m_connectTimer.start(m_connectTimeoutMs);
    m_session.start();
}

void BoardParameterSession::close()
{
    m_connectTimer.stop();
    m_session.close();
}

void BoardParameterSession::writeAll(std::vector<ParameterWrite> writes, WriteOutcome onWritten,
                                     std::function<void(const std::vector<std::string> &failed)> done)
{
    m_writes = std::move(writes);
    m_written = 0;
    m_failed.clear();
    m_onWritten = std::move(onWritten);
    m_writesDone = std::move(done);
    if (m_writes.empty()) {
        m_writesDone(m_failed);
        return;
    }
    for (const ParameterWrite &write : m_writes)
        m_client.set(write.spec->name, write.value);
}

void BoardParameterSession::saveToFlash(std::function<void(bool saved, const QString &reason)> done)
{
    // One save in flight: the connection goes with its answer.
    auto connection = std::make_shared<QMetaObject::Connection>();
    *connection = connect(&m_client, &ParameterClient::commandFinished, this,
                          [connection, done = std::move(done)](const QString &, bool ok, const QString &reason) {
                              disconnect(*connection);
                              done(ok, reason);
                          });
    m_client.save();
}

void BoardParameterSession::onState(BoardState state)
{
    if (state == BoardState::Connected && !m_connected) {
        m_connected = true;
        m_connectTimer.stop();
        emit connected();
    } else if (state == BoardState::Incompatible) {
        m_connectTimer.stop();
        emit incompatible();
    }
}

void BoardParameterSession::onSetFinished(const QString &name, bool ok, const QString &reason)
{
    (void)name; // the client answers in the order asked
    if (m_written >= m_writes.size())
        return;
    const ParameterWrite &write = m_writes[m_written++];
    if (!ok)
        m_failed.push_back(write.spec->name);
    m_onWritten(write, ok, reason);
    if (m_written == m_writes.size())
        m_writesDone(m_failed);
}

ParameterValues boardValues(const ParameterClient &client)
{
    ParameterValues values;
    for (const auto &[name, value] : client.values())
        values[name] = value;
    return values;
}

} // namespace reloki
