#include "RangeRateChart.h"

#include "FlowLayout.h"

#include "ElidedLabel.h"
#include "MinMaxDecimator.h"
#include "RollingWindow.h"
#include "TimeChartView.h"

#include <QChart>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFontMetrics>
#include <QGraphicsLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QSplitter>
#include <QToolButton>
#include <QVBoxLayout>
#include <QValueAxis>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace reloki {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr qint64 kGapUs = TimeChartView::kSilenceGapUs;
constexpr double kDefaultWindowS = 30.0;
/// The range buffer outlives the state's retention while frozen, not forever.
constexpr std::size_t kMaxRanges = 120'000;
/// The rate is a 5 s average: four points a second show all it has.
constexpr qint64 kRateIntervalUs = 250'000;
/// Ten minutes of rate per neighbour (a long freeze), then the oldest go.
constexpr std::size_t kMaxRatePoints = 2400;
/// A neighbour gone this long (the window's maximum) leaves the rate plot.
constexpr qint64 kRateForgetUs = static_cast<qint64>(TimeChartView::kMaxWindowSeconds * 1e6);
constexpr double kMinRangeSpanM = 0.5;
constexpr double kTickSpacingPx = 26.0;
constexpr int kMaxRangeTicks = 6;
constexpr double kRangeLimitM = 10'000.0;

QString metres(double value)
{
    return std::isfinite(value) ? QStringLiteral("%1 m").arg(value, 0, 'f', 2) : QStringLiteral("\u2014");
}

QString hertz(double value)
{
    return std::isfinite(value) ? QStringLiteral("%1 Hz").arg(value, 5, 'f', 1) : QStringLiteral("\u2014");
}

template <typename Points>
auto nearest(const Points &points, qint64 targetUs)
{
    auto it = std::lower_bound(points.begin(), points.end(), targetUs,
                               [](const auto &p, qint64 t) { return p.hostTimeUs < t; });
    if (it == points.end() ||
        (it != points.begin() && targetUs - std::prev(it)->hostTimeUs < it->hostTimeUs - targetUs))
        it = it == points.begin() ? it : std::prev(it);
    return it;
}

void styleChart(QChart *chart)
{
    chart->legend()->hide(); // the widgets around the plot are the legend, with values
    chart->setMargins(QMargins(2, 2, 2, 2));
    chart->layout()->setContentsMargins(0, 0, 0, 0);
    chart->setBackgroundRoundness(0);
}

void styleTimeAxis(QValueAxis *axis, const QString &name)
{
    axis->setObjectName(name);
    axis->setLabelFormat(QStringLiteral("%.1f"));
    axis->setTickCount(7);
}

} // namespace

QColor RangeRateChart::neighbourColour(std::uint16_t neighbourId)
{
    // Tableau 10, distinct under common colour-vision deficiencies.
    static const std::array<QColor, 10> colours{{
        QColor(31, 119, 180),
        QColor(255, 127, 14),
        QColor(44, 160, 44),
        QColor(214, 39, 40),
        QColor(148, 103, 189),
        QColor(140, 86, 75),
        QColor(227, 119, 194),
        QColor(127, 127, 127),
        QColor(188, 189, 34),
        QColor(23, 190, 207),
    }};
    return colours[neighbourId % colours.size()];
}

RangeRateChart::RangeRateChart(const StationState &state, NeighbourSelection &selection, QWidget *parent)
    : QWidget(parent), m_state(state), m_selection(selection), m_colours(&RangeRateChart::neighbourColour),
      m_window(new RollingWindow(QStringLiteral("rangeRate"), kDefaultWindowS, tr("Drop the buffered ranges and rates"),
                                 this)),
      m_useOpenGl(TimeChartView::openGlSeriesPay()), m_rangeChart(new QChart),
      m_rangeTimeAxis(new QValueAxis(m_rangeChart)), m_rangeAxis(new QValueAxis(m_rangeChart)), m_rateChart(new QChart),
      m_rateTimeAxis(new QValueAxis(m_rateChart)), m_rateAxis(new QValueAxis(m_rateChart))
{
    setObjectName(QStringLiteral("rangeRateChart"));

    styleChart(m_rangeChart);
    styleChart(m_rateChart);
    styleTimeAxis(m_rangeTimeAxis, QStringLiteral("rangeTimeAxis"));
    styleTimeAxis(m_rateTimeAxis, QStringLiteral("rateTimeAxis"));
    m_rateTimeAxis->setTitleText(tr("time (s)"));
    m_rangeAxis->setObjectName(QStringLiteral("rangeAxis"));
    m_rangeAxis->setTitleText(tr("range (m)"));
    m_rangeAxis->setLabelFormat(QStringLiteral("%.2f"));
    m_rangeAxis->setTickCount(6);
    m_rateAxis->setObjectName(QStringLiteral("rateAxis"));
    // A short title and three ticks: the plot is short, and Qt Charts
    // elides what does not fit to "...".
    m_rateAxis->setTitleText(tr("rate (Hz)"));
    m_rateAxis->setLabelFormat(QStringLiteral("%.0f"));
    m_rateAxis->setTickCount(3);
    m_rangeChart->addAxis(m_rangeTimeAxis, Qt::AlignBottom);
    m_rangeChart->addAxis(m_rangeAxis, Qt::AlignLeft);
    m_rateChart->addAxis(m_rateTimeAxis, Qt::AlignBottom);
    m_rateChart->addAxis(m_rateAxis, Qt::AlignLeft);
    m_rangeAxis->setRange(m_rangeMinM, m_rangeMaxM);
    m_rateAxis->setRange(0.0, 10.0);

    m_rangeView = new TimeChartView(m_rangeChart, m_rangeTimeAxis, this);
    m_rangeView->setObjectName(QStringLiteral("rangeView"));
    m_rangeView->setMinimumSize(320, 120);
    m_rangeView->setExportName(QStringLiteral("range"));
    // As many range ticks as the plot's height leaves room for: Qt Charts
    // elides labels that would touch to "...".
    connect(m_rangeChart, &QChart::plotAreaChanged, this, [this](const QRectF &plot) {
        m_rangeAxis->setTickCount(std::clamp(static_cast<int>(plot.height() / kTickSpacingPx) + 1, 2, kMaxRangeTicks));
    });
    m_rateView = new TimeChartView(m_rateChart, m_rateTimeAxis, this);
    m_rateView->setObjectName(QStringLiteral("rateView"));
    m_rateView->setMinimumSize(320, 120);
    m_rateView->setExportName(QStringLiteral("rpp-rate"));
    m_rateView->setExportPicture([this] { return ratePicture(); });
    rebuildSeries();

    // Elided in a narrow dock, the whole title in its tooltip: the controls
    // beside it keep their room.
    m_title = new ElidedLabel(this);
    m_title->setObjectName(QStringLiteral("rangeRateTitle"));
    m_rangeValue = new QLabel(this);
    m_rangeValue->setObjectName(QStringLiteral("rangeValue"));
    m_rangeValue->setToolTip(tr("The latest range of the selected neighbour"));
    QFont mono = font();
    mono.setFamily(QStringLiteral("monospace"));
    mono.setStyleHint(QFont::TypeWriter);
    m_rangeValue->setFont(mono);
    // Room for the widest value, so live values never shift the controls.
    const QFontMetrics metrics(mono);
    m_rangeValue->setMinimumWidth(
        std::max(metrics.horizontalAdvance(tr("TWR failed")), metrics.horizontalAdvance(metres(9999.99))) + 4);

    m_fixedButton = new QToolButton(this);
    m_fixedButton->setObjectName(QStringLiteral("rangeFixedLimits"));
    m_fixedButton->setText(tr("Fixed"));
    m_fixedButton->setToolTip(tr("Fixed range limits instead of autoscaling to the samples in view"));
    m_fixedButton->setCheckable(true);
    auto makeLimit = [this](const QString &name, double value, const QString &tip) {
        auto *spin = new QDoubleSpinBox(this);
        spin->setObjectName(name);
        spin->setRange(-kRangeLimitM, kRangeLimitM);
        spin->setDecimals(1);
        spin->setSingleStep(0.5);
        spin->setSuffix(tr(" m"));
        spin->setValue(value);
        spin->setToolTip(tip);
        return spin;
    };
    m_minSpin = makeLimit(QStringLiteral("rangeMin"), m_rangeMinM, tr("Bottom of the fixed range axis"));
    m_maxSpin = makeLimit(QStringLiteral("rangeMax"), m_rangeMaxM, tr("Top of the fixed range axis"));

    auto *controls = new QHBoxLayout;
    controls->addWidget(m_title, 1);
    controls->addWidget(m_rangeValue);
    controls->addSpacing(8);
    controls->addWidget(m_fixedButton);
    controls->addWidget(m_minSpin);
    controls->addWidget(m_maxSpin);
    controls->addSpacing(8);
    m_window->addControls(controls);

    auto *splitter = new QSplitter(Qt::Vertical, this);
    splitter->setObjectName(QStringLiteral("rangeRateSplitter"));
    splitter->setChildrenCollapsible(false);
    splitter->addWidget(m_rangeView);
    splitter->addWidget(m_rateView);
    splitter->setStretchFactor(0, 1);
    splitter->setStretchFactor(1, 1);

    m_rateLegend = new FlowLayout;
    m_rateLegend->setContentsMargins(0, 0, 0, 0);
    m_rateLegend->addWidget(new QLabel(tr("Rates:"), this));

    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->setSpacing(2);
    layout->addLayout(controls);
    layout->addWidget(splitter, 1);
    layout->addLayout(m_rateLegend);

    connect(m_window, &RollingWindow::redrawNeeded, this, &RangeRateChart::redraw);
    connect(m_window, &RollingWindow::clearRequested, this, &RangeRateChart::clear);
    connect(m_fixedButton, &QToolButton::toggled, this, &RangeRateChart::setRangeFixed);
    connect(m_minSpin, &QDoubleSpinBox::valueChanged, this, [this](double min) { setRangeLimits(min, m_rangeMaxM); });
    connect(m_maxSpin, &QDoubleSpinBox::valueChanged, this, [this](double max) { setRangeLimits(m_rangeMinM, max); });
    for (TimeChartView *view : {m_rangeView, m_rateView}) {
        TimeChartView *other = view == m_rangeView ? m_rateView : m_rangeView;
        connect(view, &TimeChartView::userZoomed, this, [this, view] { followUserZoom(view); });
        // One cursor time across both plots.
        connect(view, &TimeChartView::cursorMoved, this, [this, other](double time) {
            other->setCursorTime(time);
            updateRangeCursor();
            updateRateCursor();
        });
        connect(view, &TimeChartView::cursorLeft, this, [this, other] {
            other->setCursorTime(std::nullopt);
            updateRangeCursor();
            updateRateCursor();
        });
    }
    connect(&m_selection, &NeighbourSelection::selectionChanged, this, &RangeRateChart::onSelectionChanged);

    applyTimeRange(-m_window->seconds(), 0.0);
    updateLimitControls();
    onSelectionChanged();
}

RangeRateChart::~RangeRateChart() = default;

std::unique_ptr<TraceSeries> RangeRateChart::makeTrace(QChart *chart, QValueAxis *yAxis, const QColor &colour,
                                                       const QString &name) const
{
    QValueAxis *xAxis = chart == m_rangeChart ? m_rangeTimeAxis : m_rateTimeAxis;
    return std::make_unique<TraceSeries>(chart, xAxis, yAxis, colour, name, m_useOpenGl);
}

void RangeRateChart::rebuildSeries()
{
    m_rangeTrace.reset(); // removes the old series first
    m_rangeTrace = makeTrace(m_rangeChart, m_rangeAxis, rangeColour(), QStringLiteral("range"));
    for (auto &[order, trace] : m_rates) {
        trace.series.reset();
        trace.series = makeTrace(m_rateChart, m_rateAxis, m_colours(order.second),
                                 QStringLiteral("rate%1_%2").arg(order.first).arg(order.second));
        trace.series->setVisible(trace.visible);
    }
}

void RangeRateChart::setUseOpenGl(bool useOpenGl)
{
    if (useOpenGl == m_useOpenGl)
        return;
    m_useOpenGl = useOpenGl;
    rebuildSeries();
    redraw();
}

void RangeRateChart::setNeighbourColours(NeighbourColours colours)
{
    m_colours = colours ? std::move(colours) : NeighbourColours(&RangeRateChart::neighbourColour);
    rebuildSeries();
    for (auto &[order, trace] : m_rates) {
        QPalette palette = trace.legend->palette();
        palette.setColor(QPalette::WindowText, m_colours(order.second));
        trace.legend->setPalette(palette);
    }
    redraw();
}

QColor RangeRateChart::rangeColour() const
{
    // The selected neighbour's colour, as in its rate trace and the other views.
    return m_key ? m_colours(m_key->neighbourId) : QColor(31, 119, 180);
}

QString RangeRateChart::rateLabel(const KeyOrder &at) const
{
    // The board only matters when several boards see neighbours.
    const bool oneSlot = m_rates.empty() || m_rates.begin()->first.first == std::prev(m_rates.end())->first.first;
    return oneSlot ? QStringLiteral("N%1").arg(at.second) : QStringLiteral("N%1@%2").arg(at.second).arg(at.first);
}

void RangeRateChart::onSelectionChanged()
{
    const auto &selected = m_selection.selected();
    if (selected == m_key && !m_title->text().isEmpty())
        return;
    m_key = selected;
    m_ranges.clear();
    m_window->restart(true); // both plots count from the oldest data either holds
    if (m_rangeTrace)
        m_rangeTrace->setColour(rangeColour());
    if (m_key) {
        m_title->setText(tr("Neighbour %1 \u00b7 slot %2").arg(m_key->neighbourId).arg(m_key->slot));
    } else {
        m_title->setText(tr("No neighbour selected: pick one in the table or the 3D view"));
    }
    // The history the station still holds shows at once.
    pullRanges();
    redraw();
}

void RangeRateChart::pullRanges()
{
    if (!m_key)
        return;
    const std::vector<NeighbourSample> fresh =
        m_state.samples(m_key->slot, m_key->neighbourId, m_window->lastSampleUs());
    for (const NeighbourSample &sample : fresh) {
        const double range = sample.twrOk && std::isfinite(sample.rangeM) ? sample.rangeM : kNaN;
        const bool breakBefore =
            !m_ranges.empty() && TimeChartView::startsGap(sample.newSegment, sample.hostTimeUs, sample.rppSeq,
                                                          m_ranges.back().hostTimeUs, m_ranges.back().rppSeq);
        m_window->noteOrigin(sample.hostTimeUs);
        m_ranges.push_back({sample.hostTimeUs, range, breakBefore, sample.rppSeq});
        m_window->noteSample(sample.hostTimeUs);
    }
    while (m_ranges.size() > kMaxRanges)
        m_ranges.pop_front();
}

RangeRateChart::RateTrace &RangeRateChart::rateTrace(const NeighbourKey &key)
{
    const KeyOrder at = order(key);
    auto it = m_rates.find(at);
    if (it != m_rates.end())
        return it->second;
    RateTrace &trace = m_rates[at];
    const auto hidden = m_hidden.find(at);
    trace.visible = hidden == m_hidden.end() || !hidden->second;
    const QColor colour = m_colours(key.neighbourId);
    trace.series =
        makeTrace(m_rateChart, m_rateAxis, colour, QStringLiteral("rate%1_%2").arg(key.slot).arg(key.neighbourId));
    trace.series->setVisible(trace.visible);
    auto *box = new QCheckBox(this);
    box->setObjectName(QStringLiteral("rateLegend%1_%2").arg(key.slot).arg(key.neighbourId));
    box->setChecked(trace.visible);
    QFont mono = font();
    mono.setFamily(QStringLiteral("monospace"));
    mono.setStyleHint(QFont::TypeWriter);
    box->setFont(mono);
    box->setToolTip(tr("Show or hide the rate of neighbour %1 (slot %2)").arg(key.neighbourId).arg(key.slot));
    QPalette palette = box->palette();
    palette.setColor(QPalette::WindowText, colour);
    box->setPalette(palette);
    connect(box, &QCheckBox::toggled, this, [this, key](bool on) { setNeighbourVisible(key, on); });
    // Legend order is key order: the position of `at` in the map (after the label).
    const int index = static_cast<int>(std::distance(m_rates.begin(), m_rates.find(at)));
    m_rateLegend->insertWidget(1 + index, box);
    box->setVisible(true); // the layout would only show it from the event loop
    trace.legend = box;
    return trace;
}

void RangeRateChart::sampleRates(const StationSnapshot &snapshot)
{
    const qint64 now = snapshot.takenHostUs;
    for (const NeighbourView &view : snapshot.neighbours) {
        RateTrace &trace = rateTrace(NeighbourKey{view.slot, view.neighbourId});
        trace.latestHz = view.rateHz;
        if (!trace.points.empty() && now - trace.points.back().hostTimeUs < kRateIntervalUs)
            continue;
        const bool breakBefore = !trace.points.empty() && now - trace.points.back().hostTimeUs > kGapUs;
        m_window->noteOrigin(now);
        trace.points.push_back({now, std::isfinite(view.rateHz) ? view.rateHz : kNaN, breakBefore});
        while (trace.points.size() > kMaxRatePoints)
            trace.points.pop_front();
    }
    if (m_window->isFrozen())
        return; // what is drawn must stay drawable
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
}

void RangeRateChart::refresh(const StationSnapshot &snapshot)
{
    m_window->setNow(snapshot.takenHostUs);
    pullRanges();
    sampleRates(snapshot);
    if (m_window->isFrozen())
        return;
    if (m_key)
        m_window->noteOrigin(snapshot.takenHostUs);
    redraw();
}

void RangeRateChart::redraw()
{
    const qint64 untilUs = m_window->drawnUntilUs();
    if (m_window->isLive()) {
        // Emptied first, as the phase chart does: moving the axis would redo
        // the geometry of points about to be replaced.
        m_rangeTrace->setRuns({});
        for (auto &[order, trace] : m_rates)
            trace.series->setRuns({});
        const auto [min, max] = m_window->liveRange();
        applyTimeRange(min, max);
    }
    const double xMin = m_rangeTimeAxis->min();
    const double xMax = m_rangeTimeAxis->max();
    std::vector<MinMaxDecimator::Point> points;
    auto decimate = [&](const std::deque<Point> &source, const QChart *chart) {
        points.clear();
        for (const Point &p : source) {
            if (p.hostTimeUs > untilUs)
                break;
            points.push_back({m_window->toSeconds(p.hostTimeUs), p.value, p.breakBefore});
        }
        const int columns = std::max(1, static_cast<int>(chart->plotArea().width()));
        return MinMaxDecimator::decimate(points, xMin, xMax, columns);
    };
    m_rangeTrace->setRuns(decimate(m_ranges, m_rangeChart));
    for (auto &[order, trace] : m_rates) {
        if (trace.visible)
            trace.series->setRuns(decimate(trace.points, m_rateChart));
        else
            trace.series->setRuns({});
    }
    updateRangeAxis();
    updateRateAxis();
    updateLegends();
    updateRangeCursor();
    updateRateCursor();
}

void RangeRateChart::followUserZoom(TimeChartView *from)
{
    const QValueAxis *source = from == m_rangeView ? m_rangeTimeAxis : m_rateTimeAxis;
    m_window->leaveLive();
    applyTimeRange(source->min(), source->max());
    redraw(); // the new range, from the buffers (up to the freeze when frozen)
}

void RangeRateChart::applyTimeRange(double min, double max)
{
    m_rangeTimeAxis->setRange(min, max);
    m_rateTimeAxis->setRange(min, max);
}

void RangeRateChart::updateRangeAxis()
{
    if (m_rangeFixed) {
        m_rangeAxis->setRange(m_rangeMinM, m_rangeMaxM);
        return;
    }
    // The samples drawn (the decimated ones keep every extreme).
    double low = std::numeric_limits<double>::infinity();
    double high = -low;
    for (const QPointF &p : m_rangeTrace->drawnPoints()) {
        low = std::min(low, p.y());
        high = std::max(high, p.y());
    }
    if (!std::isfinite(low))
        return; // nothing in view: keep the last scale rather than jump
    const double centre = (low + high) / 2.0;
    const double span = std::max((high - low) * 1.1, kMinRangeSpanM);
    m_rangeAxis->setRange(centre - span / 2.0, centre + span / 2.0);
}

void RangeRateChart::updateRateAxis()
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
    m_rateAxis->setRange(0.0, std::max(10.0, std::ceil(high * 1.1 / step) * step));
}

void RangeRateChart::updateLegends()
{
    // The values of the newest sample drawn (the freeze's when frozen).
    const bool frozen = m_window->isFrozen();
    const qint64 untilUs = m_window->shownUntilUs();
    double range = kNaN;
    for (auto it = m_ranges.rbegin(); it != m_ranges.rend(); ++it) {
        if (it->hostTimeUs <= untilUs) {
            range = it->value;
            break;
        }
    }
    QString shownRange = QStringLiteral("\u2014");
    if (!m_ranges.empty())
        shownRange = std::isfinite(range) ? metres(range) : tr("TWR failed");
    m_rangeValue->setText(m_key ? shownRange : QString());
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

void RangeRateChart::updateRangeCursor()
{
    const auto time = m_rangeView->cursorTime();
    if (!time || m_ranges.empty()) {
        m_rangeView->setCursorText({});
        return;
    }
    const qint64 targetUs = m_window->toHostUs(*time);
    const auto it = nearest(m_ranges, targetUs);
    const QString value = std::isfinite(it->value) ? metres(it->value) : tr("TWR failed");
    m_rangeView->setCursorText(
        QStringLiteral("<table style='background-color:rgba(255,255,255,220)' cellspacing=0 "
                       "cellpadding=1><tr><td><b>t = %1 s</b></td></tr><tr><td>%2</td></tr></table>")
            .arg(m_window->toSeconds(it->hostTimeUs), 0, 'f', 2)
            .arg(value.toHtmlEscaped()));
}

void RangeRateChart::updateRateCursor()
{
    const auto time = m_rateView->cursorTime();
    if (!time || m_rates.empty()) {
        m_rateView->setCursorText({});
        return;
    }
    const qint64 targetUs = m_window->toHostUs(*time);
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
                    .arg(m_colours(order.second).name(), rateLabel(order), hertz(rate).trimmed());
    }
    html += QStringLiteral("</table>");
    m_rateView->setCursorText(html);
}

void RangeRateChart::updateLimitControls()
{
    m_minSpin->setEnabled(m_rangeFixed);
    m_maxSpin->setEnabled(m_rangeFixed);
}

void RangeRateChart::setWindowSeconds(double seconds) { m_window->setSeconds(seconds); }

double RangeRateChart::windowSeconds() const { return m_window->seconds(); }

void RangeRateChart::setFrozen(bool frozen) { m_window->setFrozen(frozen); }

bool RangeRateChart::isFrozen() const { return m_window->isFrozen(); }

void RangeRateChart::jumpToLive() { m_window->jumpToLive(); }

bool RangeRateChart::isLive() const { return m_window->isLive(); }

void RangeRateChart::clear()
{
    m_ranges.clear();
    for (auto &[order, trace] : m_rates)
        trace.points.clear();
    m_window->cleared();
    redraw();
}

void RangeRateChart::setRangeFixed(bool fixed)
{
    m_rangeFixed = fixed;
    if (m_fixedButton->isChecked() != fixed)
        m_fixedButton->setChecked(fixed);
    updateRangeAxis();
    updateLimitControls();
}

void RangeRateChart::setRangeLimits(double minM, double maxM)
{
    if (!std::isfinite(minM) || !std::isfinite(maxM) || minM >= maxM)
        return;
    m_rangeMinM = std::clamp(minM, -kRangeLimitM, kRangeLimitM);
    m_rangeMaxM = std::clamp(maxM, -kRangeLimitM, kRangeLimitM);
    const QSignalBlocker blockMin(m_minSpin);
    const QSignalBlocker blockMax(m_maxSpin);
    m_minSpin->setValue(m_rangeMinM);
    m_maxSpin->setValue(m_rangeMaxM);
    updateRangeAxis();
}

std::pair<double, double> RangeRateChart::rangeAxisRange() const { return {m_rangeAxis->min(), m_rangeAxis->max()}; }

std::pair<double, double> RangeRateChart::rateAxisRange() const { return {m_rateAxis->min(), m_rateAxis->max()}; }

void RangeRateChart::setNeighbourVisible(const NeighbourKey &key, bool visible)
{
    m_hidden[order(key)] = !visible;
    const auto it = m_rates.find(order(key));
    if (it == m_rates.end())
        return;
    it->second.visible = visible;
    it->second.series->setVisible(visible);
    if (it->second.legend->isChecked() != visible)
        it->second.legend->setChecked(visible);
    redraw();
}

bool RangeRateChart::isNeighbourVisible(const NeighbourKey &key) const
{
    const auto it = m_hidden.find(order(key));
    return it == m_hidden.end() || !it->second;
}

QVariantMap RangeRateChart::saveSettings() const
{
    QStringList hidden;
    for (const auto &[at, isHidden] : m_hidden) {
        if (isHidden)
            hidden.append(QStringLiteral("%1:%2").arg(at.first).arg(at.second));
    }
    return {{QStringLiteral("windowSeconds"), m_window->seconds()},
            {QStringLiteral("rangeFixed"), m_rangeFixed},
            {QStringLiteral("rangeMinM"), m_rangeMinM},
            {QStringLiteral("rangeMaxM"), m_rangeMaxM},
            {QStringLiteral("hiddenNeighbours"), hidden}};
}

void RangeRateChart::restoreSettings(const QVariantMap &settings)
{
    bool ok = false;
    const double window = settings.value(QStringLiteral("windowSeconds")).toDouble(&ok);
    if (ok)
        setWindowSeconds(window);
    bool minOk = false;
    bool maxOk = false;
    const double min = settings.value(QStringLiteral("rangeMinM")).toDouble(&minOk);
    const double max = settings.value(QStringLiteral("rangeMaxM")).toDouble(&maxOk);
    if (minOk && maxOk)
        setRangeLimits(min, max);
    const QVariant fixed = settings.value(QStringLiteral("rangeFixed"));
    // A bool, or its text as an INI file gives it back.
    const QString fixedText = fixed.toString();
    if (fixed.typeId() == QMetaType::Bool || fixedText == QLatin1String("true") || fixedText == QLatin1String("false"))
        setRangeFixed(fixed.toBool());
    if (settings.contains(QStringLiteral("hiddenNeighbours"))) {
        std::vector<NeighbourKey> hide;
        for (const QString &entry : settings.value(QStringLiteral("hiddenNeighbours")).toStringList()) {
            const QStringList parts = entry.split(QLatin1Char(':'));
            bool slotOk = false;
            bool idOk = false;
            const int slot = parts.value(0).toInt(&slotOk);
            const uint id = parts.value(1).toUInt(&idOk);
            if (parts.size() == 2 && slotOk && idOk && id <= 0xffff)
                hide.push_back(NeighbourKey{slot, static_cast<std::uint16_t>(id)});
        }
        for (const auto &[at, isHidden] : std::map<KeyOrder, bool>(m_hidden))
            setNeighbourVisible(NeighbourKey{at.first, at.second}, true);
        for (const NeighbourKey &key : hide)
            setNeighbourVisible(key, false);
    }
}

std::size_t RangeRateChart::bufferedRateCount(const NeighbourKey &key) const
{
    const auto it = m_rates.find(order(key));
    return it == m_rates.end() ? 0 : it->second.points.size();
}

std::vector<NeighbourKey> RangeRateChart::rateNeighbours() const
{
    std::vector<NeighbourKey> keys;
    for (const auto &[at, trace] : m_rates)
        keys.push_back(NeighbourKey{at.first, at.second});
    return keys;
}

QList<QPointF> RangeRateChart::drawnRangePoints() const { return m_rangeTrace->drawnPoints(); }

int RangeRateChart::drawnRangeRunCount() const { return m_rangeTrace->drawnRunCount(); }

QList<QPointF> RangeRateChart::drawnRatePoints(const NeighbourKey &key) const
{
    const auto it = m_rates.find(order(key));
    return it == m_rates.end() ? QList<QPointF>() : it->second.series->drawnPoints();
}

int RangeRateChart::drawnRateRunCount(const NeighbourKey &key) const
{
    const auto it = m_rates.find(order(key));
    return it == m_rates.end() ? 0 : it->second.series->drawnRunCount();
}

std::pair<double, double> RangeRateChart::timeRange() const { return {m_rangeTimeAxis->min(), m_rangeTimeAxis->max()}; }

QImage RangeRateChart::ratePicture()
{
    // The neighbour colours mean nothing without the legend.
    const QRect plot(m_rateView->mapTo(this, QPoint(0, 0)), m_rateView->size()); // it sits in a splitter
    return grab(plot.united(m_rateLegend->geometry())).toImage();
}

} // namespace reloki
