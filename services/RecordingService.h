#pragma once

#include "Recorder.h"

#include <QObject>
#include <QString>

#include <functional>
#include <optional>

namespace reloki {

class Pipeline;
class PipelineHost;

/// Recording from the window, in the pipeline thread where the recorder
/// lives and writes; one at a time (a sweep's recording counts).
class RecordingService : public QObject {
    Q_OBJECT
public:
    RecordingService(PipelineHost &host, QObject *parent = nullptr);

    /// A new auto-named file in `folder` (made when missing) for the boards
    /// connected now; started() or stopped() with the reason it could not
    /// start follows. Ignored while a recording runs.
    void start(const QString &folder, const reloki::RecorderOptions &options = {});
    /// Closes the file cleanly; stopped() follows.
    void stop();
    /// A user marker with `note` in the running recording (none: ignored).
    void addMarker(const QString &note);

    // ---- pipeline thread only (another service's recording: a sweep's) ----
    /// Starts the recorder on `path`; nullopt on success, else why not
    /// (already logged, stopped() emitted).
    std::optional<QString> beginInPipeline(Pipeline &pipeline, const QString &path, const RecorderOptions &options);
    /// Ends the recording tap and closes the file; `reason` empty: it ended
    /// on its own (`error`), the recorder stopped already.
    void finishInPipeline(Pipeline &pipeline, const QString &reason, const QString &error);
    /// The running recorder, or null.
    Recorder *recorderInPipeline() const { return m_recorder; }
    /// Runs, in the pipeline thread, as a recording starts to close (what
    /// lives in the file ends with it); one observer.
    void setClosingHandler(std::function<void(const QString &reason, const QString &error)> handler)
    {
        m_closing = std::move(handler);
    }

signals:
    void started(const QString &path);
    /// After each batch the recorder writes.
    void statsChanged(const reloki::RecorderStats &stats);
    /// The recording ended or did not start; `error` empty: stopped cleanly
    /// by the user. A write error stops it (the file keeps every batch
    /// written before) and the live boards go on.
    void stopped(const QString &path, const reloki::RecorderStats &stats, const QString &error);

private:
    PipelineHost &m_host;
    // Pipeline thread only; the recorder is a child of the pipeline.
    Recorder *m_recorder = nullptr;
    std::function<void(const QString &, const QString &)> m_closing;
};

} // namespace reloki
