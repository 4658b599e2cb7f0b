#pragma once

#include "BoardEstimator.h"
#include "CalibrationRun.h"
#include "CorrectionTable.h"
#include "EstimationSettings.h"
#include "Recorder.h"
#include "SerialLink.h"
#include "SerialPortCatalog.h"
#include "SimLink.h"
#include "SweepRun.h"

#include <QList>
#include <QObject>
#include <QString>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

class QThread;

namespace reloki {

class CalibrationRun;
class ParameterClient;
class Pipeline;
class ReplayClock;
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
    /// A board on any link, made by `makeLink` in the pipeline thread (a
    /// test's fake board); boardAdded() follows.
    void addLink(std::function<std::unique_ptr<Link>()> makeLink);
    /// Closes the board in `slot` for good (its slot stays, state Closed).
    void closeBoard(int slot);
    /// Lists the serial ports in the pipeline thread; portsListed() follows.
    void listPorts();

    /// Parameter operations on the board in `slot`, run by its
    /// ParameterClient in the pipeline thread (one request at a time, with
    /// its timeout and retries). Each is answered by the matching signal
    /// below; a slot with no board answers with a failure.
    void readParameters(int slot);
    /// Writes and verifies by read-back; parameterWritten() follows.
    void writeParameter(int slot, const std::string &name, const reloki::ParameterValue &value);
    void saveParameters(int slot);
    void rebootBoard(int slot);
    /// The configuration editor's what-if preview: `slot`'s later samples
    /// also carry their phases estimated with `settings`, tagged
    /// `generation`, computed in the pipeline thread (nullopt ends it).
    void setWhatIf(int slot, const std::optional<reloki::EstimationSettings> &settings, quint64 generation);

    /// Calibration (in the pipeline thread, one at a time: a new one ends
    /// the last): reads the board's parameters, then feeds every RPP
    /// sample and sweep cell marker of `slot` to a CalibrationCollector.
    /// calibrationProgress() follows a few times a second, then one
    /// calibrationFinished() with the computed result or one
    /// calibrationFailed() with the reason (no board, the board went away,
    /// a second neighbour, ...).
    void startCalibration(int slot, const reloki::CalibrationCollectorOptions &options);
    /// Ends the running calibration; nothing about it follows.
    void cancelCalibration();

    /// Recording (in the pipeline thread, where the recorder lives and
    /// writes): a new auto-named file in `folder` (made when missing) for
    /// the boards connected now; recordingStarted() or recordingStopped()
    /// with the reason it could not start follows.
    void startRecording(const QString &folder, const reloki::RecorderOptions &options = {});
    /// Closes the file cleanly; recordingStopped() follows.
    void stopRecording();
    /// A user marker with `note` in the running recording (none: ignored).
    void addRecordingMarker(const QString &note);

    /// A pan/tilt sweep (in the pipeline thread, one at a time): starts a
    /// recording to options.path (new, or continued when resuming: then
    /// the file's own plan and cells) and a SweepRun on options.slot in it.
    /// sweepProgress() follows a few times a second; sweepFailed() when it
    /// cannot start (a recording runs already, the file cannot be
    /// continued, another board's sweep) or ends on its own (the recording
    /// stopped, the board sweeps another grid).
    void startSweep(const reloki::SweepRunOptions &options);
    /// SweepRun::captureCell and pause of the running sweep.
    void captureSweepCell(std::uint32_t cell);
    void pauseSweep();
    /// Ends the sweep and closes its recording; sweepStopped() follows.
    void stopSweep();

    /// Replay: the recording's boards, one ReplayLink each, instead of live
    /// boards (call before adding any other board). replayOpened() and a
    /// boardAdded() per board, or replayFailed(), follow; it starts paused.
    void openReplay(const QString &path);
    /// Re-estimation of a replay: the station's recomputation for every
    /// recorded board uses these parameters over the recorded ones (set
    /// before openReplay; reloki-station --replay --config/--method).
    void setReplayOverrides(const reloki::ParameterValues &overrides) { m_replayOverrides = overrides; }
    /// And a direction-dependent correction around those estimates
    /// (reloki-station --replay --correction); set before openReplay.
    void setReplayCorrection(std::shared_ptr<const reloki::CorrectionTable> table)
    {
        m_replayCorrection = std::move(table);
    }
    /// The window's Estimator selector: every board, now and later.
    void setStationMethod(reloki::StationMethod method);
    /// A correction table opened: it corrects the boards it fits
    /// (Pipeline::addCorrection); clearCorrections ends every correction.
    void addCorrection(std::shared_ptr<const reloki::CorrectionTable> table);
    void clearCorrections();
    void playReplay();
    void pauseReplay();
    void seekReplay(qint64 hostUs);
    void stepReplay();
    void setReplaySpeed(double factor);
    void setReplayAsFastAsPossible(bool enabled);
    void setReplayLoop(bool enabled);

    /// Closes every board, quits the thread and waits at most `timeoutMs`.
    /// Never terminates the thread: when it does not finish in time it is
    /// left to the process exit and false is returned.
    bool shutdown(int timeoutMs = kShutdownTimeoutMs);
    bool isRunning() const;

signals:
    void boardAdded(int slot, const QString &description);
    void portsListed(const QList<reloki::SerialPortDescription> &ports);
    void parameterReadProgress(int slot, int received, int total);
    /// `values`: the last value the board reported for each parameter.
    void parametersRead(int slot, bool ok, const QString &error, const reloki::ParameterValues &values);
    /// ok: acknowledged and verified by read-back. `boardValue`: what the
    /// board last reported for the parameter (nullopt: nothing yet).
    void parameterWritten(int slot, const QString &name, bool ok, const QString &reason,
                          const std::optional<reloki::ParameterValue> &boardValue);
    /// save, reset or reboot: `request` is its message type name.
    void parameterCommandFinished(int slot, const QString &request, bool ok, const QString &reason);

    void calibrationProgress(const reloki::CalibrationProgress &progress);
    void calibrationFinished(int slot, const reloki::CalibrationResult &result);
    void calibrationFailed(int slot, const QString &reason);

    void recordingStarted(const QString &path);
    void sweepProgress(const reloki::SweepProgress &progress);
    void sweepFailed(const QString &reason);
    /// The sweep ended (stopSweep) and its file was closed.
    void sweepStopped(const QString &path);
    /// After each batch the recorder writes.
    void recordingStats(const reloki::RecorderStats &stats);
    /// The recording ended or did not start; `error` empty: stopped cleanly
    /// by the user. A write error stops it (the file keeps every batch
    /// written before) and the live boards go on.
    void recordingStopped(const QString &path, const reloki::RecorderStats &stats, const QString &error);

    /// Host times of the recording's first and last frame.
    void replayOpened(const QString &path, qint64 startUs, qint64 endUs);
    /// The file could not be replayed (missing, foreign, damaged midway).
    void replayFailed(const QString &message);
    void replayPositionChanged(qint64 positionUs);
    void replayPlayingChanged(bool playing);
    void replayFinished();

private:
    /// Runs `operation` on the slot's ParameterClient in the pipeline
    /// thread, or `noBoard` (in the GUI thread) when there is no such board.
    void withParameterClient(int slot, std::function<void(ParameterClient &)> operation, std::function<void()> noBoard);
    /// Pipeline thread only: the slot's client, made and wired on first use.
    ParameterClient *parameterClient(Pipeline *pipeline, int slot);
    /// Pipeline thread only: ends the recording tap and closes the file.
    void finishRecording(Pipeline *pipeline, const QString &reason, const QString &error);
    /// Starts the recorder on `path` (pipeline thread); nullopt on success,
    /// else why not (already logged, recordingStopped() emitted).
    std::optional<QString> beginRecording(Pipeline *pipeline, const QString &path, const RecorderOptions &options);
    /// Ends the running sweep (its open visit closed in the file).
    void endSweep();
    /// Pipeline thread only: ends the running calibration without a word.
    void endCalibration();
    /// Runs `control` on the replay clock in the pipeline thread (none open: nothing).
    void withReplay(std::function<void(ReplayClock &)> control);
    /// Queues `signal` to be emitted in this host's (the GUI) thread.
    void emitInGuiThread(std::function<void()> signal);

    StationState &m_state;
    QThread *m_thread = nullptr;
    Pipeline *m_pipeline = nullptr;
    bool m_shutDown = false;
    bool m_stoppedCleanly = false;
    ParameterValues m_replayOverrides; ///< GUI thread; copied into the pipeline thread by openReplay
    std::shared_ptr<const CorrectionTable> m_replayCorrection; ///< likewise (immutable, shared)
    // Touched only in the pipeline thread; the clients are the pipeline's
    // children and die with it.
    std::map<int, ParameterClient *> m_parameterClients;
    // Pipeline thread only, children of the pipeline.
    Recorder *m_recorder = nullptr;
    ReplayClock *m_replay = nullptr;
    CalibrationRun *m_calibration = nullptr;
    SweepRun *m_sweep = nullptr;
};

} // namespace reloki
