#pragma once

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>

#include <atomic>
#include <functional>
#include <utility>

namespace reloki {

/// When a run started from the command line ends: on a stop request (a
/// flag SIGINT and SIGTERM set, so polled from the event loop: a handler
/// may do nothing else) or once its duration has passed. `onEnd` is called
/// once, with "user" or "duration".
class RunLimit {
public:
    /// `durationS` <= 0: until a stop is requested.
    RunLimit(const std::atomic<bool> &stopRequested, double durationS, std::function<void(const QString &reason)> onEnd,
             int pollMs = 50)
        : m_stopRequested(stopRequested), m_durationS(durationS), m_onEnd(std::move(onEnd))
    {
        m_poll.setInterval(pollMs);
        QObject::connect(&m_poll, &QTimer::timeout, [this] { check(); });
    }

    /// Starts the duration's clock and the polling.
    void start()
    {
        m_clock.start();
        m_poll.start();
    }
    void stop() { m_poll.stop(); }
    /// Since start().
    qint64 elapsedMs() const { return m_clock.elapsed(); }

private:
    void check()
    {
        QString reason;
        if (m_stopRequested.load())
            reason = QStringLiteral("user");
        else if (m_durationS > 0.0 && static_cast<double>(m_clock.elapsed()) / 1000.0 >= m_durationS)
            reason = QStringLiteral("duration");
        else
            return;
        m_poll.stop();
        m_onEnd(reason);
    }

    const std::atomic<bool> &m_stopRequested;
    double m_durationS;
    std::function<void(const QString &)> m_onEnd;
    QTimer m_poll;
    QElapsedTimer m_clock;
};

} // namespace reloki
