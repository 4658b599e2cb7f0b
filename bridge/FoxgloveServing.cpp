#include "FoxgloveServing.h"

#include "FoxglovePipelineServer.h"
#include "HostClock.h"
#include "Pipeline.h"
#include "StationState.h"

namespace reloki {

namespace {

/// Ends the server of `running`, in the pipeline's thread.
void closeRunning(QPointer<FoxglovePipelineServer> &running)
{
    if (!running)
        return;
    running->close();
    delete running.data();
    running = nullptr;
}

} // namespace

FoxgloveServing::FoxgloveServing(InPipeline inPipeline, StationState &state, const QString &name, QObject *parent)
    : QObject(parent), m_inPipeline(std::move(inPipeline)), m_state(state), m_name(name),
      m_running(std::make_shared<QPointer<FoxglovePipelineServer>>())
{}

FoxgloveServing::~FoxgloveServing()
{
    m_inPipeline([running = m_running](Pipeline &) { closeRunning(*running); });
}

QString FoxgloveServing::url(const FoxgloveAddress &address) { return QStringLiteral("ws://") + address.text(); }

void FoxgloveServing::start(const FoxgloveAddress &address)
{
    const QPointer<FoxgloveServing> self(this);
    m_inPipeline([self, address, running = m_running, state = &m_state, name = m_name](Pipeline &pipeline) {
        closeRunning(*running);
        // A child of the pipeline: it goes with the pipeline at shutdown.
        auto *server = new FoxglovePipelineServer(pipeline, name, &pipeline);
        if (!server->listen(address)) {
            const QString error = server->errorString();
            delete server;
            state->addLog(StationLogEntry{hostTimeUs(), -1, proto::Severity::Error, error});
            QMetaObject::invokeMethod(self, [self, error] {
                if (!self)
                    return;
                self->m_serving = false;
                emit self->failed(error);
            });
            return;
        }
        *running = server;
        const QString url = FoxgloveServing::url(address);
        const QString warning = address.exposureWarning();
        state->addLog(StationLogEntry{hostTimeUs(), -1, proto::Severity::Info,
                                      QStringLiteral("serving Foxglove on %1").arg(url)});
        if (!warning.isEmpty())
            state->addLog(StationLogEntry{hostTimeUs(), -1, proto::Severity::Warning, warning});
        connect(server, &FoxglovePipelineServer::countsChanged, self, &FoxgloveServing::countsChanged);
        QMetaObject::invokeMethod(self, [self, url, warning] {
            if (!self)
                return;
            self->m_serving = true;
            emit self->started(url, warning);
        });
    });
}

void FoxgloveServing::stop()
{
    const QPointer<FoxgloveServing> self(this);
    const bool queued = m_inPipeline([self, running = m_running, state = &m_state](Pipeline &) {
        if (*running)
            state->addLog(
                StationLogEntry{hostTimeUs(), -1, proto::Severity::Info, QStringLiteral("stopped serving Foxglove")});
        closeRunning(*running);
        QMetaObject::invokeMethod(self, [self] {
            if (!self)
                return;
            self->m_serving = false;
            emit self->stopped();
        });
    });
    if (!queued) {
        m_serving = false;
        emit stopped();
    }
}

} // namespace reloki
