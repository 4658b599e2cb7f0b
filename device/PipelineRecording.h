#pragma once

#include "Pipeline.h"
#include "Recorder.h"
#include "StationState.h"

#include <QObject>
#include <QString>

#include <memory>
#include <optional>

namespace reloki {

class Link;

/// Why a recording could not start.
struct RecordingRefusal {
    QString problem;
    /// The file is there and starting with overwrite would replace it.
    bool overwriteWouldReplace = false;
};

/// A pipeline of its own whose every frame and sample goes to one session
/// file from start to finish: what `reloki record` and `reloki sweep` run.
/// The owner adds the boards, ends it (on a stop, a duration, the end of a
/// sweep, or failed()) and says what the file holds.
class PipelineRecording : public QObject {
    Q_OBJECT
public:
    explicit PipelineRecording(QObject *parent = nullptr);
    ~PipelineRecording() override;

    /// Creates the file and taps the pipeline; else why not.
    std::optional<RecordingRefusal> start(const QString &path, const RecorderOptions &options);
    /// A board on `link`; its session's errors and warnings come out of
    /// boardProblem(). Returns its slot.
    int addBoard(std::unique_ptr<Link> link);
    /// Ends once: stops the recording with `reason` (empty: it failed, and
    /// the file is left as the last batch made it), then closes the boards.
    /// True when the file was closed cleanly.
    bool finish(const QString &reason);

    Pipeline &pipeline() { return m_pipeline; }
    RecorderStats stats() const { return m_recorder.stats(); }

signals:
    /// A board's error or warning; the recording goes on.
    void boardProblem(const QString &message);
    /// The recording failed; finish(QString()) ends it.
    void failed(const QString &message);

private:
    StationState m_state;
    Pipeline m_pipeline{m_state};
    Recorder m_recorder;
    bool m_finished = false;
    bool m_closed = false;
};

} // namespace reloki
