#include "PipelineRecording.h"

#include "Link.h"

namespace reloki {

PipelineRecording::PipelineRecording(QObject *parent) : QObject(parent)
{
    connect(&m_recorder, &Recorder::failed, this, &PipelineRecording::failed);
}

PipelineRecording::~PipelineRecording() { finish(QString()); }

std::optional<RecordingRefusal> PipelineRecording::start(const QString &path, const RecorderOptions &options)
{
    if (std::optional<QString> problem = m_recorder.start(path, options))
        return RecordingRefusal{std::move(*problem), !options.overwrite && Recorder::canReplace(path)};
    m_pipeline.setRecorder(&m_recorder);
    return std::nullopt;
}

int PipelineRecording::addBoard(std::unique_ptr<Link> link)
{
    const int slot = m_pipeline.addBoard(std::move(link));
    BoardSession &session = m_pipeline.session(slot);
    connect(&session, &BoardSession::errorOccurred, this, &PipelineRecording::boardProblem);
    connect(&session, &BoardSession::warning, this, &PipelineRecording::boardProblem);
    return slot;
}

bool PipelineRecording::finish(const QString &reason)
{
    if (m_finished)
        return m_closed;
    m_finished = true;
    m_pipeline.setRecorder(nullptr);
    m_closed = !reason.isEmpty() && m_recorder.stop(reason);
    m_pipeline.closeAll();
    return m_closed;
}

} // namespace reloki
