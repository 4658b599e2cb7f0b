#include "StationBench.h"

#include "BenchFigures.h"
#include "BenchWindow.h"
#include "HostClock.h"
#include "PipelineHost.h"
#include "StationState.h"

#include <QCoreApplication>
#include <QEvent>
#include <QJsonDocument>
#include <QJsonObject>
#include <QWidget>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>
#include <map>

namespace reloki {

using bench::clockSeconds;
using bench::figure;
using bench::jsonNumber;
using bench::nan;
using bench::peakResidentMb;
using bench::percentile;

namespace {

double msBetween(qint64 fromUs, qint64 toUs) { return static_cast<double>(toUs - fromUs) / 1000.0; }

} // namespace

QString StationBenchReport::table() const
{
    QString text =
        QStringLiteral("reloki-station --bench: %1 neighbours x %2 RPP/s on %3 board(s), %4 s trails, 3D view "
                       "%5\n")
            .arg(load.neighbours)
            .arg(load.rateHz)
            .arg(load.boards)
            .arg(load.trailS)
            .arg(scene3d ? QStringLiteral("on") : QStringLiteral("off (placeholder)"));
    text += QStringLiteral("measured %1 s after a %2 s warm-up; %3 of %4 neighbours on screen\n")
                .arg(measuredS, 0, 'f', 1)
                .arg(warmUpS, 0, 'f', 1)
                .arg(neighboursSeen)
                .arg(load.neighbours * load.boards);
    const auto line = [&text](const QString &name, const QString &value, const QString &budget = {}) {
        text += bench::tableRow(name, value, budget, 34, 14);
    };
    line(QStringLiteral("figure"), QStringLiteral("value"), QStringLiteral("budget"));
    line(QStringLiteral("frame time median (ms)"), figure(frameTimeMedianMs, 2), QStringLiteral("<= 16"));
    line(QStringLiteral("frame time p99 (ms)"), figure(frameTimeP99Ms, 2));
    line(QStringLiteral("frame time max (ms)"), figure(frameTimeMaxMs, 2));
    line(QStringLiteral("  of which refresh, median (ms)"), figure(refreshMedianMs, 2));
    line(QStringLiteral("  of which repaint, median (ms)"), figure(repaintMedianMs, 2));
    line(QStringLiteral("input-to-screen latency p50 (ms)"), figure(latencyP50Ms, 2));
    line(QStringLiteral("input-to-screen latency p99 (ms)"), figure(latencyP99Ms, 2), QStringLiteral("<= 50"));
    line(QStringLiteral("refreshes / repaints / ticks due"),
         QStringLiteral("%1/%2/%3").arg(refreshes).arg(repaints).arg(refreshTicksDue));
    line(QStringLiteral("frames coalesced"), QString::number(framesCoalesced));
    line(QStringLiteral("samples shown (per s)"),
         QStringLiteral("%1 (%2)").arg(samplesShown).arg(sampleRateHz, 0, 'f', 0));
    line(QStringLiteral("link lateness start -> end (ms)"),
         QStringLiteral("%1 -> %2").arg(figure(latenessStartMs, 2), figure(latenessEndMs, 2)));
    line(QStringLiteral("backlog growth (frames)"), figure(backlogGrowth, 1), QStringLiteral("none"));
    line(QStringLiteral("retained samples start -> end"),
         QStringLiteral("%1 -> %2").arg(retainedSamplesStart).arg(retainedSamplesEnd));
    line(QStringLiteral("link frames lost"), QString::number(linkFramesLost));
    line(QStringLiteral("CPU share (process / GUI thread)"),
         QStringLiteral("%1 / %2").arg(figure(cpuShare, 2), figure(guiCpuShare, 2)));
    line(QStringLiteral("CPU per frame (ms, process / GUI)"),
         QStringLiteral("%1 / %2").arg(figure(cpuMsPerFrame, 1), figure(guiCpuMsPerFrame, 1)));
    line(QStringLiteral("peak memory (MB, VmHWM)"), figure(peakRssMb, 1));
    return text;
}

QString StationBenchReport::json() const
{
    QJsonObject object;
    object.insert(QStringLiteral("frame_time_median_ms"), jsonNumber(frameTimeMedianMs));
    object.insert(QStringLiteral("frame_time_p99_ms"), jsonNumber(frameTimeP99Ms));
    object.insert(QStringLiteral("latency_p50_ms"), jsonNumber(latencyP50Ms));
    object.insert(QStringLiteral("latency_p99_ms"), jsonNumber(latencyP99Ms));
    object.insert(QStringLiteral("frames_coalesced"), framesCoalesced);
    object.insert(QStringLiteral("backlog_growth"), jsonNumber(backlogGrowth));
    object.insert(QStringLiteral("cpu_share"), jsonNumber(cpuShare));
    object.insert(QStringLiteral("peak_rss_mb"), jsonNumber(peakRssMb));
    object.insert(QStringLiteral("neighbours"), load.neighbours);
    object.insert(QStringLiteral("rate_hz"), load.rateHz);
    object.insert(QStringLiteral("boards"), load.boards);
    object.insert(QStringLiteral("duration_s"), jsonNumber(measuredS));
    object.insert(QStringLiteral("trail_s"), load.trailS);
    object.insert(QStringLiteral("warm_up_s"), jsonNumber(warmUpS));
    object.insert(QStringLiteral("neighbours_seen"), neighboursSeen);
    object.insert(QStringLiteral("samples_shown"), static_cast<qint64>(samplesShown));
    object.insert(QStringLiteral("refreshes"), refreshes);
    object.insert(QStringLiteral("repaints"), repaints);
    object.insert(QStringLiteral("refresh_median_ms"), jsonNumber(refreshMedianMs));
    object.insert(QStringLiteral("repaint_median_ms"), jsonNumber(repaintMedianMs));
    object.insert(QStringLiteral("gui_cpu_share"), jsonNumber(guiCpuShare));
    object.insert(QStringLiteral("cpu_ms_per_frame"), jsonNumber(cpuMsPerFrame));
    object.insert(QStringLiteral("gui_cpu_ms_per_frame"), jsonNumber(guiCpuMsPerFrame));
    object.insert(QStringLiteral("scene_3d"), scene3d);
    return QString::fromUtf8(QJsonDocument(object).toJson(QJsonDocument::Compact));
}

sim::ScenarioConfig StationBench::scenario(const StationBenchLoad &load)
{
    sim::ScenarioConfig config;
    config.kind = sim::ScenarioKind::BenchLoad;
    config.bench.agents = load.neighbours;
    config.bench.rateHz = load.rateHz;
    config.bench.listeners = load.boards;
    return config;
}

void StationBench::addBoards(PipelineHost &pipeline, const StationBenchLoad &load)
{
    sim::SimLinkSettings settings;
    settings.scenario = scenario(load);
    for (const std::uint16_t id : settings.scenario.stationBoards()) {
        settings.boardId = id;
        pipeline.addSimulatedBoard(settings);
    }
}

StationBench::StationBench(BenchWindow &window, const StationState &state, const StationBenchLoad &load,
                           QObject *parent)
    : QObject(parent), m_window(window), m_state(state)
{
    m_report.load = load;
    m_report.scene3d = window.showsScene3d();
    m_warmUpLimit.setSingleShot(true);
    m_warmUpLimit.setInterval(kMaxWarmUpMs);
    connect(&m_warmUpLimit, &QTimer::timeout, this, &StationBench::settle);
    m_duration.setSingleShot(true);
    m_duration.setTimerType(Qt::PreciseTimer);
    m_duration.setInterval(static_cast<int>(std::llround(load.durationS * 1000.0)));
    connect(&m_duration, &QTimer::timeout, this, &StationBench::endMeasuring);
    m_drainLimit.setSingleShot(true);
    m_drainLimit.setInterval(kMaxDrainMs);
    connect(&m_drainLimit, &QTimer::timeout, this, &StationBench::finish);
}

StationBench::~StationBench() { m_window.benchWidget().removeEventFilter(this); }

void StationBench::start()
{
    const StationBenchLoad &load = m_report.load;
    m_window.setTrailSeconds(load.trailS);
    m_window.setSourceDescription(tr("bench: %1 neighbours at %2 RPP/s on %n board(s)", nullptr, load.boards)
                                      .arg(load.neighbours)
                                      .arg(load.rateHz));
    m_window.connectRefreshed(
        this, [this](qint64 takenHostUs, qint64 newestSampleHostUs) { onRefreshed(takenHostUs, newestSampleHostUs); });
    m_window.benchWidget().installEventFilter(this);
    m_startHostUs = hostTimeUs();
    m_warmUpLimit.start();
}

int StationBench::neighboursOnScreen() const { return static_cast<int>(m_window.lastSnapshot().neighbours.size()); }

std::uint64_t StationBench::retainedSamples() const
{
    std::uint64_t count = 0;
    for (const NeighbourView &n : m_window.lastSnapshot().neighbours)
        count += m_state.samples(n.slot, n.neighbourId, std::numeric_limits<qint64>::min()).size();
    return count;
}

StationBench::CpuTimes StationBench::cpuTimes()
{
    return {clockSeconds(CLOCK_PROCESS_CPUTIME_ID), clockSeconds(CLOCK_THREAD_CPUTIME_ID)};
}

void StationBench::onRefreshed(qint64 takenHostUs, qint64 newestSampleHostUs)
{
    // Only stored while measuring: the statistics wait for the end.
    m_newestSampleHostUs = std::max(m_newestSampleHostUs, newestSampleHostUs);
    if (recording()) {
        m_refreshes.push_back({takenHostUs, hostTimeUs(), m_newestSampleHostUs});
        return;
    }
    const StationBenchLoad &load = m_report.load;
    if (m_phase == Phase::WarmingUp && neighboursOnScreen() >= load.neighbours * load.boards)
        settle();
}

void StationBench::settle()
{
    if (m_phase != Phase::WarmingUp)
        return;
    m_phase = Phase::Settling;
    m_warmUpLimit.stop();
    // The neighbours are on screen: their trails are full once the trail's
    // time has passed.
    m_settleStartHostUs = hostTimeUs();
    QTimer::singleShot(settleMs(), Qt::PreciseTimer, this, &StationBench::beginMeasuring);
}

int StationBench::settleMs() const
{
    return std::max(kSettleMs, static_cast<int>(std::llround(m_report.load.trailS * 1000.0)));
}

void StationBench::beginMeasuring()
{
    if (m_phase != Phase::WarmingUp && m_phase != Phase::Settling)
        return;
    // A timer may fire a little before its time on the host clock: the
    // trails are full only once the whole settling time has passed.
    if (const qint64 leftUs = static_cast<qint64>(settleMs()) * 1000 - (hostTimeUs() - m_settleStartHostUs);
        m_phase == Phase::Settling && leftUs > 0) {
        QTimer::singleShot(static_cast<int>((leftUs + 999) / 1000), Qt::PreciseTimer, this,
                           &StationBench::beginMeasuring);
        return;
    }
    m_warmUpLimit.stop();
    m_report.retainedSamplesStart = retainedSamples();
    // Enough room for every refresh and repaint, so that storing one never
    // reallocates while the window is being timed.
    const auto expected = static_cast<std::size_t>(m_report.load.durationS * 1000.0 / m_window.refreshIntervalMs());
    m_refreshes.reserve(2 * expected + 64);
    m_repaints.reserve(4 * expected + 64);
    m_measureStartHostUs = hostTimeUs();
    m_report.warmUpS = static_cast<double>(m_measureStartHostUs - m_startHostUs) / 1e6;
    m_cpuAtStart = cpuTimes();
    m_phase = Phase::Measuring;
    m_duration.start();
}

void StationBench::endMeasuring()
{
    m_measureEndHostUs = hostTimeUs();
    const CpuTimes cpu = cpuTimes();
    const double wallS = static_cast<double>(m_measureEndHostUs - m_measureStartHostUs) / 1e6;
    m_report.measuredS = wallS;
    m_report.cpuShare = wallS > 0.0 ? (cpu.processS - m_cpuAtStart.processS) / wallS : nan();
    m_report.guiCpuShare = wallS > 0.0 ? (cpu.threadS - m_cpuAtStart.threadS) / wallS : nan();
    m_phase = Phase::Draining;
    m_drainLimit.start();
}

bool StationBench::eventFilter(QObject *watched, QEvent *event)
{
    if (!recording() || watched != &m_window.benchWidget() || event->type() != QEvent::UpdateRequest ||
        m_repaintDepth > 0)
        return QObject::eventFilter(watched, event);
    // Delivered here so that it can be timed: in it the window paints every
    // dirty widget (the 3D view and the charts too) and flushes to screen.
    ++m_repaintDepth;
    const qint64 start = hostTimeUs();
    watched->event(event);
    m_repaints.push_back({start, hostTimeUs()});
    --m_repaintDepth;
    // Every sample of the measured time is on screen once a refresh taken
    // after it has been painted.
    if (m_phase == Phase::Draining && !m_refreshes.empty() && m_refreshes.back().takenHostUs >= m_measureEndHostUs &&
        start >= m_refreshes.back().endHostUs)
        QTimer::singleShot(0, this, &StationBench::finish);
    return true;
}

void StationBench::finish()
{
    if (m_phase != Phase::Draining)
        return;
    m_phase = Phase::Done;
    m_drainLimit.stop();
    // Read before the statistics copy the samples.
    m_report.peakRssMb = peakResidentMb();
    m_report.neighboursSeen = neighboursOnScreen();
    for (const BoardView &board : m_window.lastSnapshot().boards)
        m_report.linkFramesLost += board.counters.seqGaps + board.counters.crcErrors + board.counters.malformed;
    computeFrames();
    computeSamples();
    emit finished();
}

void StationBench::computeFrames()
{
    // A frame: one refresh and the repaints after it, up to the next one.
    // Frames count when their refresh began in the measured time; those
    // of the drain only close the last of them.
    std::vector<double> frameMs;
    std::vector<double> refreshMs;
    std::vector<double> repaintMs;
    frameMs.reserve(m_refreshes.size());
    refreshMs.reserve(m_refreshes.size());
    repaintMs.reserve(m_refreshes.size());
    int measuredRefreshes = 0;
    int withoutRepaint = 0;
    std::size_t paint = 0;
    for (std::size_t i = 0; i < m_refreshes.size() && m_refreshes[i].takenHostUs < m_measureEndHostUs; ++i) {
        const Refresh &refresh = m_refreshes[i];
        const bool last = i + 1 == m_refreshes.size();
        const qint64 untilUs = last ? std::numeric_limits<qint64>::max() : m_refreshes[i + 1].takenHostUs;
        ++measuredRefreshes;
        while (paint < m_repaints.size() && m_repaints[paint].startHostUs < refresh.endHostUs)
            ++paint;
        qint64 paintUs = 0;
        bool painted = false;
        for (; paint < m_repaints.size() && m_repaints[paint].startHostUs < untilUs; ++paint) {
            paintUs += m_repaints[paint].endHostUs - m_repaints[paint].startHostUs;
            painted = true;
        }
        if (!painted && !last)
            ++withoutRepaint;
        refreshMs.push_back(msBetween(refresh.takenHostUs, refresh.endHostUs));
        repaintMs.push_back(static_cast<double>(paintUs) / 1000.0);
        frameMs.push_back(refreshMs.back() + repaintMs.back());
    }
    m_report.refreshes = measuredRefreshes;
    m_report.repaints = static_cast<int>(std::count_if(
        m_repaints.begin(), m_repaints.end(), [this](const Repaint &p) { return p.startHostUs < m_measureEndHostUs; }));
    m_report.refreshTicksDue =
        static_cast<int>((m_measureEndHostUs - m_measureStartHostUs) / (m_window.refreshIntervalMs() * 1000));
    m_report.framesCoalesced = std::max(0, m_report.refreshTicksDue - m_report.refreshes) + withoutRepaint;
    m_report.frameTimeMedianMs = percentile(frameMs, 0.5);
    m_report.frameTimeP99Ms = percentile(frameMs, 0.99);
    m_report.frameTimeMaxMs = frameMs.empty() ? nan() : *std::max_element(frameMs.begin(), frameMs.end());
    const double frames = static_cast<double>(measuredRefreshes);
    m_report.cpuMsPerFrame = frames > 0 ? m_report.cpuShare * m_report.measuredS * 1000.0 / frames : nan();
    m_report.guiCpuMsPerFrame = frames > 0 ? m_report.guiCpuShare * m_report.measuredS * 1000.0 / frames : nan();
    m_report.refreshMedianMs = percentile(refreshMs, 0.5);
    m_report.repaintMedianMs = percentile(repaintMs, 0.5);
}

void StationBench::computeSamples()
{
    struct Timed {
        qint64 hostUs;
        qint64 offsetUs; ///< host time minus device time
        int slot;
    };
    std::vector<Timed> timed;
    std::map<int, qint64> bestOffsetUs;
    m_report.retainedSamplesEnd = 0;
    for (const NeighbourView &n : m_window.lastSnapshot().neighbours) {
        const std::vector<NeighbourSample> samples =
            m_state.samples(n.slot, n.neighbourId, std::numeric_limits<qint64>::min());
        m_report.retainedSamplesEnd += samples.size();
        for (const NeighbourSample &s : samples) {
            if (s.hostTimeUs < m_measureStartHostUs || s.hostTimeUs > m_measureEndHostUs)
                continue;
            const qint64 offsetUs = s.hostTimeUs - static_cast<qint64>(s.deviceTimeUs);
            timed.push_back({s.hostTimeUs, offsetUs, n.slot});
            const auto [best, inserted] = bestOffsetUs.try_emplace(n.slot, offsetUs);
            if (!inserted)
                best->second = std::min(best->second, offsetUs);
        }
    }

    // A sample is in every snapshot whose newest sample is at least as new:
    // one pipeline thread stamps and stores them in order. It is on screen
    // at the end of the first repaint after that refresh.
    std::vector<double> latencyMs;
    latencyMs.reserve(timed.size());
    for (const Timed &t : timed) {
        const auto refresh = std::lower_bound(m_refreshes.begin(), m_refreshes.end(), t.hostUs,
                                              [](const Refresh &r, qint64 us) { return r.newestSampleHostUs < us; });
        if (refresh == m_refreshes.end())
            continue;
        const auto repaint = std::lower_bound(m_repaints.begin(), m_repaints.end(), refresh->endHostUs,
                                              [](const Repaint &p, qint64 us) { return p.startHostUs < us; });
        if (repaint != m_repaints.end())
            latencyMs.push_back(msBetween(t.hostUs, repaint->endHostUs));
    }
    m_report.samplesShown = latencyMs.size();
    m_report.latencyP50Ms = percentile(latencyMs, 0.5);
    m_report.latencyP99Ms = percentile(latencyMs, 0.99);

    // The boards stamp frames with their own clock and the station with its
    // own; the difference grows by however late the station reads them.
    // Compared over the first and the last second of samples read (a
    // pipeline that stalls at the end shows in the last ones it read).
    qint64 firstUs = std::numeric_limits<qint64>::max();
    qint64 lastUs = std::numeric_limits<qint64>::min();
    for (const Timed &t : timed) {
        firstUs = std::min(firstUs, t.hostUs);
        lastUs = std::max(lastUs, t.hostUs);
    }
    const qint64 edgeUs = timed.empty() ? 0 : std::min<qint64>(1'000'000, (lastUs - firstUs) / 3);
    std::vector<double> startLateness;
    std::vector<double> endLateness;
    for (const Timed &t : timed) {
        const double lateMs = static_cast<double>(t.offsetUs - bestOffsetUs.at(t.slot)) / 1000.0;
        if (t.hostUs <= firstUs + edgeUs)
            startLateness.push_back(lateMs);
        else if (t.hostUs >= lastUs - edgeUs)
            endLateness.push_back(lateMs);
    }
    m_report.latenessStartMs = percentile(startLateness, 0.5);
    m_report.latenessEndMs = percentile(endLateness, 0.5);
    m_report.sampleRateHz = m_report.measuredS > 0.0 ? static_cast<double>(timed.size()) / m_report.measuredS : nan();
    m_report.backlogGrowth = (m_report.latenessEndMs - m_report.latenessStartMs) / 1000.0 * m_report.sampleRateHz;
}

} // namespace reloki
