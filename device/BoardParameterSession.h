#pragma once

#include "BoardSession.h"
#include "EstimationSettings.h"
#include "ParameterClient.h"
#include "ParameterSchema.h"
#include "ParameterWrites.h"

#include <QObject>
#include <QString>
#include <QTimer>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace reloki {

class Link;

/// One board and its ParameterClient on the caller's thread, for a program
/// that talks to a single board directly, with no pipeline (the `reloki`
/// commands config and calibrate): connects within a bounded time, writes
/// values in order, each verified by read-back, and saves to flash.
class BoardParameterSession : public QObject {
    Q_OBJECT
public:
    /// Long enough for a board to answer the handshake after the port opens.
    static constexpr int kConnectTimeoutMs = 5000;

    explicit BoardParameterSession(std::unique_ptr<Link> link, int connectTimeoutMs = kConnectTimeoutMs,
                                   QObject *parent = nullptr);
    /// The link to a board on a serial port (or the path of one), at the
    /// boards' baud rate.
    static std::unique_ptr<Link> serialLink(const QString &port);

    /// Opens the link: connected() once the handshake is done, noAnswer()
    /// when none came within the connect timeout, incompatible() when the
    /// board's protocol is not this station's.
    void start();
    void close();

    using WriteOutcome = std::function<void(const ParameterWrite &write, bool ok, const QString &reason)>;
    /// Writes each value in order; `onWritten` has each outcome, then `done`
    /// the names that failed.
    void writeAll(std::vector<ParameterWrite> writes, WriteOutcome onWritten,
                  std::function<void(const std::vector<std::string> &failed)> done);
    /// Sends param_save; `done` has its ack.
    void saveToFlash(std::function<void(bool saved, const QString &reason)> done);

    BoardSession &session() { return m_session; }
    ParameterClient &client() { return m_client; }
    int connectTimeoutMs() const { return m_connectTimeoutMs; }

signals:
    void connected();
    void noAnswer();
    void incompatible();

private:
    void onState(BoardState state);
    void onSetFinished(const QString &name, bool ok, const QString &reason);

    BoardSession m_session;
    ParameterClient m_client;
    int m_connectTimeoutMs;
    QTimer m_connectTimer;
    bool m_connected = false;
    std::vector<ParameterWrite> m_writes;
    std::size_t m_written = 0;
    std::vector<std::string> m_failed;
    WriteOutcome m_onWritten;
    std::function<void(const std::vector<std::string> &)> m_writesDone;
};

/// What the client last read from the board, by name.
ParameterValues boardValues(const ParameterClient &client);

} // namespace reloki
