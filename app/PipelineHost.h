#pragma once

#include "SerialLink.h"
#include "SerialPortCatalog.h"
#include "SimLink.h"

#include <QList>
#include <QObject>
#include <QString>

#include <functional>
#include <memory>

class QThread;

namespace reloki {

class Pipeline;
class StationState;

/// Runs the Pipeline in a thread of its own and is the GUI's only way to
/// it: every call is queued into the pipeline thread, so links, sessions
/// and their timers are made and live there. The StationState is shared by
/// reference; the GUI reads it through snapshots.
class PipelineHost : public QObject {
    Q_OBJECT
public:
    /// Shutdown waits at most this long for the pipeline thread.
    static constexpr int kShutdownTimeoutMs = 2500;

    explicit PipelineHost(StationState &state, QObject *parent = nullptr);
    /// Shuts down (bounded) if shutdown() was not called.
    ~PipelineHost() override;

    /// A simulated board in-process; boardAdded() follows.
    void addSimulatedBoard(const sim::SimLinkSettings &settings);
    /// A board on a serial port; boardAdded() follows.
    void addSerialBoard(const SerialLinkSettings &settings);
    /// Closes the board in `slot` for good (its slot stays, state Closed).
    void closeBoard(int slot);
    /// Lists the serial ports in the pipeline thread; portsListed() follows.
    void listPorts();

    /// Closes every board, quits the thread and waits at most `timeoutMs`.
    /// Never terminates the thread: when it does not finish in time it is
    /// left to the process exit and false is returned.
    bool shutdown(int timeoutMs = kShutdownTimeoutMs);
    bool isRunning() const;

signals:
    void boardAdded(int slot, const QString &description);
    void portsListed(const QList<reloki::SerialPortDescription> &ports);

private:
    void addLink(std::function<std::unique_ptr<Link>()> makeLink);

    QThread *m_thread = nullptr;
    Pipeline *m_pipeline = nullptr;
    bool m_shutDown = false;
    bool m_stoppedCleanly = false;
};

} // namespace reloki
