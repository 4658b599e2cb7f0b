#include "RatePlot.h"

#include "BoardNames.h"
#include "FlowLayout.h"
#include "ReadableAxis.h"
#include "RollingWindow.h"
#include "StationColours.h"
#include "TimeChartView.h"

#include <QChart>
#include <QCheckBox>
#include <QLabel>
#include <QValueAxis>

#include <cmath>
#include <cstdlib>

namespace reloki {

namespace {

constexpr qint64 kGapUs = TimeChartView::kSilenceGapUs;
/// The rate is a 5 s average: four points a second show all it has.
constexpr qint64 kRateIntervalUs = 250'000;
/// A rate needs this much of a neighbour's reports behind it: two reports
/// a few milliseconds apart at start-up would read as over 100 Hz.
constexpr qint64 kMinRateSpanUs = 1'000'000;
/// Beside the bound by age (the longest window before the newest time
/// drawn, the freeze's when frozen): ten minutes of rate per neighbour.
constexpr std::size_t kMaxRatePoints = 2400;
/// A neighbour gone this long (the window's maximum) leaves the rate plot.
constexpr qint64 kRateForgetUs = static_cast<qint64>(TimeChartView::kMaxWindowSeconds * 1e6);

QString hertz(double value)
{
    return std::isfinite(value) ? QStringLiteral("%1 Hz").arg(value, 5, 'f', 1) : QStringLiteral("\u2014");
}

} // namespace

RatePlot::RatePlot(RollingWindow &window, QWidget *host)
    : TimePlot(window, QStringLiteral("rateTimeAxis")), m_host(host)
{
    m_axis->setObjectName(QStringLiteral("rateAxis"));
    m_chart->addAxis(m_timeAxis, Qt::AlignBottom);
    m_chart->addAxis(m_axis, Qt::AlignLeft);
    m_axis->setRange(0.0, 10.0);
    new ReadableAxis(m_chart, m_axis, tr("Hz"));

    createView(QStringLiteral("rateView"), QStringLiteral("rpp-rate"), host);
}

RatePlot::~RatePlot() = default;

QLayout *RatePlot::createLegend()
{
    m_legend = new FlowLayout;
    m_legend->setContentsMargins(0, 0, 0, 0);
    auto *heading = new QLabel(tr("Rates:"), m_host);
    heading->setObjectName(QStringLiteral("rateLegendHeading"));
    heading->setToolTip(tr("Each neighbour's RPP rate over the last 5 s, in its colour; untick one to hide its "
                           "trace"));
    m_legend->addWidget(heading);
    return m_legend;
}

QRect RatePlot::legendGeometry() const { return m_legend->geometry(); }

void RatePlot::rebuildTraces()
{
    for (auto &[order, trace] : m_rates) {
        trace.series.reset();
        trace.series = makeTrace(trace.colour, QStringLiteral("rate%1_%2").arg(order.first).arg(order.second));
        trace.series->setVisible(trace.visible);
    }
}

QString RatePlot::rateLabel(const KeyOrder &at) const
{
    // The board only matters when several boards see neighbours.
    const bool oneSlot = m_rates.empty() || m_rates.begin()->first.first == std::prev(m_rates.end())->first.first;
    return oneSlot ? QStringLiteral("N%1").arg(at.second)
                   : QStringLiteral("N%1 (%2)").arg(at.second).arg(m_rates.at(at).board);
}

RatePlot::RateTrace &RatePlot::rateTrace(const NeighbourKey &key)
{
    const KeyOrder at = order(key);
    auto it = m_rates.find(at);
    if (it != m_rates.end())
        return it->second;
    RateTrace &trace = m_rates[at];
    const auto hidden = m_hidden.find(at);
    trace.visible = hidden == m_hidden.end() || !hidden->second;
    const QColor colour = StationColours::neighbour(key);
    trace.colour = colour;
    trace.series = makeTrace(colour, QStringLiteral("rate%1_%2").arg(key.slot).arg(key.neighbourId));
    trace.series->setVisible(trace.visible);
    auto *box = new QCheckBox(m_host);
    box->setObjectName(QStringLiteral("rateLegend%1_%2").arg(key.slot).arg(key.neighbourId));
    box->setChecked(trace.visible);
    box->setFont(monospaceFont(m_host->font()));
    QPalette palette = box->palette();
    palette.setColor(QPalette::WindowText, colour);
    box->setPalette(palette);
    connect(box, &QCheckBox::toggled, this, [this, key](bool on) { setNeighbourVisible(key, on); });
    // Legend order is key order: the position of `at` in the map (after the label).
    const int index = static_cast<int>(std::distance(m_rates.begin(), m_rates.find(at)));
    m_legend->insertWidget(1 + index, box);
    box->setVisible(true); // the layout would only show it from the event loop
    trace.legend = box;
    return trace;
}

bool RatePlot::sampleRates(const StationSnapshot &snapshot)
{
    const qint64 now = snapshot.takenHostUs;
    const std::size_t tracesBefore = m_rates.size();
    bool added = false;
    for (const NeighbourView &view : snapshot.neighbours) {
        RateTrace &trace = rateTrace(NeighbourKey{view.slot, view.neighbourId});
        if (const QString board = boardName(snapshot, view.slot); board != trace.board) {
            trace.board = board;
            trace.legend->setToolTip(
                tr("Show or hide the rate of neighbour %1 as %2 hears it").arg(view.neighbourId).arg(board));
        }
        trace.latestHz = view.rateHz;
        // Heard first, again after a silence, or a replay went back.
        if (trace.heardUs < 0 || view.lastSeenHostUs - trace.heardUs > kGapUs || view.lastSeenHostUs < trace.heardUs)
            trace.heardSinceUs = view.lastSeenHostUs;
        trace.heardUs = view.lastSeenHostUs;
        if (!trace.points.empty() && now - trace.points.back().hostTimeUs < kRateIntervalUs)
            continue;
        // Rated only after a new report: a silent neighbour's average
        // falling to zero is no rate, and its silence breaks the trace as
        // it breaks the range.
        if (!trace.points.empty() && view.lastSeenHostUs <= trace.points.back().hostTimeUs)
            continue;
        if (view.lastSeenHostUs - trace.heardSinceUs < kMinRateSpanUs)
            continue;
        const bool breakBefore = !trace.points.empty() && now - trace.points.back().hostTimeUs > kGapUs;
        m_window.noteOrigin(now);
        trace.points.push_back({now, std::isfinite(view.rateHz) ? view.rateHz : kNaN, breakBefore});
        added = true;
        m_window.dropUnshowable(trace.points, kMaxRatePoints);
    }
    if (m_window.isFrozen())
        return added || m_rates.size() != tracesBefore; // what is drawn must stay drawable
    for (auto it = m_rates.begin(); it != m_rates.end();) {
        const bool gone = it->second.points.empty() || now - it->second.points.back().hostTimeUs > kRateForgetUs;
        const bool present = std::any_of(snapshot.neighbours.begin(), snapshot.neighbours.end(), [&](const auto &v) {
            return order(NeighbourKey{v.slot, v.neighbourId}) == it->first;
        });
        if (gone && !present) {
            delete it->second.legend;
            it = m_rates.erase(it);
        } else {
            ++it;
        }
    }
    return added || m_rates.size() != tracesBefore;
}

void RatePlot::draw(qint64 untilUs, double xMin, double xMax)
{
    for (auto &[order, trace] : m_rates) {
        if (trace.visible)
            trace.series->setRuns(decimate(trace.points, untilUs, xMin, xMax));
        else
            trace.series->setRuns({});
    }
}

void RatePlot::updateAxis()
{
    double high = 0.0;
    for (const auto &[order, trace] : m_rates) {
        if (!trace.visible)
            continue;
        for (const QPointF &p : trace.series->drawnPoints())
            high = std::max(high, p.y());
    }
    // From zero to a round number above the fastest neighbour, with a round
    // middle tick too.
    const double step = 2.0 * (high > 40.0 ? 20.0 : 5.0);
    m_axis->setRange(0.0, std::max(10.0, std::ceil(high * 1.1 / step) * step));
}

void RatePlot::updateLegends()
{
    // The values of the newest sample drawn (the freeze's when frozen).
    const bool frozen = m_window.isFrozen();
    const qint64 untilUs = m_window.shownUntilUs();
    for (auto &[order, trace] : m_rates) {
        double rate = frozen ? kNaN : trace.latestHz;
        if (frozen) {
            for (auto it = trace.points.rbegin(); it != trace.points.rend(); ++it) {
                if (it->hostTimeUs <= untilUs) {
                    rate = it->value;
                    break;
                }
            }
        }
        trace.legend->setText(QStringLiteral("%1 %2").arg(rateLabel(order), hertz(rate)));
    }
}

void RatePlot::updateCursor()
{
    const auto time = m_view->cursorTime();
    if (!time || m_rates.empty()) {
        m_view->setCursorText({});
        return;
    }
    const qint64 targetUs = m_window.toHostUs(*time);
    QString html = QStringLiteral("<table style='background-color:rgba(255,255,255,220)' cellspacing=0 cellpadding=1>"
                                  "<tr><td colspan=2><b>t = %1 s</b></td></tr>")
                       .arg(*time, 0, 'f', 2);
    for (const auto &[order, trace] : m_rates) {
        if (!trace.visible || trace.points.empty())
            continue;
        const auto it = nearest(trace.points, targetUs);
        // Only a point near the cursor: a neighbour absent then has no rate.
        const double rate = std::llabs(it->hostTimeUs - targetUs) <= kGapUs ? it->value : kNaN;
        html += QStringLiteral("<tr><td style='color:%1'>%2</td><td align=right>%3</td></tr>")
                    .arg(trace.colour.name(), rateLabel(order), hertz(rate).trimmed());
    }
    html += QStringLiteral("</table>");
    m_view->setCursorText(html);
}

void RatePlot::clear()
{
    for (auto &[order, trace] : m_rates)
        trace.points.clear();
}

void RatePlot::dropFrom(qint64 hostUs)
{
    for (auto &[order, trace] : m_rates)
        std::erase_if(trace.points, [hostUs](const auto &point) { return point.hostTimeUs >= hostUs; });
}

void RatePlot::setNeighbourVisible(const NeighbourKey &key, bool visible)
{
    m_hidden[order(key)] = !visible;
    const auto it = m_rates.find(order(key));
    if (it == m_rates.end())
        return;
    it->second.visible = visible;
    it->second.series->setVisible(visible);
    if (it->second.legend->isChecked() != visible)
        it->second.legend->setChecked(visible);
    emit visibilityChanged();
}

bool RatePlot::isNeighbourVisible(const NeighbourKey &key) const
{
    const auto it = m_hidden.find(order(key));
    return it == m_hidden.end() || !it->second;
}

std::vector<NeighbourKey> RatePlot::hiddenNeighbours() const
{
    std::vector<NeighbourKey> hidden;
    for (const auto &[at, isHidden] : m_hidden) {
        if (isHidden)
            hidden.push_back(NeighbourKey{at.first, at.second});
    }
    return hidden;
}

void RatePlot::setHiddenNeighbours(const std::vector<NeighbourKey> &hide)
{
    for (const auto &[at, isHidden] : std::map<KeyOrder, bool>(m_hidden))
        setNeighbourVisible(NeighbourKey{at.first, at.second}, true);
    for (const NeighbourKey &key : hide)
        setNeighbourVisible(key, false);
}

std::size_t RatePlot::bufferedCount(const NeighbourKey &key) const
{
    const auto it = m_rates.find(order(key));
    return it == m_rates.end() ? 0 : it->second.points.size();
}

std::vector<NeighbourKey> RatePlot::neighbours() const
{
    std::vector<NeighbourKey> keys;
    for (const auto &[at, trace] : m_rates)
        keys.push_back(NeighbourKey{at.first, at.second});
    return keys;
}

std::optional<QColor> RatePlot::colourOf(const NeighbourKey &key) const
{
    const auto it = m_rates.find(order(key));
    return it == m_rates.end() ? std::nullopt : std::optional<QColor>(it->second.colour);
}

QList<QPointF> RatePlot::drawnPoints(const NeighbourKey &key) const
{
    const auto it = m_rates.find(order(key));
    return it == m_rates.end() ? QList<QPointF>() : it->second.series->drawnPoints();
}

int RatePlot::drawnRunCount(const NeighbourKey &key) const
{
    const auto it = m_rates.find(order(key));
    return it == m_rates.end() ? 0 : it->second.series->drawnRunCount();
}

} // namespace reloki
