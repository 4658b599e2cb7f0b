#pragma once

#include "SweepRun.h"

#include <QObject>
#include <QString>

#include <cstdint>

namespace reloki {

class Pipeline;
class PipelineHost;
class RecordingService;

/// A pan/tilt sweep from the window, in the pipeline thread, one at a
/// time. It records its own session file, so it does not start while a
/// recording runs, and ends when its recording does. Resuming continues a
/// file: the file's own plan and cells, and only for the board it holds.
class SweepService : public QObject {
    Q_OBJECT
public:
    SweepService(PipelineHost &host, RecordingService &recording, QObject *parent = nullptr);

    /// Starts a recording to options.path (new, or continued when resuming:
    /// the file's grid and source) and a SweepRun on options.slot in it.
    /// progressed() follows a few times a second; failed() when it cannot
    /// start (a recording runs already, the file cannot be continued,
    /// another board's sweep, the source's board no longer on the slot) or
    /// ends on its own (the recording stopped, the board sweeps another grid).
    void start(const reloki::SweepRunOptions &options);
    /// SweepRun::captureCell and pause of the running sweep.
    void captureCell(std::uint32_t cell);
    void pause();
    /// Ends the sweep and closes its recording; stopped() follows.
    void stop();

signals:
    void progressed(const reloki::SweepProgress &progress);
    void failed(const QString &reason);
    /// The sweep ended (stop) and its file was closed.
    void stopped(const QString &path);

private:
    /// Pipeline thread: why `requested` cannot start now, else its run made.
    void startInPipeline(Pipeline &pipeline, const SweepRunOptions &requested);
    /// Pipeline thread: ends the running sweep (its open visit closed in the file).
    void end();

    PipelineHost &m_host;
    RecordingService &m_recording;
    SweepRun *m_run = nullptr; ///< pipeline thread only, a child of the pipeline
};

} // namespace reloki
