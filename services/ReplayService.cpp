#include "ReplayService.h"

#include "HostClock.h"
#include "Pipeline.h"
#include "PipelineHost.h"
#include "ReplayLink.h"
#include "ReplayMarkers.h"
#include "StationState.h"

#include <algorithm>
#include <memory>
#include <utility>

namespace reloki {

ReplayService::ReplayService(PipelineHost &host, QObject *parent) : QObject(parent), m_host(host) {}

void ReplayService::open(const QString &path)
{
    m_host.inPipeline([this, path, overrides = m_overrides, correction = m_correction](Pipeline &pipeline) {
        openInPipeline(pipeline, path, overrides, correction);
    });
}

void ReplayService::openInPipeline(Pipeline &pipeline, const QString &path, const ParameterValues &overrides,
                                   const std::shared_ptr<const CorrectionTable> &correction)
{
    if (m_clock)
        return;
    StationState &state = m_host.state();
    Result<std::unique_ptr<ReplayClock>> clockOpened = ReplayClock::open(path);
    if (!clockOpened) {
        const QString message = QString::fromStdString(clockOpened.error());
        state.addLog(StationLogEntry{hostTimeUs(), -1, proto::Severity::Error, message});
        PipelineHost::toGui(this, [this, message] { emit failed(message); });
        return;
    }
    // The clock dies with the pipeline, after the links it drives.
    ReplayClock *clock = std::move(clockOpened).value().release();
    clock->setParent(&pipeline);
    m_clock = clock;
    // The recording's time went back (a seek, a loop): the history the
    // views read ends there again, before any frame from there is played,
    // and the swarm is solved afresh from there.
    connect(clock, &ReplayClock::positionChanged, &pipeline,
            [&state, &pipeline, lastUs = clock->startUs()](qint64 positionUs) mutable {
                if (positionUs < lastUs) {
                    state.rewind(positionUs);
                    pipeline.restartSwarm();
                }
                lastUs = positionUs;
            });
    connect(clock, &ReplayClock::positionChanged, &pipeline, [this](qint64 positionUs) {
        PipelineHost::toGui(this, [this, positionUs] { emit positionChanged(positionUs); });
    });
    connect(clock, &ReplayClock::playingChanged, &pipeline,
            [this](bool playing) { PipelineHost::toGui(this, [this, playing] { emit playingChanged(playing); }); });
    connect(clock, &ReplayClock::finished, &pipeline,
            [this] { PipelineHost::toGui(this, [this] { emit finished(); }); });
    connect(clock, &ReplayClock::errorOccurred, &pipeline, [this, &state](const QString &message) {
        state.addLog(StationLogEntry{hostTimeUs(), -1, proto::Severity::Error, message});
        PipelineHost::toGui(this, [this, message] { emit failed(message); });
    });
    const qint64 startUs = clock->startUs();
    const qint64 endUs = clock->endUs();
    const QString file = clock->path();
    PipelineHost::toGui(this, [this, file, startUs, endUs] { emit opened(file, startUs, endUs); });
    followMarkers(pipeline, *clock);
    // The recording's host times are not the ones the swarm has had so far.
    pipeline.restartSwarm();
    for (const SessionBoard &board : clock->boards()) {
        std::unique_ptr<ReplayLink> link = clock->createLink(board.slot);
        const QString description = link->description();
        BoardSessionOptions options;
        options.replay = true;
        const int slot = pipeline.addBoard(std::move(link), options);
        if (!overrides.empty() && !pipeline.setParameterOverrides(slot, overrides)) {
            const QString message = QStringLiteral("replay: the station cannot re-estimate this board with the "
                                                   "given parameters: %1")
                                        .arg(QString::fromStdString(pipeline.estimator(slot).lastError()));
            state.addLog(StationLogEntry{hostTimeUs(), slot, proto::Severity::Error, message});
        }
        pipeline.setCorrection(slot, correction);
        PipelineHost::toGui(&m_host, [host = &m_host, slot, description] { emit host->boardAdded(slot, description); });
    }
    PipelineHost::toGui(this, [this, startUs] { emit positionChanged(startUs); });
}

void ReplayService::followMarkers(Pipeline &pipeline, ReplayClock &clock)
{
    StationState &state = m_host.state();
    std::vector<SessionMarker> markers;
    if (std::optional<Error> error = clock.reader().forEachMarker([&](const SessionMarker &marker) {
            markers.push_back(marker);
            return true;
        })) {
        state.addLog(StationLogEntry{
            hostTimeUs(), -1, proto::Severity::Warning,
            QStringLiteral("replay: the markers cannot be read: %1").arg(QString::fromStdString(error->message))});
        return;
    }
    if (markers.empty())
        return;
    const qint64 startUs = clock.startUs();
    state.addLog(StationLogEntry{hostTimeUs(), -1, proto::Severity::Info,
                                 QStringLiteral("The recording holds %1 %2 (%3): they are on the replay bar's "
                                                "timeline (click one to go there), and the log names each as the "
                                                "replay passes it")
                                     .arg(markers.size())
                                     .arg(markers.size() == 1 ? QStringLiteral("marker") : QStringLiteral("markers"))
                                     .arg(markerKindCounts(markers))});
    PipelineHost::toGui(this, [this, markers] { emit markersRead(markers); });
    // From the first marker: those before the first frame pass at the start.
    auto cursor = std::make_shared<MarkerCursor>(std::move(markers));
    connect(&clock, &ReplayClock::sought, &pipeline, [cursor](qint64 positionUs) { cursor->jumpTo(positionUs); });
    connect(&clock, &ReplayClock::positionChanged, &pipeline, [cursor, &state, startUs](qint64 positionUs) {
        for (const SessionMarker *marker : cursor->advanceTo(positionUs))
            state.addLog(StationLogEntry{
                marker->hostUs, -1, proto::Severity::Info,
                QStringLiteral("Marker at %1 s: %2")
                    .arg(recordingSecondsText(std::max<qint64>(0, marker->hostUs - startUs)), markerTitle(*marker))});
    });
}

void ReplayService::withClock(std::function<void(ReplayClock &)> control)
{
    m_host.inPipeline([this, control = std::move(control)](Pipeline &) {
        if (m_clock)
            control(*m_clock);
    });
}

void ReplayService::play()
{
    withClock([](ReplayClock &clock) { clock.play(); });
}

void ReplayService::pause()
{
    withClock([](ReplayClock &clock) { clock.pause(); });
}

void ReplayService::seek(qint64 hostUs)
{
    withClock([hostUs](ReplayClock &clock) { clock.seek(hostUs); });
}

void ReplayService::step()
{
    withClock([](ReplayClock &clock) { clock.stepRpp(); });
}

void ReplayService::setSpeed(double factor)
{
    withClock([factor](ReplayClock &clock) { clock.setSpeed(factor); });
}

void ReplayService::setAsFastAsPossible(bool enabled)
{
    withClock([enabled](ReplayClock &clock) { clock.setAsFastAsPossible(enabled); });
}

void ReplayService::setLoop(bool enabled)
{
    withClock([enabled](ReplayClock &clock) { clock.setLoop(enabled); });
}

} // namespace reloki
