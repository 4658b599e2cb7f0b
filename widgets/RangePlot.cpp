#include "RangePlot.h"

#include "NiceNumbers.h"
#include "ReadableAxis.h"
#include "RollingWindow.h"
#include "TimeChartView.h"

#include <QChart>
#include <QDoubleSpinBox>
#include <QFontMetrics>
#include <QHBoxLayout>
#include <QLabel>
#include <QToolButton>
#include <QValueAxis>

#include <cmath>

namespace reloki {

namespace {

/// Beside the bound by age (the longest window): a backstop for a stream
/// far faster than any board's.
constexpr std::size_t kMaxRanges = 120'000;
constexpr double kMinRangeSpanM = 0.5;
constexpr double kRangeLimitM = 10'000.0;

QString metres(double value)
{
    return std::isfinite(value) ? QStringLiteral("%1 m").arg(value, 0, 'f', 2) : QStringLiteral("\u2014");
}

} // namespace

RangePlot::RangePlot(const StationState &state, RollingWindow &window, QWidget *host)
    : TimePlot(window, QStringLiteral("rangeTimeAxis")), m_state(state)
{
    m_axis->setObjectName(QStringLiteral("rangeAxis"));
    m_chart->addAxis(m_timeAxis, Qt::AlignBottom);
    m_chart->addAxis(m_axis, Qt::AlignLeft);
    m_axis->setRange(m_minM, m_maxM);
    new ReadableAxis(m_chart, m_axis, tr("m"));

    createView(QStringLiteral("rangeView"), QStringLiteral("range"), host);
}

RangePlot::~RangePlot() = default;

void RangePlot::addControls(QHBoxLayout *controls, QWidget *host)
{
    m_value = new QLabel(host);
    m_value->setObjectName(QStringLiteral("rangeValue"));
    m_value->setToolTip(tr("The latest range of the selected neighbour"));
    const QFont mono = monospaceFont(host->font());
    m_value->setFont(mono);
    // Room for the widest value, so live values never shift the controls.
    const QFontMetrics metrics(mono);
    m_value->setMinimumWidth(
        std::max(metrics.horizontalAdvance(tr("TWR failed")), metrics.horizontalAdvance(metres(9999.99))) + 4);

    m_fixedButton = new QToolButton(host);
    m_fixedButton->setObjectName(QStringLiteral("rangeFixedLimits"));
    m_fixedButton->setText(tr("Fixed"));
    m_fixedButton->setToolTip(tr("Fixed range limits instead of autoscaling to the samples in view"));
    m_fixedButton->setCheckable(true);
    auto makeLimit = [host](const QString &name, double value, const QString &tip) {
        auto *spin = new QDoubleSpinBox(host);
        spin->setObjectName(name);
        spin->setRange(-kRangeLimitM, kRangeLimitM);
        spin->setDecimals(1);
        spin->setSingleStep(0.5);
        spin->setSuffix(tr(" m"));
        spin->setValue(value);
        spin->setToolTip(tip);
        return spin;
    };
    m_minSpin = makeLimit(QStringLiteral("rangeMin"), m_minM, tr("Bottom of the fixed range axis"));
    m_maxSpin = makeLimit(QStringLiteral("rangeMax"), m_maxM, tr("Top of the fixed range axis"));

    controls->addWidget(m_value);
    controls->addSpacing(8);
    controls->addWidget(m_fixedButton);
    controls->addWidget(m_minSpin);
    controls->addWidget(m_maxSpin);

    connect(m_fixedButton, &QToolButton::toggled, this, &RangePlot::setFixed);
    connect(m_minSpin, &QDoubleSpinBox::valueChanged, this, [this](double min) { setLimits(min, m_maxM); });
    connect(m_maxSpin, &QDoubleSpinBox::valueChanged, this, [this](double max) { setLimits(m_minM, max); });
    updateLimitControls();
}

void RangePlot::setNeighbour(const std::optional<NeighbourKey> &key, const QColor &colour)
{
    m_key = key;
    m_ranges.clear();
    if (m_trace)
        m_trace->setColour(colour);
}

std::size_t RangePlot::pullRanges()
{
    if (!m_key)
        return 0;
    const std::vector<NeighbourSample> fresh =
        m_state.samples(m_key->slot, m_key->neighbourId, m_window.lastSampleUs());
    for (const NeighbourSample &sample : fresh) {
        const double range = sample.twrOk && std::isfinite(sample.rangeM) ? sample.rangeM : kNaN;
        const bool breakBefore =
            !m_ranges.empty() && TimeChartView::startsGap(sample.newSegment, sample.hostTimeUs, sample.rppSeq,
                                                          m_ranges.back().hostTimeUs, m_ranges.back().rppSeq);
        m_window.noteOrigin(sample.hostTimeUs);
        m_ranges.push_back({sample.hostTimeUs, range, breakBefore, sample.rppSeq});
        m_window.noteSample(sample.hostTimeUs);
    }
    m_window.dropUnshowable(m_ranges, kMaxRanges);
    return fresh.size();
}

void RangePlot::rebuildTrace(const QColor &colour)
{
    m_trace.reset(); // removes the old series first
    m_trace = makeTrace(colour, QStringLiteral("range"));
}

void RangePlot::draw(qint64 untilUs, double xMin, double xMax)
{
    m_trace->setRuns(decimate(m_ranges, untilUs, xMin, xMax));
}

void RangePlot::updateAxis()
{
    if (m_fixed) {
        m_axis->setRange(m_minM, m_maxM);
        return;
    }
    // The samples drawn (the decimated ones keep every extreme).
    double low = std::numeric_limits<double>::infinity();
    double high = -low;
    for (const QPointF &p : m_trace->drawnPoints()) {
        low = std::min(low, p.y());
        high = std::max(high, p.y());
    }
    if (!std::isfinite(low))
        return; // nothing in view: keep the last scale rather than jump
    const double centre = (low + high) / 2.0;
    const double span = std::max((high - low) * 1.1, kMinRangeSpanM);
    // Out to round numbers, so that the axis moves in steps rather than
    // with every sample, and never below zero: a range is a distance.
    const double grid = niceNumberAtLeast(span / 10.0);
    const double bottom = std::max(0.0, std::floor((centre - span / 2.0) / grid) * grid);
    const double top = std::ceil((centre + span / 2.0) / grid) * grid;
    m_axis->setRange(bottom, std::max(top, bottom + kMinRangeSpanM));
}

void RangePlot::updateValue()
{
    // The value of the newest sample drawn (the freeze's when frozen).
    const qint64 untilUs = m_window.shownUntilUs();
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
    m_value->setText(m_key ? shownRange : QString());
}

void RangePlot::updateCursor()
{
    const auto time = m_view->cursorTime();
    if (!time || m_ranges.empty()) {
        m_view->setCursorText({});
        return;
    }
    const qint64 targetUs = m_window.toHostUs(*time);
    const auto it = nearest(m_ranges, targetUs);
    const QString value = std::isfinite(it->value) ? metres(it->value) : tr("TWR failed");
    m_view->setCursorText(QStringLiteral("<table style='background-color:rgba(255,255,255,220)' cellspacing=0 "
                                         "cellpadding=1><tr><td><b>t = %1 s</b></td></tr><tr><td>%2</td></tr></table>")
                              .arg(m_window.toSeconds(it->hostTimeUs), 0, 'f', 2)
                              .arg(value.toHtmlEscaped()));
}

void RangePlot::updateLimitControls()
{
    m_minSpin->setEnabled(m_fixed);
    m_maxSpin->setEnabled(m_fixed);
}

void RangePlot::setFixed(bool fixed)
{
    m_fixed = fixed;
    if (m_fixedButton->isChecked() != fixed)
        m_fixedButton->setChecked(fixed);
    updateAxis();
    updateLimitControls();
}

void RangePlot::setLimits(double minM, double maxM)
{
    if (!std::isfinite(minM) || !std::isfinite(maxM) || minM >= maxM)
        return;
    m_minM = std::clamp(minM, -kRangeLimitM, kRangeLimitM);
    m_maxM = std::clamp(maxM, -kRangeLimitM, kRangeLimitM);
    const QSignalBlocker blockMin(m_minSpin);
    const QSignalBlocker blockMax(m_maxSpin);
    m_minSpin->setValue(m_minM);
    m_maxSpin->setValue(m_maxM);
    updateAxis();
}

QList<QPointF> RangePlot::drawnPoints() const { return m_trace->drawnPoints(); }

int RangePlot::drawnRunCount() const { return m_trace->drawnRunCount(); }

} // namespace reloki
