#pragma once

#include "PipelineRecording.h"
#include "ScenarioConfig.h"

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace reloki {
struct BoardFrame;
}

namespace reloki::sim {

class SimLink;

/// How far a simulated sweep is.
struct SimulatedSweepProgress {
    /// Cells whose readings are all in: a cell is done once the next one
    /// has started, and every cell once the sweep has finished.
    std::size_t cellsDone = 0;
    std::size_t cellCount = 0;
    std::uint64_t readings = 0;       ///< the rig board's RPP reports
    std::uint64_t withoutBearing = 0; ///< those without the board's own bearing
    std::uint64_t simTimeUs = 0;
    qint64 wallMs = 0;

    /// Wall seconds left at the pace so far: 0 once every cell is done,
    /// nullopt before the first.
    std::optional<double> secondsLeft() const;
};

/// How a simulated sweep ended.
struct SimulatedSweepOutcome : SimulatedSweepProgress {
    bool complete = false; ///< every cell swept and the file closed
    bool closed = false;   ///< the file was closed cleanly
    quint64 framesWritten = 0;
};

/// The sweep scenario's whole pan/tilt sweep (the receiver on the rig, one
/// source) recorded as fast as the computer allows: the boards are stepped
/// (SimLink::advanceTo), their frames go through the pipeline into the
/// recording and carry the host times of a sweep that ran in real time.
/// After the last cell the boards run a while longer, so the file holds the
/// board's "sweep finished" line and a last health report. What
/// `reloki sweep --simulate` runs.
class SimulatedSweepRecording : public QObject {
    Q_OBJECT
public:
    /// The simulated world's clock advances this much per step; a step's
    /// frames share one host time, as the bytes of one port read do.
    static constexpr std::uint64_t kStepUs = 20'000;
    /// Steps per event-loop turn, so the recorder's and the sessions'
    /// events keep being served.
    static constexpr int kStepsPerTurn = 200;
    /// Frames handed to the recorder but not yet written beyond which the
    /// simulation waits for the disk (the recorder's queue is bounded).
    static constexpr quint64 kMaxUnwrittenFrames = 40'000;
    static constexpr std::uint64_t kRunOutUs = 2'000'000;
    static constexpr qint64 kProgressIntervalMs = 500;

    /// `stopRequested` (a signal handler's flag) ends the sweep early, as
    /// stop() does; it is looked at every turn of the event loop.
    SimulatedSweepRecording(const ScenarioConfig &scenario, const std::atomic<bool> &stopRequested,
                            QObject *parent = nullptr);
    ~SimulatedSweepRecording() override;

    /// Creates the file, adds the boards (the rig's receiver first) and
    /// starts stepping; else why the file could not be created.
    std::optional<RecordingRefusal> start(const QString &path, const RecorderOptions &options);

signals:
    /// A board's error or warning; the sweep goes on.
    void boardProblem(const QString &message);
    /// The recording failed; finished() follows.
    void recordingFailed(const QString &message);
    /// At most every kProgressIntervalMs, and once more when every cell is done.
    void progressed(const reloki::sim::SimulatedSweepProgress &progress);
    /// Once: the sweep finished, was stopped or its recording failed.
    void finished(const reloki::sim::SimulatedSweepOutcome &outcome);

private:
    void countFrame(int slot, const BoardFrame &frame);
    void runSteps();
    SimulatedSweepProgress progress(bool last) const;
    void reportProgress(bool last);
    /// `reason` empty: the recording failed.
    void finish(const QString &reason);

    ScenarioConfig m_scenario;
    const std::atomic<bool> &m_stopRequested;
    const std::size_t m_cellCount;
    PipelineRecording m_recording;
    std::vector<SimLink *> m_links; ///< owned by the pipeline's sessions
    QTimer m_stepTimer;
    QElapsedTimer m_wall;
    std::uint64_t m_simTimeUs = 0;
    std::optional<std::uint64_t> m_finishedAtUs;
    qint64 m_lastProgressMs = 0;
    quint64 m_framesSeen = 0;
    std::size_t m_cellsStarted = 0;
    std::uint64_t m_readings = 0;
    std::uint64_t m_withoutBearing = 0;
    bool m_finished = false;
};

} // namespace reloki::sim

Q_DECLARE_METATYPE(reloki::sim::SimulatedSweepProgress)
Q_DECLARE_METATYPE(reloki::sim::SimulatedSweepOutcome)
