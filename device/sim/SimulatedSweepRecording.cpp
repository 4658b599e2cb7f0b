#include "SimulatedSweepRecording.h"

#include "BoardSession.h"
#include "SimLink.h"

#include <chrono>
#include <memory>

namespace reloki::sim {

namespace {

qint64 wallClockUs()
{
    using namespace std::chrono;
    return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

} // namespace

std::optional<double> SimulatedSweepProgress::secondsLeft() const
{
    if (cellsDone == cellCount)
        return 0.0;
    if (cellsDone == 0)
        return std::nullopt;
    const double elapsedS = static_cast<double>(wallMs) / 1000.0;
    return elapsedS / static_cast<double>(cellsDone) * static_cast<double>(cellCount - cellsDone);
}

SimulatedSweepRecording::SimulatedSweepRecording(const ScenarioConfig &scenario, const std::atomic<bool> &stopRequested,
                                                 QObject *parent)
    : QObject(parent), m_scenario(scenario), m_stopRequested(stopRequested), m_cellCount(scenario.sweep.cellCount())
{
    connect(&m_recording, &PipelineRecording::boardProblem, this, &SimulatedSweepRecording::boardProblem);
    connect(&m_recording, &PipelineRecording::failed, this, [this](const QString &message) {
        emit recordingFailed(message);
        finish(QString());
    });
    m_stepTimer.setInterval(0);
    connect(&m_stepTimer, &QTimer::timeout, this, &SimulatedSweepRecording::runSteps);
}

SimulatedSweepRecording::~SimulatedSweepRecording() = default;

std::optional<RecordingRefusal> SimulatedSweepRecording::start(const QString &path, const RecorderOptions &options)
{
    if (std::optional<RecordingRefusal> refusal = m_recording.start(path, options))
        return refusal;
    // The rig's receiver first, then the source, as `record --simulate` orders them.
    SimLinkSettings link;
    link.scenario = m_scenario;
    link.steppedFromHostUs = wallClockUs();
    for (const std::uint16_t id : m_scenario.stationBoards()) {
        link.boardId = id;
        auto owned = std::make_unique<SimLink>(link);
        m_links.push_back(owned.get());
        const int slot = m_recording.addBoard(std::move(owned));
        connect(&m_recording.pipeline().session(slot), &BoardSession::frameReceived, this,
                [this, slot](const BoardFrame &frame) { countFrame(slot, frame); });
    }
    m_wall.start();
    m_stepTimer.start();
    return std::nullopt;
}

void SimulatedSweepRecording::countFrame(int slot, const BoardFrame &frame)
{
    ++m_framesSeen;
    if (slot != 0)
        return; // the source's own frames: health and log lines
    if (std::holds_alternative<proto::CellMarker>(frame.frame.message))
        ++m_cellsStarted;
    else if (const auto *rpp = std::get_if<proto::RppReport>(&frame.frame.message)) {
        ++m_readings;
        if (rpp->boardStatus != proto::BoardBearingStatus::Ok)
            ++m_withoutBearing;
    }
}

void SimulatedSweepRecording::runSteps()
{
    if (m_stopRequested.load()) {
        finish(QStringLiteral("user"));
        return;
    }
    // Let the disk catch up rather than let the recorder's queue overflow.
    if (m_framesSeen - m_recording.stats().framesWritten > kMaxUnwrittenFrames) {
        m_stepTimer.setInterval(10);
        return;
    }
    m_stepTimer.setInterval(0);
    const SimulatedBoard &receiver = m_links.front()->board();
    for (int step = 0; step < kStepsPerTurn; ++step) {
        if (receiver.world().sweepFinished() && !m_finishedAtUs)
            m_finishedAtUs = m_simTimeUs;
        if (m_finishedAtUs && m_simTimeUs >= *m_finishedAtUs + kRunOutUs) {
            reportProgress(true);
            finish(QStringLiteral("sweep finished"));
            return;
        }
        m_simTimeUs += kStepUs;
        for (SimLink *link : m_links)
            link->advanceTo(m_simTimeUs);
    }
    reportProgress(false);
}

SimulatedSweepProgress SimulatedSweepRecording::progress(bool last) const
{
    SimulatedSweepProgress progress;
    progress.cellsDone = last ? m_cellCount : (m_cellsStarted > 0 ? m_cellsStarted - 1 : 0);
    progress.cellCount = m_cellCount;
    progress.readings = m_readings;
    progress.withoutBearing = m_withoutBearing;
    progress.simTimeUs = m_simTimeUs;
    progress.wallMs = m_wall.elapsed();
    return progress;
}

void SimulatedSweepRecording::reportProgress(bool last)
{
    if (!last && m_wall.elapsed() - m_lastProgressMs < kProgressIntervalMs)
        return;
    m_lastProgressMs = m_wall.elapsed();
    emit progressed(progress(last));
}

void SimulatedSweepRecording::finish(const QString &reason)
{
    if (m_finished)
        return;
    m_finished = true;
    m_stepTimer.stop();
    SimulatedSweepOutcome outcome;
    outcome.closed = m_recording.finish(reason);
    outcome.complete = outcome.closed && m_finishedAtUs.has_value();
    static_cast<SimulatedSweepProgress &>(outcome) = progress(outcome.complete);
    outcome.framesWritten = m_recording.stats().framesWritten;
    emit finished(outcome);
}

} // namespace reloki::sim
