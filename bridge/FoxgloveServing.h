#pragma once

#include "FoxgloveAddress.h"

#include <QObject>
#include <QPointer>
#include <QString>

#include <functional>
#include <memory>

namespace reloki {

class FoxglovePipelineServer;
class Pipeline;
class StationState;

/// The station window's Foxglove server, started and stopped from the GUI
/// thread: the server (FoxglovePipelineServer) is made, run and closed in
/// the pipeline's thread, through `inPipeline`, the way the window's
/// services queue their work; its outcomes and counts come back as
/// signals in this object's thread. What it does goes to the station's log.
class FoxgloveServing : public QObject {
    Q_OBJECT
public:
    /// Queues a call into the pipeline's thread; false once that is gone
    /// (PipelineHost::inPipeline).
    using InPipeline = std::function<bool(std::function<void(Pipeline &)>)>;

    /// `name`: what serverInfo tells clients.
    FoxgloveServing(InPipeline inPipeline, StationState &state, const QString &name, QObject *parent = nullptr);
    /// Stops serving (the window closed).
    ~FoxgloveServing() override;

    /// Serves on `address`, after stopping a server that runs; started()
    /// or failed() follows.
    void start(const FoxgloveAddress &address);
    /// Stops serving; stopped() follows.
    void stop();
    bool isServing() const { return m_serving; }

    /// "ws://127.0.0.1:8765": what a client connects to.
    static QString url(const FoxgloveAddress &address);

signals:
    /// Serving on `url`; `warning`: the exposure warning of a non-loopback
    /// address, else empty.
    void started(const QString &url, const QString &warning);
    /// The address could not be served; `error` names it and its port.
    void failed(const QString &error);
    void stopped();
    void countsChanged(int clients, quint64 dropped);

private:
    InPipeline m_inPipeline;
    StationState &m_state;
    QString m_name;
    /// The server in the pipeline's thread; read and written only there.
    std::shared_ptr<QPointer<FoxglovePipelineServer>> m_running;
    bool m_serving = false;
};

} // namespace reloki
