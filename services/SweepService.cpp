#include "SweepService.h"

#include "ParameterService.h"
#include "Pipeline.h"
#include "PipelineHost.h"
#include "RecordingService.h"
#include "SessionReader.h"
#include "SessionSweep.h"

#include <map>
#include <memory>
#include <utility>

namespace reloki {

SweepService::SweepService(PipelineHost &host, RecordingService &recording, QObject *parent)
    : QObject(parent), m_host(host), m_recording(recording)
{
    // The sweep lives in its recording's file: it ends with it.
    recording.setClosingHandler([this](const QString &reason, const QString &error) {
        if (!m_run)
            return;
        end();
        if (!reason.isEmpty() || !error.isEmpty())
            PipelineHost::toGui(this, [this, error] {
                emit failed(error.isEmpty() ? tr("the sweep's recording was stopped")
                                            : tr("the sweep's recording stopped: %1").arg(error));
            });
    });
    host.atShutdown([this](Pipeline &) { end(); });
}

void SweepService::start(const SweepRunOptions &options)
{
    if (!m_host.inPipeline([this, options](Pipeline &pipeline) { startInPipeline(pipeline, options); }))
        emit failed(noBoardIn(m_host.state(), options.slot));
}

void SweepService::startInPipeline(Pipeline &pipeline, const SweepRunOptions &requested)
{
    const auto refuse = [this](const QString &reason) {
        PipelineHost::toGui(this, [this, reason] { emit failed(reason); });
    };
    if (m_run)
        return refuse(tr("a sweep is running already"));
    if (const Recorder *recorder = m_recording.recorderInPipeline())
        return refuse(tr("a recording is running (%1): stop it first, the sweep records its own session file")
                          .arg(recorder->path()));
    if (requested.slot < 0 || requested.slot >= pipeline.boardCount())
        return refuse(noBoardIn(m_host.state(), requested.slot));
    BoardSession &session = pipeline.session(requested.slot);
    SweepRunOptions options = requested;
    std::map<std::uint32_t, std::size_t> recorded;
    if (options.resume) {
        // What the file holds decides: its plan, its board, its cells.
        Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(options.path);
        if (!reader)
            return refuse(QString::fromStdString(reader.error()));
        Result<RecordedSweepProgress> earlier = readSweepProgress(**reader);
        if (!earlier)
            return refuse(QString::fromStdString(earlier.error()));
        const std::optional<proto::BoardInfo> &info = session.boardInfo();
        if (earlier->boardId && (!info || info->boardId != *earlier->boardId))
            return refuse(tr("%1 holds the sweep of board %2; the board chosen is %3")
                              .arg(options.path)
                              .arg(*earlier->boardId)
                              .arg(info ? QString::number(info->boardId) : tr("not yet known")));
        options.grid = earlier->grid;
        options.source = earlier->source;
        recorded = earlier->readingsByCell;
    } else if (const std::optional<std::string> problem = options.grid.problem()) {
        return refuse(tr("the sweep's grid: %1").arg(QString::fromStdString(*problem)));
    } else if (const std::optional<proto::BoardInfo> &info = session.boardInfo();
               options.source && (!info || info->boardId != options.source->boardId)) {
        return refuse(tr("board %1 was chosen, but its connection now holds %2: choose the board again")
                          .arg(options.source->boardId)
                          .arg(info ? tr("board %1").arg(info->boardId) : tr("a board not yet known")));
    }
    RecorderOptions recorderOptions;
    recorderOptions.append = options.resume;
    if (const std::optional<QString> problem = m_recording.beginInPipeline(pipeline, options.path, recorderOptions))
        return refuse(*problem);
    auto *run = new SweepRun(options, session, *m_recording.recorderInPipeline(), std::move(recorded), &pipeline);
    m_run = run;
    connect(&pipeline, &Pipeline::sampleAdded, run, &SweepRun::addSample);
    connect(run, &SweepRun::progressed, &pipeline, [this](const SweepProgress &progress) {
        PipelineHost::toGui(this, [this, progress] { emit progressed(progress); });
    });
    connect(run, &SweepRun::failed, &pipeline, [this, run](const QString &reason) {
        if (m_run == run)
            end();
        PipelineHost::toGui(this, [this, reason] { emit failed(reason); });
    });
    run->start();
}

void SweepService::captureCell(std::uint32_t cell)
{
    m_host.inPipeline([this, cell](Pipeline &) {
        if (m_run)
            m_run->captureCell(cell);
    });
}

void SweepService::pause()
{
    m_host.inPipeline([this](Pipeline &) {
        if (m_run)
            m_run->pause();
    });
}

void SweepService::stop()
{
    m_host.inPipeline([this](Pipeline &pipeline) {
        if (!m_run)
            return;
        const Recorder *recorder = m_recording.recorderInPipeline();
        const QString path = recorder ? recorder->path() : QString();
        end();
        m_recording.finishInPipeline(pipeline, QStringLiteral("user"), QString());
        PipelineHost::toGui(this, [this, path] { emit stopped(path); });
    });
}

void SweepService::end()
{
    SweepRun *run = std::exchange(m_run, nullptr);
    if (!run)
        return;
    run->finish();
    // It may be inside one of its own signals.
    disconnect(run, nullptr, nullptr, nullptr);
    run->deleteLater();
}

} // namespace reloki
