#include "ReplayMemoryBench.h"

#include "BenchFigures.h"
#include "BenchWindow.h"
#include "ReplayController.h"
#include "StationState.h"

#include <QComboBox>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <algorithm>

namespace reloki {

namespace {

constexpr int kSampleIntervalMs = 50;
// After the last frame: enough refreshes for the views to take it in.
constexpr int kSettleMs = 300;

} // namespace

double ReplayMemoryReport::growthPercent() const
{
    if (rssPassEndMb.empty() || !(rssFilledMb > 0.0))
        return bench::nan();
    return 100.0 * (rssPassEndMb.front() - rssFilledMb) / rssFilledMb;
}

double ReplayMemoryReport::laterPassesGrowthPercent() const
{
    if (rssPassEndMb.size() < 2 || rssPassEndMb.front() <= 0.0)
        return bench::nan();
    return 100.0 * (rssPassEndMb.back() - rssPassEndMb.front()) / rssPassEndMb.front();
}

QString ReplayMemoryReport::table() const
{
    QString text = QStringLiteral("reloki-station --bench --replay %1: %2 s replayed %3 as fast as possible into "
                                  "the live views, 3D view %4\n")
                       .arg(path, bench::figure(sessionS, 0),
                            passes == 1 ? QStringLiteral("once") : QStringLiteral("%1 times").arg(passes),
                            scene3d ? QStringLiteral("on") : QStringLiteral("off"));
    if (!finished)
        text += QStringLiteral("the replay did not reach the recording's end on every pass: the figures are partial\n");
    const auto row = [&text](const QString &name, const QString &value, const QString &budget) {
        text += bench::tableRow(name, value, budget, 40, 12);
    };
    row(QStringLiteral("figure"), QStringLiteral("value"), QStringLiteral("budget"));
    row(QStringLiteral("replay wall time (s)"), bench::figure(replayWallS, 1), QString());
    row(QStringLiteral("replay speed (x real time)"), bench::figure(speedup(), 0), QString());
    row(QStringLiteral("view refreshes"), QString::number(refreshes), QString());
    row(QStringLiteral("resident at the start (MB)"), bench::figure(rssOpenMb, 1), QString());
    row(QStringLiteral("resident, histories full (MB)"), bench::figure(rssFilledMb, 1),
        QStringLiteral("at %1 s of the session").arg(bench::figure(filledAtS, 0)));
    row(QStringLiteral("resident at the end of pass 1 (MB)"),
        bench::figure(rssPassEndMb.empty() ? bench::nan() : rssPassEndMb.front(), 1), QString());
    row(QStringLiteral("growth, histories full -> end of pass 1 (%)"), bench::figure(growthPercent(), 1),
        QStringLiteral("< %1").arg(kBudgetGrowthPercent, 0, 'f', 0));
    if (passes > 1) {
        row(QStringLiteral("resident at the end of pass %1 (MB)").arg(passes), bench::figure(rssEndMb, 1), QString());
        row(QStringLiteral("growth, end of pass 1 -> pass %1 (%)").arg(passes),
            bench::figure(laterPassesGrowthPercent(), 1), QString());
    }
    row(QStringLiteral("peak memory (MB, VmHWM)"), bench::figure(peakRssMb, 1), QString());
    return text;
}

QString ReplayMemoryReport::json() const
{
    QJsonObject object;
    object.insert(QStringLiteral("path"), path);
    object.insert(QStringLiteral("scene3d"), scene3d);
    object.insert(QStringLiteral("finished"), finished);
    object.insert(QStringLiteral("session_s"), bench::jsonNumber(sessionS));
    object.insert(QStringLiteral("replay_wall_s"), bench::jsonNumber(replayWallS));
    object.insert(QStringLiteral("replay_speedup"), bench::jsonNumber(speedup()));
    object.insert(QStringLiteral("refreshes"), refreshes);
    object.insert(QStringLiteral("filled_at_s"), bench::jsonNumber(filledAtS));
    object.insert(QStringLiteral("rss_start_mb"), bench::jsonNumber(rssOpenMb));
    object.insert(QStringLiteral("rss_filled_mb"), bench::jsonNumber(rssFilledMb));
    object.insert(QStringLiteral("rss_end_mb"), bench::jsonNumber(rssEndMb));
    object.insert(QStringLiteral("rss_growth_percent"), bench::jsonNumber(growthPercent()));
    object.insert(QStringLiteral("peak_rss_mb"), bench::jsonNumber(peakRssMb));
    object.insert(QStringLiteral("passes"), passes);
    QJsonArray passEnds;
    for (double mb : rssPassEndMb)
        passEnds.append(bench::jsonNumber(mb));
    object.insert(QStringLiteral("rss_pass_end_mb"), passEnds);
    object.insert(QStringLiteral("later_passes_growth_percent"), bench::jsonNumber(laterPassesGrowthPercent()));
    return QString::fromUtf8(QJsonDocument(object).toJson(QJsonDocument::Compact));
}

ReplayMemoryBench::ReplayMemoryBench(BenchWindow &window, ReplayController &replay, const StationState &state,
                                     int passes, bool scene3d, QObject *parent)
    : QObject(parent), m_window(window), m_replay(replay), m_state(state)
{
    m_report.passes = passes;
    m_report.scene3d = scene3d;
    m_sampler.setInterval(kSampleIntervalMs);
    connect(&m_sampler, &QTimer::timeout, this, &ReplayMemoryBench::sample);
}

void ReplayMemoryBench::start()
{
    connect(&m_replay, &ReplayController::opened, this, &ReplayMemoryBench::onOpened);
    connect(&m_replay, &ReplayController::finished, this, [this] {
        if (m_ending)
            return;
        m_ending = true;
        m_replayMs += m_clock.elapsed() - m_passStartMs;
        QTimer::singleShot(kSettleMs, this, &ReplayMemoryBench::onPassEnded);
    });
    connect(&m_replay, &ReplayController::failed, this, [this] { finish(); });
    m_window.connectRefreshed(this, [this](qint64, qint64) {
        if (m_clock.isValid())
            ++m_report.refreshes;
    });
}

void ReplayMemoryBench::onOpened()
{
    m_report.path = m_replay.path();
    const qint64 durationUs = m_replay.endUs() - m_replay.startUs();
    m_report.sessionS = static_cast<double>(durationUs) / 1e6;
    // Each neighbour's history spans the state's retention; twice that
    // (or a tenth of a long session) into the replay every history is full
    // and what the views hold no longer grows with the session.
    const qint64 retentionUs = m_state.limits().retentionUs;
    const qint64 filledUs = std::min(durationUs / 2, std::max(2 * retentionUs, durationUs / 10));
    m_report.filledAtS = static_cast<double>(filledUs) / 1e6;
    QComboBox *speed = m_replay.speedCombo();
    speed->setCurrentIndex(speed->count() - 1); // max: as fast as possible
    m_report.rssOpenMb = bench::residentMb();
    m_clock.start();
    m_passStartMs = 0;
    m_sampler.start();
}

void ReplayMemoryBench::onPassEnded()
{
    m_ending = false;
    sample();
    m_report.rssPassEndMb.push_back(m_samples.back().rssMb);
    if (static_cast<int>(m_report.rssPassEndMb.size()) < m_report.passes) {
        m_passStartMs = m_clock.elapsed();
        m_replay.togglePlaying(); // at the end: plays from the start again
        return;
    }
    m_report.finished = true;
    finish();
}

void ReplayMemoryBench::sample() { m_samples.push_back({m_replay.positionUs(), bench::residentMb()}); }

void ReplayMemoryBench::finish()
{
    // The replaying time alone: the settling after each pass is left out.
    m_report.replayWallS = static_cast<double>(m_replayMs) / 1000.0;
    if (!m_report.finished && m_clock.isValid())
        sample();
    m_sampler.stop();
    const qint64 filledAtUs = m_replay.startUs() + static_cast<qint64>(m_report.filledAtS * 1e6);
    const auto filled = std::find_if(m_samples.begin(), m_samples.end(),
                                     [filledAtUs](const Sample &s) { return s.positionUs >= filledAtUs; });
    m_report.rssFilledMb = filled != m_samples.end() ? filled->rssMb : bench::nan();
    // The first sample past that point: the GUI thread samples between
    // refreshes, so on a fast replay it can fall well after it.
    if (filled != m_samples.end())
        m_report.filledAtS = static_cast<double>(filled->positionUs - m_replay.startUs()) / 1e6;
    m_report.rssEndMb = m_samples.empty() ? bench::nan() : m_samples.back().rssMb; // the last pass's end when finished
    m_report.peakRssMb = bench::peakResidentMb();
    emit finished();
}

} // namespace reloki
