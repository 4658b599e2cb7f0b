#include "ConformanceService.h"

#include "BorrowedLink.h"
#include "ParameterService.h"
#include "Pipeline.h"
#include "PipelineHost.h"

#include <QThread>

#include <utility>

namespace reloki {

namespace {

// At shutdown a check whose port is gone ends within its event loop's
// 5 ms turns; this bounds the wait inside the pipeline's own.
constexpr unsigned long kAbortWaitMs = 1500;

} // namespace

ConformanceService::ConformanceService(PipelineHost &host, QObject *parent) : QObject(parent), m_host(host)
{
    host.atShutdown([this](Pipeline &) { abort(); });
}

void ConformanceService::start(int slot, double listenS, bool allowWrites)
{
    if (m_running) {
        emit failed(slot, tr("a conformance check is running already"));
        return;
    }
    auto stop = std::make_shared<std::atomic<bool>>(false);
    ConformanceOptions options;
    options.listenS = listenS;
    options.allowWrites = allowWrites;
    options.firstRequestSeq = kFirstRequestSeq;
    options.allowWritesName = tr("Allow writes").toStdString();
    const bool queued =
        m_host.inPipeline([this, slot, options, stop](Pipeline &pipeline) { launch(pipeline, slot, options, stop); });
    if (!queued) {
        emit failed(slot, noBoardIn(m_host.state(), slot));
        return;
    }
    m_running = true;
    m_stop = std::move(stop);
}

void ConformanceService::stop()
{
    if (m_stop)
        m_stop->store(true);
}

void ConformanceService::launch(Pipeline &pipeline, int slot, const ConformanceOptions &requested,
                                std::shared_ptr<std::atomic<bool>> stop)
{
    const auto refuse = [this, slot](const QString &reason) {
        PipelineHost::toGui(this, [this, slot, reason] { deliver(slot, Error{reason.toStdString()}); });
    };
    if (slot < 0 || slot >= pipeline.boardCount())
        return refuse(noBoardIn(m_host.state(), slot));
    BoardSession &session = pipeline.session(slot);
    if (session.state() != BoardState::Connected && session.state() != BoardState::Stale)
        return refuse(tr("the board is %1, not connected").arg(boardStateName(session.state())));

    auto *link = new BorrowedLink(session.link());
    auto *thread = new QThread;
    thread->setObjectName(QStringLiteral("conformance"));
    link->moveToThread(thread);
    m_thread = thread;
    m_link = link;
    ConformanceOptions options = requested;
    options.stopRequested = stop.get();
    options.onStage = [this, slot](std::size_t stage) {
        PipelineHost::toGui(this, [this, slot, stage] { emit stageStarted(slot, static_cast<int>(stage)); });
    };
    // In the check's thread: the suite turns an event loop of its own
    // while it waits, never the pipeline's or the GUI's.
    connect(thread, &QThread::started, link, [this, slot, link, thread, options, stop] {
        ConformanceSuite suite(*link, options);
        Result<std::vector<RequirementResult>> result = suite.run();
        PipelineHost::toGui(this, [this, slot, result = std::move(result)] { deliver(slot, result); });
        thread->quit();
    });
    connect(thread, &QThread::finished, link, &QObject::deleteLater);
    connect(thread, &QThread::finished, &pipeline, [this, thread] {
        if (m_thread == thread) {
            m_thread = nullptr;
            m_link = nullptr;
        }
        thread->deleteLater();
    });
    thread->start();
}

void ConformanceService::abort()
{
    QThread *thread = std::exchange(m_thread, nullptr);
    BorrowedLink *link = std::exchange(m_link, nullptr);
    if (!thread)
        return;
    QMetaObject::invokeMethod(link, [link] { link->fail(tr("the station is closing")); });
    // The pipeline is deleted right after this, and with it the queued
    // clean-up of a thread that finished: the thread goes here.
    if (thread->wait(kAbortWaitMs))
        delete thread;
}

void ConformanceService::deliver(int slot, const Result<std::vector<RequirementResult>> &result)
{
    m_running = false;
    m_stop.reset();
    if (result)
        emit finished(slot, *result);
    else
        emit failed(slot, QString::fromStdString(result.error()));
}

} // namespace reloki
