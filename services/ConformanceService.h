#pragma once

#include "Conformance.h"

#include <QObject>
#include <QString>

#include <atomic>
#include <memory>
#include <vector>

class QThread;

namespace reloki {

class BorrowedLink;
class Pipeline;
class PipelineHost;

/// The window's conformance check of a board (`reloki conform` in the
/// window): the same ConformanceSuite on a board the station is connected
/// to, beside its live session. The suite waits in an event loop, so it
/// runs in a thread of its own, on a BorrowedLink of the board's port:
/// the session keeps the port and every view goes on; the suite's frames
/// go between the session's, numbered from 32768 so that neither takes the
/// other's answers. One check at a time.
class ConformanceService : public QObject {
    Q_OBJECT
public:
    /// The first seq of the suite's requests beside a live session.
    static constexpr std::uint16_t kFirstRequestSeq = 0x8000;

    explicit ConformanceService(PipelineHost &host, QObject *parent = nullptr);

    /// Checks `slot`'s board, listening `listenS` seconds first; with
    /// `allowWrites` also sets, saves, resets and reboots, putting every
    /// parameter back. stageStarted() as each stage of
    /// ConformanceSuite::stages() starts, then one finished() with a result
    /// per requirement, or one failed() (no board, not connected, the port
    /// went away, stopped, a check already running).
    void start(int slot, double listenS, bool allowWrites);
    /// Ends the running check at once; what it wrote is put back first,
    /// then failed() says it stopped.
    void stop();
    bool isRunning() const { return m_running; }

signals:
    void stageStarted(int slot, int stage);
    void finished(int slot, const std::vector<reloki::RequirementResult> &results);
    void failed(int slot, const QString &reason);

private:
    /// Pipeline thread: the check's thread and link, made and started.
    void launch(Pipeline &pipeline, int slot, const ConformanceOptions &requested,
                std::shared_ptr<std::atomic<bool>> stop);
    /// Pipeline thread, at shutdown: ends a running check as if its port
    /// went away and waits for its thread (bounded).
    void abort();
    /// GUI thread: the outcome of the run that ended.
    void deliver(int slot, const Result<std::vector<RequirementResult>> &result);

    PipelineHost &m_host;
    bool m_running = false;                    ///< GUI thread
    std::shared_ptr<std::atomic<bool>> m_stop; ///< GUI thread; read in the check's
    QThread *m_thread = nullptr;               ///< pipeline thread only
    BorrowedLink *m_link = nullptr;            ///< pipeline thread only; lives in m_thread
};

} // namespace reloki
