#include "PipelineHost.h"

#include "CalibrationService.h"
#include "ConformanceService.h"
#include "EstimationService.h"
#include "ParameterService.h"
#include "Pipeline.h"
#include "RecordingService.h"
#include "ReplayService.h"
#include "StationState.h"
#include "SweepService.h"

#include <QDeadlineTimer>
#include <QLoggingCategory>
#include <QThread>

#include <utility>

Q_LOGGING_CATEGORY(lcStation, "reloki.station")

namespace reloki {

PipelineHost::PipelineHost(StationState &state, QObject *parent)
    : QObject(parent), m_state(state), m_thread(new QThread), m_pipeline(new Pipeline(state))
{
    m_thread->setObjectName(QStringLiteral("pipeline"));
    m_pipeline->moveToThread(m_thread);
    m_thread->start();
    m_parameters = new ParameterService(*this, this);
    m_calibration = new CalibrationService(*this, *m_parameters, this);
    m_conformance = new ConformanceService(*this, this);
    m_recording = new RecordingService(*this, this);
    m_sweep = new SweepService(*this, *m_recording, this);
    m_replay = new ReplayService(*this, this);
    m_estimation = new EstimationService(*this, this);
    connect(m_sweep, &SweepService::stopped, this, &PipelineHost::sweepStopped);
}

PipelineHost::~PipelineHost() { shutdown(); }

bool PipelineHost::inPipeline(std::function<void(Pipeline &)> call)
{
    if (m_shutDown)
        return false;
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline, [pipeline, call = std::move(call)] { call(*pipeline); });
    return true;
}

void PipelineHost::toGui(QObject *receiver, std::function<void()> call)
{
    QMetaObject::invokeMethod(receiver, std::move(call));
}

void PipelineHost::atShutdown(std::function<void(Pipeline &)> call) { m_atShutdown.push_back(std::move(call)); }

void PipelineHost::addLink(std::function<std::unique_ptr<Link>()> makeLink)
{
    inPipeline([this, makeLink = std::move(makeLink)](Pipeline &pipeline) {
        std::unique_ptr<Link> link = makeLink();
        const QString description = link->description();
        const int slot = pipeline.addBoard(std::move(link));
        toGui(this, [this, slot, description] { emit boardAdded(slot, description); });
    });
}

void PipelineHost::addSimulatedBoard(const sim::SimLinkSettings &settings)
{
    addLink([settings] { return std::make_unique<sim::SimLink>(settings); });
}

void PipelineHost::addSerialBoard(const SerialLinkSettings &settings)
{
    addLink([settings] { return std::make_unique<SerialLink>(settings); });
}

void PipelineHost::closeBoard(int slot)
{
    inPipeline([slot](Pipeline &pipeline) {
        if (slot >= 0 && slot < pipeline.boardCount())
            pipeline.session(slot).close();
    });
}

void PipelineHost::moveBoard(int slot, const QString &port)
{
    inPipeline([slot, port](Pipeline &pipeline) { pipeline.moveBoard(slot, port); });
}

void PipelineHost::listPorts()
{
    // Enumerating reads sysfs and udev: not for the GUI thread.
    inPipeline([this](Pipeline &) {
        const QList<SerialPortDescription> ports = availableSerialPorts();
        toGui(this, [this, ports] { emit portsListed(ports); });
    });
}

void PipelineHost::readParameters(int slot)
{
    m_parameters->board(slot).readAll(this, [this, slot](const ParameterReply &reply) {
        emit parametersRead(slot, reply.ok, reply.reason, reply.values);
    });
}

void PipelineHost::setReplayOverrides(const ParameterValues &overrides) { m_replay->setOverrides(overrides); }

bool PipelineHost::shutdown(int timeoutMs)
{
    if (m_shutDown)
        return m_stoppedCleanly;
    m_shutDown = true;
    Pipeline *pipeline = m_pipeline;
    m_pipeline = nullptr;
    // The pipeline and its sessions die in their own thread, where their
    // timers live; every link's close() is bounded.
    // quit() comes from inside: an event loop told to quit from outside
    // may stop before running what was posted to it.
    QThread *thread = m_thread;
    QMetaObject::invokeMethod(pipeline, [pipeline, thread, atShutdown = std::move(m_atShutdown)] {
        // What the services run (a recording) ends cleanly before its boards go.
        for (auto call = atShutdown.rbegin(); call != atShutdown.rend(); ++call)
            (*call)(*pipeline);
        pipeline->closeAll();
        delete pipeline;
        thread->quit();
    });
    if (m_thread->wait(QDeadlineTimer(timeoutMs))) {
        delete m_thread;
        m_thread = nullptr;
        m_stoppedCleanly = true;
        return true;
    }
    // Destroying a running QThread aborts the process, and terminate() can
    // leave locks held; the thread is left to the process exit instead.
    qCWarning(lcStation) << "the pipeline thread did not stop within" << timeoutMs << "ms; leaving it";
    m_thread = nullptr;
    return false;
}

bool PipelineHost::isRunning() const { return m_thread && m_thread->isRunning(); }

} // namespace reloki
