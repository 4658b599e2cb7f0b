#include "CalibrationService.h"

#include "ParameterService.h"
#include "Pipeline.h"
#include "PipelineHost.h"

#include <QPointer>

#include <utility>

namespace reloki {

CalibrationService::CalibrationService(PipelineHost &host, ParameterService &parameters, QObject *parent)
    : QObject(parent), m_host(host), m_parameters(parameters)
{}

void CalibrationService::start(int slot, const CalibrationCollectorOptions &options)
{
    const bool queued = m_host.inPipeline([this, slot, options](Pipeline &pipeline) {
        end();
        if (slot < 0 || slot >= pipeline.boardCount()) {
            PipelineHost::toGui(this, [this, slot] { emit failed(slot, noBoardIn(m_host.state(), slot)); });
            return;
        }
        auto *run = new CalibrationRun(slot, pipeline.session(slot), pipeline.estimator(slot), options, &pipeline);
        m_run = run;
        connect(&pipeline, &Pipeline::sampleAdded, run, &CalibrationRun::addSample);
        connect(run, &CalibrationRun::progressed, &pipeline, [this](const CalibrationProgress &progress) {
            PipelineHost::toGui(this, [this, progress] { emit progressed(progress); });
        });
        connect(run, &CalibrationRun::finished, &pipeline, [this, slot, run](const CalibrationResult &result) {
            if (m_run == run)
                end();
            PipelineHost::toGui(this, [this, slot, result] { emit finished(slot, result); });
        });
        connect(run, &CalibrationRun::failed, &pipeline, [this, slot, run](const QString &reason) {
            if (m_run == run)
                end();
            PipelineHost::toGui(this, [this, slot, reason] { emit failed(slot, reason); });
        });
        // The parameters first, as `reloki calibrate` does: the biases and
        // range offset in force are the "before" of the result. A run ended
        // meanwhile (cancelled, replaced) is deleted later, never started.
        m_parameters.readInPipeline(
            pipeline, slot, [this, run = QPointer<CalibrationRun>(run)](const ParameterReply &reply) {
                if (!run || m_run != run)
                    return;
                if (!reply.ok) {
                    run->fail(tr("could not read the board's parameters: %1").arg(reply.reason));
                    return;
                }
                run->start(reply.values);
            });
    });
    if (!queued)
        emit failed(slot, noBoardIn(m_host.state(), slot));
}

void CalibrationService::cancel()
{
    m_host.inPipeline([this](Pipeline &) { end(); });
}

void CalibrationService::end()
{
    CalibrationRun *run = std::exchange(m_run, nullptr);
    if (!run)
        return;
    // It may be inside one of its own signals.
    disconnect(run, nullptr, nullptr, nullptr);
    run->deleteLater();
}

} // namespace reloki
