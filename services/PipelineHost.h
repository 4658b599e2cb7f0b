#pragma once

#include "EstimationSettings.h"
#include "SerialLink.h"
#include "SerialPortCatalog.h"
#include "SimLink.h"

#include <QList>
#include <QObject>
#include <QString>

#include <functional>
#include <memory>
#include <vector>

class QThread;

namespace reloki {

class CalibrationService;
class ConformanceService;
class EstimationService;
class ParameterService;
class Pipeline;
class RecordingService;
class ReplayService;
class StationState;
class SweepService;

/// Runs the Pipeline in a thread of its own and is the GUI's only way to
/// it: every call is queued into the pipeline thread, so links, sessions
/// and their timers are made and live there, and results come back to the
/// GUI thread as values. The StationState is shared by reference; the GUI
/// reads it through snapshots.
///
/// It hosts the boards; each activity (parameters, calibration, recording,
/// sweep, replay, estimation, conformance) is a service of its own that queues its work
/// through the host. The host makes them, so a window and a test reach the
/// same ones.
class PipelineHost : public QObject {
    Q_OBJECT
public:
    /// Shutdown waits at most this long for the pipeline thread.
    static constexpr int kShutdownTimeoutMs = 2500;

    explicit PipelineHost(StationState &state, QObject *parent = nullptr);
    /// Shuts down (bounded) if shutdown() was not called.
    ~PipelineHost() override;

    StationState &state() const { return m_state; }

    /// Queues `call` into the pipeline thread with the pipeline; false
    /// (and nothing runs) once shut down.
    bool inPipeline(std::function<void(Pipeline &)> call);
    /// From the pipeline thread: queues `call` to `receiver`'s thread (the
    /// GUI's); dropped if `receiver` is gone by then.
    static void toGui(QObject *receiver, std::function<void()> call);
    /// Runs `call` in the pipeline thread at shutdown, before the boards
    /// close; the last registered runs first (a sweep ends before its
    /// recording).
    void atShutdown(std::function<void(Pipeline &)> call);

    /// A simulated board in-process; boardAdded() follows.
    void addSimulatedBoard(const sim::SimLinkSettings &settings);
    /// A board on a serial port; boardAdded() follows.
    void addSerialBoard(const SerialLinkSettings &settings);
    /// A board on any link, made by `makeLink` in the pipeline thread (a
    /// test's fake board); boardAdded() follows.
    void addLink(std::function<std::unique_ptr<Link>()> makeLink);
    /// Closes the board in `slot` for good (its slot stays, state Closed).
    void closeBoard(int slot);
    /// The board in `slot` reconnects on `port` from now on, closed or not.
    void moveBoard(int slot, const QString &port);
    /// Lists the serial ports in the pipeline thread; portsListed() follows.
    void listPorts();

    ParameterService &parameters() const { return *m_parameters; }
    CalibrationService &calibration() const { return *m_calibration; }
    ConformanceService &conformance() const { return *m_conformance; }
    RecordingService &recording() const { return *m_recording; }
    SweepService &sweep() const { return *m_sweep; }
    ReplayService &replay() const { return *m_replay; }
    EstimationService &estimation() const { return *m_estimation; }

    /// A read all of `slot`'s parameters; parametersRead() follows (the
    /// composition roots' and tests' short way to parameters().board()).
    void readParameters(int slot);
    /// ReplayService::setOverrides, set before the replay opens.
    void setReplayOverrides(const reloki::ParameterValues &overrides);

    /// Closes every board, quits the thread and waits at most `timeoutMs`.
    /// Never terminates the thread: when it does not finish in time it is
    /// left to the process exit and false is returned.
    bool shutdown(int timeoutMs = kShutdownTimeoutMs);
    bool isRunning() const;

signals:
    void boardAdded(int slot, const QString &description);
    void portsListed(const QList<reloki::SerialPortDescription> &ports);
    /// The outcome of readParameters(); `values`: the last value the board
    /// reported for each parameter.
    void parametersRead(int slot, bool ok, const QString &error, const reloki::ParameterValues &values);
    /// The sweep ended (SweepService::stop) and its file was closed.
    void sweepStopped(const QString &path);

private:
    StationState &m_state;
    QThread *m_thread = nullptr;
    Pipeline *m_pipeline = nullptr;
    bool m_shutDown = false;
    bool m_stoppedCleanly = false;
    /// Pipeline thread at shutdown; registered in the GUI thread before.
    std::vector<std::function<void(Pipeline &)>> m_atShutdown;
    // Children of the host, made in its constructor.
    ParameterService *m_parameters = nullptr;
    CalibrationService *m_calibration = nullptr;
    ConformanceService *m_conformance = nullptr;
    RecordingService *m_recording = nullptr;
    SweepService *m_sweep = nullptr;
    ReplayService *m_replay = nullptr;
    EstimationService *m_estimation = nullptr;
};

} // namespace reloki
