#pragma once

#include "CorrectionTable.h"
#include "EstimationSettings.h"
#include "SessionReader.h"

#include <QObject>
#include <QString>

#include <functional>
#include <memory>

namespace reloki {

class Pipeline;
class PipelineHost;
class ReplayClock;

/// Replay: the recording's boards, one ReplayLink each, instead of live
/// boards, driven by a ReplayClock in the pipeline thread; every control
/// is a queued call to it.
class ReplayService : public QObject {
    Q_OBJECT
public:
    ReplayService(PipelineHost &host, QObject *parent = nullptr);

    /// Re-estimation of a replay: the station's recomputation for every
    /// recorded board uses these parameters over the recorded ones (set
    /// before open; reloki-station --replay --config/--method).
    void setOverrides(const reloki::ParameterValues &overrides) { m_overrides = overrides; }
    /// And a direction-dependent correction around those estimates
    /// (reloki-station --replay --correction); set before open.
    void setCorrection(std::shared_ptr<const reloki::CorrectionTable> table) { m_correction = std::move(table); }

    /// Opens `path` (call before adding any other board): opened() and the
    /// host's boardAdded() per board, or failed(), follow; it starts paused.
    void open(const QString &path);
    void play();
    void pause();
    void seek(qint64 hostUs);
    void step();
    void setSpeed(double factor);
    void setAsFastAsPossible(bool enabled);
    void setLoop(bool enabled);

signals:
    /// Host times of the recording's first and last frame.
    void opened(const QString &path, qint64 startUs, qint64 endUs);
    /// The recording's markers in host-time order (after opened()). Each
    /// is also logged as the replay passes it.
    void markersRead(const std::vector<reloki::SessionMarker> &markers);
    /// The file could not be replayed (missing, foreign, damaged midway).
    void failed(const QString &message);
    void positionChanged(qint64 positionUs);
    void playingChanged(bool playing);
    void finished();

private:
    /// Pipeline thread: the clock made, wired and its boards added.
    void openInPipeline(Pipeline &pipeline, const QString &path, const ParameterValues &overrides,
                        const std::shared_ptr<const CorrectionTable> &correction);
    /// Pipeline thread: reads the markers, hands them to the GUI thread
    /// and logs each as the clock passes it.
    void followMarkers(Pipeline &pipeline, ReplayClock &clock);
    /// Runs `control` on the clock in the pipeline thread (none open: nothing).
    void withClock(std::function<void(ReplayClock &)> control);

    PipelineHost &m_host;
    ParameterValues m_overrides;                         ///< GUI thread; copied into the pipeline thread by open
    std::shared_ptr<const CorrectionTable> m_correction; ///< likewise (immutable, shared)
    ReplayClock *m_clock = nullptr;                      ///< pipeline thread only, a child of the pipeline
};

} // namespace reloki
