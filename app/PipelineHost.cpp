#include "PipelineHost.h"

#include "Pipeline.h"
#include "StationState.h"

#include <QDeadlineTimer>
#include <QLoggingCategory>
#include <QThread>

#include <functional>

Q_LOGGING_CATEGORY(lcStation, "reloki.station")

namespace reloki {

PipelineHost::PipelineHost(StationState &state, QObject *parent)
    : QObject(parent), m_thread(new QThread), m_pipeline(new Pipeline(state))
{
    m_thread->setObjectName(QStringLiteral("pipeline"));
    m_pipeline->moveToThread(m_thread);
    m_thread->start();
}

PipelineHost::~PipelineHost()
{
    shutdown();
}

void PipelineHost::addLink(std::function<std::unique_ptr<Link>()> makeLink)
{
    if (m_shutDown)
        return;
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline, [this, pipeline, makeLink = std::move(makeLink)] {
        std::unique_ptr<Link> link = makeLink();
        const QString description = link->description();
        const int slot = pipeline->addBoard(std::move(link));
        // Back into the GUI thread; dropped if this host is gone by then.
        QMetaObject::invokeMethod(this, [this, slot, description] { emit boardAdded(slot, description); });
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
    if (m_shutDown)
        return;
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline, [pipeline, slot] {
        if (slot >= 0 && slot < pipeline->boardCount())
            pipeline->session(slot).close();
    });
}

void PipelineHost::listPorts()
{
    if (m_shutDown)
        return;
    // Enumerating reads sysfs and udev: not for the GUI thread.
    QMetaObject::invokeMethod(m_pipeline, [this] {
        const QList<SerialPortDescription> ports = availableSerialPorts();
        QMetaObject::invokeMethod(this, [this, ports] { emit portsListed(ports); });
    });
}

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
    QMetaObject::invokeMethod(pipeline, [pipeline, thread] {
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

bool PipelineHost::isRunning() const
{
    return m_thread && m_thread->isRunning();
}

} // namespace reloki
