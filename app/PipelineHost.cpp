#include "PipelineHost.h"

#include "HostClock.h"
#include "ParameterClient.h"
#include "Pipeline.h"
#include "ReplayLink.h"
#include "SessionFileName.h"
#include "SessionReader.h"
#include "SessionSweep.h"
#include "StationState.h"

#include <QDeadlineTimer>
#include <QDir>
#include <QLoggingCategory>
#include <QThread>

#include <functional>
#include <utility>

Q_LOGGING_CATEGORY(lcStation, "reloki.station")

namespace reloki {

PipelineHost::PipelineHost(StationState &state, QObject *parent)
    : QObject(parent), m_state(state), m_thread(new QThread), m_pipeline(new Pipeline(state))
{
    m_thread->setObjectName(QStringLiteral("pipeline"));
    m_pipeline->moveToThread(m_thread);
    m_thread->start();
}

PipelineHost::~PipelineHost() { shutdown(); }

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

void PipelineHost::setWhatIf(int slot, const std::optional<EstimationSettings> &settings, quint64 generation)
{
    if (m_shutDown)
        return;
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(
        pipeline, [pipeline, slot, settings, generation] { pipeline->setWhatIf(slot, settings, generation); });
}

void PipelineHost::setStationMethod(StationMethod method)
{
    if (m_shutDown)
        return;
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline, [pipeline, method] { pipeline->setStationMethod(method); });
}

void PipelineHost::addCorrection(std::shared_ptr<const CorrectionTable> table)
{
    if (m_shutDown)
        return;
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline, [pipeline, table = std::move(table)] { pipeline->addCorrection(table); });
}

void PipelineHost::clearCorrections()
{
    if (m_shutDown)
        return;
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline, [pipeline] { pipeline->clearCorrections(); });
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

ParameterClient *PipelineHost::parameterClient(Pipeline *pipeline, int slot)
{
    if (slot < 0 || slot >= pipeline->boardCount())
        return nullptr;
    ParameterClient *&client = m_parameterClients[slot];
    if (client)
        return client;
    client = new ParameterClient(pipeline->session(slot), {}, pipeline);
    // The client's values are read here, in its thread; only copies go to
    // the GUI thread.
    connect(client, &ParameterClient::readProgress, client, [this, slot](int received, int total) {
        QMetaObject::invokeMethod(this,
                                  [this, slot, received, total] { emit parameterReadProgress(slot, received, total); });
    });
    connect(client, &ParameterClient::readAllFinished, client, [this, slot, client](bool ok, const QString &error) {
        ParameterValues values;
        for (const auto &[name, value] : client->values())
            values[name] = value;
        QMetaObject::invokeMethod(this,
                                  [this, slot, ok, error, values] { emit parametersRead(slot, ok, error, values); });
    });
    connect(client, &ParameterClient::setFinished, client,
            [this, slot, client](const QString &name, bool ok, const QString &reason) {
                std::optional<ParameterValue> boardValue;
                if (const auto found = client->values().find(name.toStdString()); found != client->values().end())
                    boardValue = found->second;
                QMetaObject::invokeMethod(this, [this, slot, name, ok, reason, boardValue] {
                    emit parameterWritten(slot, name, ok, reason, boardValue);
                });
            });
    connect(client, &ParameterClient::commandFinished, client,
            [this, slot](const QString &request, bool ok, const QString &reason) {
                QMetaObject::invokeMethod(this, [this, slot, request, ok, reason] {
                    emit parameterCommandFinished(slot, request, ok, reason);
                });
            });
    return client;
}

void PipelineHost::withParameterClient(int slot, std::function<void(ParameterClient &)> operation,
                                       std::function<void()> noBoard)
{
    if (m_shutDown) {
        noBoard();
        return;
    }
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline,
                              [this, pipeline, slot, operation = std::move(operation), noBoard = std::move(noBoard)] {
                                  if (ParameterClient *client = parameterClient(pipeline, slot))
                                      operation(*client);
                                  else
                                      QMetaObject::invokeMethod(this, noBoard);
                              });
}

namespace {
QString noBoardIn(int slot) { return PipelineHost::tr("no board in slot %1").arg(slot); }
} // namespace

void PipelineHost::readParameters(int slot)
{
    withParameterClient(
        slot, [](ParameterClient &client) { client.readAll(); },
        [this, slot] { emit parametersRead(slot, false, noBoardIn(slot), {}); });
}

void PipelineHost::writeParameter(int slot, const std::string &name, const ParameterValue &value)
{
    withParameterClient(
        slot, [name, value](ParameterClient &client) { client.set(name, value); },
        [this, slot, name] {
            emit parameterWritten(slot, QString::fromStdString(name), false, noBoardIn(slot), std::nullopt);
        });
}

void PipelineHost::saveParameters(int slot)
{
    withParameterClient(
        slot, [](ParameterClient &client) { client.save(); },
        [this, slot] { emit parameterCommandFinished(slot, QStringLiteral("param_save"), false, noBoardIn(slot)); });
}

void PipelineHost::rebootBoard(int slot)
{
    withParameterClient(
        slot, [](ParameterClient &client) { client.reboot(); },
        [this, slot] { emit parameterCommandFinished(slot, QStringLiteral("reboot"), false, noBoardIn(slot)); });
}

void PipelineHost::startCalibration(int slot, const CalibrationCollectorOptions &options)
{
    if (m_shutDown) {
        emit calibrationFailed(slot, noBoardIn(slot));
        return;
    }
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline, [this, pipeline, slot, options] {
        endCalibration();
        ParameterClient *client = parameterClient(pipeline, slot);
        if (!client) {
            emitInGuiThread([this, slot] { emit calibrationFailed(slot, noBoardIn(slot)); });
            return;
        }
        auto *run = new CalibrationRun(slot, pipeline->session(slot), pipeline->estimator(slot), options, pipeline);
        m_calibration = run;
        connect(pipeline, &Pipeline::sampleAdded, run, &CalibrationRun::addSample);
        connect(run, &CalibrationRun::progressed, pipeline, [this](const CalibrationProgress &progress) {
            emitInGuiThread([this, progress] { emit calibrationProgress(progress); });
        });
        connect(run, &CalibrationRun::finished, pipeline, [this, slot, run](const CalibrationResult &result) {
            if (m_calibration == run)
                endCalibration();
            emitInGuiThread([this, slot, result] { emit calibrationFinished(slot, result); });
        });
        connect(run, &CalibrationRun::failed, pipeline, [this, slot, run](const QString &reason) {
            if (m_calibration == run)
                endCalibration();
            emitInGuiThread([this, slot, reason] { emit calibrationFailed(slot, reason); });
        });
        // The parameters first, as `reloki calibrate` does: the biases and
        // range offset in force are the "before" of the result.
        connect(
            client, &ParameterClient::readAllFinished, run,
            [run, client](bool ok, const QString &error) {
                if (!ok) {
                    run->fail(tr("could not read the board's parameters: %1").arg(error));
                    return;
                }
                ParameterValues values;
                for (const auto &[name, value] : client->values())
                    values[name] = value;
                run->start(values);
            },
            Qt::SingleShotConnection);
        client->readAll();
    });
}

void PipelineHost::cancelCalibration()
{
    if (m_shutDown)
        return;
    QMetaObject::invokeMethod(m_pipeline, [this] { endCalibration(); });
}

void PipelineHost::endCalibration()
{
    CalibrationRun *run = std::exchange(m_calibration, nullptr);
    if (!run)
        return;
    // It may be inside one of its own signals.
    disconnect(run, nullptr, nullptr, nullptr);
    run->deleteLater();
}

void PipelineHost::emitInGuiThread(std::function<void()> signal)
{
    // Dropped if this host is gone by then.
    QMetaObject::invokeMethod(this, std::move(signal));
}

void PipelineHost::startRecording(const QString &folder, const RecorderOptions &options)
{
    if (m_shutDown)
        return;
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline, [this, pipeline, folder, options] {
        if (m_recorder)
            return;
        if (!QDir().mkpath(folder)) {
            const QString error = tr("cannot create the recording folder %1").arg(folder);
            m_state.addLog(StationLogEntry{hostTimeUs(), -1, proto::Severity::Error, error});
            emitInGuiThread([this, error] { emit recordingStopped(QString(), RecorderStats{}, error); });
            return;
        }
        std::vector<std::uint16_t> boardIds;
        for (int slot = 0; slot < pipeline->boardCount(); ++slot) {
            if (const auto &info = pipeline->session(slot).boardInfo())
                boardIds.push_back(info->boardId);
        }
        beginRecording(pipeline, sessionFileName(folder, boardIds), options);
    });
}

std::optional<QString> PipelineHost::beginRecording(Pipeline *pipeline, const QString &path,
                                                    const RecorderOptions &options)
{
    auto *recorder = new Recorder(pipeline);
    if (const std::optional<QString> problem = recorder->start(path, options)) {
        delete recorder;
        m_state.addLog(StationLogEntry{hostTimeUs(), -1, proto::Severity::Error, *problem});
        emitInGuiThread([this, path, error = *problem] { emit recordingStopped(path, RecorderStats{}, error); });
        return problem;
    }
    // A write error has stopped the recorder already; only the tap and
    // the object are left to end.
    connect(recorder, &Recorder::failed, pipeline,
            [this, pipeline](const QString &message) { finishRecording(pipeline, QString(), message); });
    connect(recorder, &Recorder::statsChanged, pipeline,
            [this](const RecorderStats &stats) { emitInGuiThread([this, stats] { emit recordingStats(stats); }); });
    m_recorder = recorder;
    pipeline->setRecorder(recorder);
    m_state.addLog(
        StationLogEntry{hostTimeUs(), -1, proto::Severity::Info,
                        (options.append ? tr("recording to %1 (continued)") : tr("recording to %1")).arg(path)});
    emitInGuiThread([this, path] { emit recordingStarted(path); });
    return std::nullopt;
}

void PipelineHost::startSweep(const SweepRunOptions &requested)
{
    if (m_shutDown) {
        emit sweepFailed(noBoardIn(requested.slot));
        return;
    }
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline, [this, pipeline, requested] {
        const auto refuse = [this](const QString &reason) {
            emitInGuiThread([this, reason] { emit sweepFailed(reason); });
        };
        if (m_sweep)
            return refuse(tr("a sweep is running already"));
        if (m_recorder)
            return refuse(tr("a recording is running (%1): stop it first, the sweep records its own session file")
                              .arg(m_recorder->path()));
        if (requested.slot < 0 || requested.slot >= pipeline->boardCount())
            return refuse(noBoardIn(requested.slot));
        BoardSession &session = pipeline->session(requested.slot);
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
            recorded = earlier->readingsByCell;
        } else if (const std::optional<std::string> problem = options.grid.problem()) {
            return refuse(tr("the sweep's grid: %1").arg(QString::fromStdString(*problem)));
        }
        RecorderOptions recorderOptions;
        recorderOptions.append = options.resume;
        if (const std::optional<QString> problem = beginRecording(pipeline, options.path, recorderOptions))
            return refuse(*problem);
        auto *run = new SweepRun(options, session, *m_recorder, std::move(recorded), pipeline);
        m_sweep = run;
        connect(pipeline, &Pipeline::sampleAdded, run, &SweepRun::addSample);
        connect(run, &SweepRun::progressed, pipeline, [this](const SweepProgress &progress) {
            emitInGuiThread([this, progress] { emit sweepProgress(progress); });
        });
        connect(run, &SweepRun::failed, pipeline, [this, run](const QString &reason) {
            if (m_sweep == run)
                endSweep();
            emitInGuiThread([this, reason] { emit sweepFailed(reason); });
        });
        run->start();
    });
}

void PipelineHost::captureSweepCell(std::uint32_t cell)
{
    if (!m_shutDown)
        QMetaObject::invokeMethod(m_pipeline, [this, cell] {
            if (m_sweep)
                m_sweep->captureCell(cell);
        });
}

void PipelineHost::pauseSweep()
{
    if (!m_shutDown)
        QMetaObject::invokeMethod(m_pipeline, [this] {
            if (m_sweep)
                m_sweep->pause();
        });
}

void PipelineHost::stopSweep()
{
    if (m_shutDown)
        return;
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline, [this, pipeline] {
        if (!m_sweep)
            return;
        const QString path = m_recorder ? m_recorder->path() : QString();
        endSweep();
        finishRecording(pipeline, QStringLiteral("user"), QString());
        emitInGuiThread([this, path] { emit sweepStopped(path); });
    });
}

void PipelineHost::endSweep()
{
    SweepRun *run = std::exchange(m_sweep, nullptr);
    if (!run)
        return;
    run->finish();
    // It may be inside one of its own signals.
    disconnect(run, nullptr, nullptr, nullptr);
    run->deleteLater();
}

void PipelineHost::finishRecording(Pipeline *pipeline, const QString &reason, const QString &error)
{
    Recorder *recorder = m_recorder;
    if (!recorder)
        return;
    if (m_sweep) {
        // The sweep lives in this file: it ends with it.
        endSweep();
        if (!reason.isEmpty() || !error.isEmpty())
            emitInGuiThread([this, error] {
                emit sweepFailed(error.isEmpty() ? tr("the sweep's recording was stopped")
                                                 : tr("the sweep's recording stopped: %1").arg(error));
            });
    }
    m_recorder = nullptr;
    pipeline->setRecorder(nullptr);
    QString failure = error;
    if (!reason.isEmpty()) {
        // stop() reports a failed last batch through failed(), synchronously.
        disconnect(recorder, &Recorder::failed, pipeline, nullptr);
        connect(recorder, &Recorder::failed, pipeline, [&failure](const QString &message) { failure = message; });
        if (!recorder->stop(reason) && failure.isEmpty())
            failure = tr("the recording %1 was not closed cleanly").arg(recorder->path());
        // Nothing may reach `failure` once this returns.
        disconnect(recorder, &Recorder::failed, pipeline, nullptr);
    }
    const RecorderStats stats = recorder->stats();
    const QString path = recorder->path();
    recorder->deleteLater();
    m_state.addLog(StationLogEntry{hostTimeUs(), -1, failure.isEmpty() ? proto::Severity::Info : proto::Severity::Error,
                                   failure.isEmpty() ? tr("recording %1 closed").arg(path)
                                                     : tr("recording stopped: %1").arg(failure)});
    emitInGuiThread([this, path, stats, failure] { emit recordingStopped(path, stats, failure); });
}

void PipelineHost::stopRecording()
{
    if (m_shutDown)
        return;
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline,
                              [this, pipeline] { finishRecording(pipeline, QStringLiteral("user"), QString()); });
}

void PipelineHost::addRecordingMarker(const QString &note)
{
    if (m_shutDown)
        return;
    QMetaObject::invokeMethod(m_pipeline, [this, note] {
        if (m_recorder)
            m_recorder->addMarker(note);
    });
}

void PipelineHost::openReplay(const QString &path)
{
    if (m_shutDown)
        return;
    Pipeline *pipeline = m_pipeline;
    QMetaObject::invokeMethod(pipeline, [this, pipeline, path, overrides = m_replayOverrides,
                                         correction = m_replayCorrection] {
        if (m_replay)
            return;
        Result<std::unique_ptr<ReplayClock>> opened = ReplayClock::open(path);
        if (!opened) {
            const QString message = QString::fromStdString(opened.error());
            m_state.addLog(StationLogEntry{hostTimeUs(), -1, proto::Severity::Error, message});
            emitInGuiThread([this, message] { emit replayFailed(message); });
            return;
        }
        // The clock dies with the pipeline, after the links it drives.
        ReplayClock *clock = std::move(opened).value().release();
        clock->setParent(pipeline);
        m_replay = clock;
        connect(clock, &ReplayClock::positionChanged, pipeline, [this](qint64 positionUs) {
            emitInGuiThread([this, positionUs] { emit replayPositionChanged(positionUs); });
        });
        connect(clock, &ReplayClock::playingChanged, pipeline,
                [this](bool playing) { emitInGuiThread([this, playing] { emit replayPlayingChanged(playing); }); });
        connect(clock, &ReplayClock::finished, pipeline,
                [this] { emitInGuiThread([this] { emit replayFinished(); }); });
        connect(clock, &ReplayClock::errorOccurred, pipeline, [this](const QString &message) {
            m_state.addLog(StationLogEntry{hostTimeUs(), -1, proto::Severity::Error, message});
            emitInGuiThread([this, message] { emit replayFailed(message); });
        });
        const qint64 startUs = clock->startUs();
        const qint64 endUs = clock->endUs();
        const QString file = clock->path();
        emitInGuiThread([this, file, startUs, endUs] { emit replayOpened(file, startUs, endUs); });
        for (const SessionBoard &board : clock->boards()) {
            std::unique_ptr<ReplayLink> link = clock->createLink(board.slot);
            const QString description = link->description();
            const int slot = pipeline->addBoard(std::move(link));
            if (!overrides.empty() && !pipeline->setParameterOverrides(slot, overrides)) {
                const QString message = QStringLiteral("replay: the station cannot re-estimate board slot %1 with the "
                                                       "given parameters: %2")
                                            .arg(slot)
                                            .arg(QString::fromStdString(pipeline->estimator(slot).lastError()));
                m_state.addLog(StationLogEntry{hostTimeUs(), slot, proto::Severity::Error, message});
            }
            pipeline->setCorrection(slot, correction);
            emitInGuiThread([this, slot, description] { emit boardAdded(slot, description); });
        }
        emitInGuiThread([this, startUs] { emit replayPositionChanged(startUs); });
    });
}

void PipelineHost::withReplay(std::function<void(ReplayClock &)> control)
{
    if (m_shutDown)
        return;
    QMetaObject::invokeMethod(m_pipeline, [this, control = std::move(control)] {
        if (m_replay)
            control(*m_replay);
    });
}

void PipelineHost::playReplay()
{
    withReplay([](ReplayClock &clock) { clock.play(); });
}

void PipelineHost::pauseReplay()
{
    withReplay([](ReplayClock &clock) { clock.pause(); });
}

void PipelineHost::seekReplay(qint64 hostUs)
{
    withReplay([hostUs](ReplayClock &clock) { clock.seek(hostUs); });
}

void PipelineHost::stepReplay()
{
    withReplay([](ReplayClock &clock) { clock.stepRpp(); });
}

void PipelineHost::setReplaySpeed(double factor)
{
    withReplay([factor](ReplayClock &clock) { clock.setSpeed(factor); });
}

void PipelineHost::setReplayAsFastAsPossible(bool enabled)
{
    withReplay([enabled](ReplayClock &clock) { clock.setAsFastAsPossible(enabled); });
}

void PipelineHost::setReplayLoop(bool enabled)
{
    withReplay([enabled](ReplayClock &clock) { clock.setLoop(enabled); });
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
    QMetaObject::invokeMethod(pipeline, [this, pipeline, thread] {
        // A recording still running is closed cleanly before its boards go.
        endSweep();
        if (m_recorder) {
            pipeline->setRecorder(nullptr);
            m_recorder->stop(QStringLiteral("user"));
        }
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
