#pragma once

#include "CorrectionTable.h"
#include "EstimationSettings.h"
#include "Pipeline.h"
#include "ReplayLink.h"
#include "RunLimit.h"
#include "SessionReader.h"
#include "StationState.h"

#include <QElapsedTimer>
#include <QObject>
#include <QString>

#include <atomic>
#include <map>
#include <memory>
#include <optional>

namespace reloki {

/// How a recording is re-estimated as it replays.
struct PipelineReplayOptions {
    std::optional<double> speed; ///< nullopt: as fast as possible
    /// Parameters that win over the recorded boards' own.
    ParameterValues overrides;
    std::shared_ptr<const CorrectionTable> correction; ///< nullptr: none
    /// The swarm frame recomputed as the recording plays (Pipeline::setSwarm).
    std::optional<SwarmFeedSettings> swarm;
};

/// A board whose estimator could not take what it was given.
struct BoardRefusal {
    int slot = 0;
    QString board; ///< its name for a message (recordedBoardName)
    QString problem;
};

/// A recording's boards through a pipeline of their own, with no window:
/// what `reloki replay` and `reloki swarm FILE.db` run. It delivers every
/// station estimate with its board's id, and every swarm update when asked
/// (the last one, of the estimates after the last update, before
/// finished()), and ends once: at the end of the recording, on a stop
/// request, when the file fails midway or when the correction does not fit
/// a board. The owner writes the estimates and says what was replayed.
class PipelineReplay : public QObject {
    Q_OBJECT
public:
    PipelineReplay(std::unique_ptr<ReplayClock> clock, const std::atomic<bool> &stopRequested,
                   QObject *parent = nullptr);

    /// Adds the boards; else the board whose estimator refused the
    /// overrides.
    std::optional<BoardRefusal> addBoards(const PipelineReplayOptions &options);
    /// Plays them (a file that fails as it starts fails at once).
    void play();

    const ReplayClock &clock() const { return *m_clock; }
    /// The swarm frame's feed (what it took in), or nullptr without one.
    const SwarmFeed *swarm() const { return m_pipeline.swarm(); }
    /// Seconds of the recording replayed, in doubles: a damaged file's
    /// times may lie at the ends of their range.
    double replayedS() const;
    /// Seconds of wall time since play().
    double wallS() const { return static_cast<double>(m_wall.nsecsElapsed()) / 1e9; }

signals:
    void estimate(const reloki::NeighbourSample &sample, int boardId);
    void swarmUpdated(const std::vector<reloki::SwarmPose> &poses);
    /// A board's error; the replay goes on.
    void boardProblem(const QString &message);
    /// Reading the file failed midway; the replay has ended.
    void failed(const QString &message);
    /// The correction does not fit a board (`board` names it: "board 7");
    /// the replay has ended.
    void correctionDoesNotFit(const QString &board, const QString &problem);
    /// The whole recording was replayed, or a stop was requested.
    void finished();

private:
    void onSample(const NeighbourSample &sample);
    /// Ends once; false when it had ended already.
    bool end();
    /// Ends once, the swarm's last update first, and says it has finished.
    void finish();

    std::unique_ptr<ReplayClock> m_clock;
    std::map<int, SessionBoard> m_recordedBoards; ///< by the pipeline's slot
    StationState m_state;
    Pipeline m_pipeline{m_state};
    RunLimit m_stopLimit; ///< a stop request only: the recording's end is the clock's
    QElapsedTimer m_wall;
    bool m_ended = false;
};

} // namespace reloki
