#include "RecordingService.h"

#include "HostClock.h"
#include "Pipeline.h"
#include "PipelineHost.h"
#include "SessionFileName.h"
#include "StationState.h"

#include <QDir>

#include <vector>

namespace reloki {

RecordingService::RecordingService(PipelineHost &host, QObject *parent) : QObject(parent), m_host(host)
{
    // A recording still running is closed cleanly before its boards go.
    host.atShutdown([this](Pipeline &pipeline) {
        if (m_recorder) {
            pipeline.setRecorder(nullptr);
            m_recorder->stop(QStringLiteral("user"));
        }
    });
}

void RecordingService::start(const QString &folder, const RecorderOptions &options)
{
    m_host.inPipeline([this, folder, options](Pipeline &pipeline) {
        if (m_recorder)
            return;
        if (!QDir().mkpath(folder)) {
            const QString error = tr("cannot create the recording folder %1").arg(folder);
            m_host.state().addLog(StationLogEntry{hostTimeUs(), -1, proto::Severity::Error, error});
            PipelineHost::toGui(this, [this, error] { emit stopped(QString(), RecorderStats{}, error); });
            return;
        }
        std::vector<std::uint16_t> boardIds;
        for (int slot = 0; slot < pipeline.boardCount(); ++slot) {
            if (const auto &info = pipeline.session(slot).boardInfo())
                boardIds.push_back(info->boardId);
        }
        beginInPipeline(pipeline, sessionFileName(folder, boardIds), options);
    });
}

std::optional<QString> RecordingService::beginInPipeline(Pipeline &pipeline, const QString &path,
                                                         const RecorderOptions &options)
{
    auto *recorder = new Recorder(&pipeline);
    if (std::optional<QString> problem = recorder->start(path, options)) {
        delete recorder;
        m_host.state().addLog(StationLogEntry{hostTimeUs(), -1, proto::Severity::Error, *problem});
        PipelineHost::toGui(this, [this, path, error = *problem] { emit stopped(path, RecorderStats{}, error); });
        return problem;
    }
    // A write error has stopped the recorder already; only the tap and
    // the object are left to end.
    connect(recorder, &Recorder::failed, &pipeline,
            [this, &pipeline](const QString &message) { finishInPipeline(pipeline, QString(), message); });
    connect(recorder, &Recorder::statsChanged, &pipeline, [this](const RecorderStats &stats) {
        PipelineHost::toGui(this, [this, stats] { emit statsChanged(stats); });
    });
    m_recorder = recorder;
    pipeline.setRecorder(recorder);
    m_host.state().addLog(
        StationLogEntry{hostTimeUs(), -1, proto::Severity::Info,
                        (options.append ? tr("recording to %1 (continued)") : tr("recording to %1")).arg(path)});
    PipelineHost::toGui(this, [this, path] { emit started(path); });
    return std::nullopt;
}

void RecordingService::finishInPipeline(Pipeline &pipeline, const QString &reason, const QString &error)
{
    Recorder *recorder = m_recorder;
    if (!recorder)
        return;
    if (m_closing)
        m_closing(reason, error);
    m_recorder = nullptr;
    pipeline.setRecorder(nullptr);
    QString failure = error;
    if (!reason.isEmpty()) {
        // stop() reports a failed last batch through failed(), synchronously.
        disconnect(recorder, &Recorder::failed, &pipeline, nullptr);
        connect(recorder, &Recorder::failed, &pipeline, [&failure](const QString &message) { failure = message; });
        if (!recorder->stop(reason) && failure.isEmpty())
            failure = tr("the recording %1 was not closed cleanly").arg(recorder->path());
        // Nothing may reach `failure` once this returns.
        disconnect(recorder, &Recorder::failed, &pipeline, nullptr);
    }
    const RecorderStats stats = recorder->stats();
    const QString path = recorder->path();
    recorder->deleteLater();
    m_host.state().addLog(StationLogEntry{
        hostTimeUs(), -1, failure.isEmpty() ? proto::Severity::Info : proto::Severity::Error,
        failure.isEmpty() ? tr("recording %1 closed").arg(path) : tr("recording stopped: %1").arg(failure)});
    PipelineHost::toGui(this, [this, path, stats, failure] { emit stopped(path, stats, failure); });
}

void RecordingService::stop()
{
    m_host.inPipeline([this](Pipeline &pipeline) { finishInPipeline(pipeline, QStringLiteral("user"), QString()); });
}

void RecordingService::addMarker(const QString &note)
{
    m_host.inPipeline([this, note](Pipeline &) {
        if (m_recorder)
            m_recorder->addMarker(note);
    });
}

} // namespace reloki
