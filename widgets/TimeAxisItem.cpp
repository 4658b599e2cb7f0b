#include "TimeAxisItem.h"

#include <QChart>
#include <QFontMetricsF>
#include <QPainter>
#include <QValueAxis>

#include <cmath>

namespace reloki {

namespace {

/// Qt Charts' tick length; its labels start where the ticks end.
constexpr double kTickPx = 4.0;

/// Which decimal digit the widest label starts at: the labels widen when it moves.
int leadingDigit(double min, double max)
{
    const double widest = std::max(std::abs(min), std::abs(max));
    return (widest >= 1.0 ? static_cast<int>(std::floor(std::log10(widest))) : 0) * (min < 0.0 ? -1 : 1);
}

} // namespace

TimeAxisItem::TimeAxisItem(QChart *chart, QValueAxis *axis, const QString &unit)
    : QGraphicsObject(chart), m_chart(chart), m_axis(axis), m_unit(unit), m_baseBottomMargin(chart->margins().bottom()),
      m_plot(chart->plotArea())
{
    // With the grid: under the series, the traces and the value cursor.
    setZValue(2);
    setAcceptedMouseButtons(Qt::NoButton);
    m_axis->setVisible(false);
    connect(m_axis, &QValueAxis::rangeChanged, this, &TimeAxisItem::rangeChanged);
    connect(m_axis, &QValueAxis::labelsFontChanged, this, &TimeAxisItem::fontChanged);
    connect(m_chart, &QChart::plotAreaChanged, this, &TimeAxisItem::plotAreaChanged);
    fontChanged();
}

void TimeAxisItem::fontChanged()
{
    // Numbers and a unit in seconds reach below the baseline only by the
    // descent's blank: the labels take their ascent and a pixel, as Qt
    // Charts' did, and their descent shares the chart's own margin.
    const QFontMetricsF metrics(m_axis->labelsFont());
    m_labelRoomPx = kTickPx + metrics.ascent() + 1.0;
    m_labelDescentPx = metrics.descent();
    // Qt Charts keeps half a label's height below the plot whatever the
    // axes (where the value axis's lowest label hangs): the margin adds the
    // rest of the labels' room.
    const double keptByLayout = metrics.height() / 2.0;
    QMargins margins = m_chart->margins();
    margins.setBottom(m_baseBottomMargin + static_cast<int>(std::ceil(std::max(0.0, m_labelRoomPx - keptByLayout))));
    m_chart->setMargins(margins);
    m_labels.clear();
    m_scaleWidth = 0.0; // chosen again for the new font
    plotAreaChanged();
}

void TimeAxisItem::plotAreaChanged()
{
    prepareGeometryChange();
    m_plot = m_chart->plotArea();
    rangeChanged();
}

void TimeAxisItem::rangeChanged()
{
    const double min = m_axis->min();
    const double max = m_axis->max();
    const double span = max - min;
    const int digits = leadingDigit(min, max);
    if (std::abs(span - m_scaleSpan) > 1e-9 * std::abs(span) || m_plot.width() != m_scaleWidth ||
        digits != m_scaleDigits) {
        const ReadableAxis::Scale scale =
            ReadableAxis::scaleFor(min, max, m_plot.width(), Qt::Horizontal, m_axis->labelsFont(), m_unit,
                                   ReadableAxis::Steps::Decimal, m_scale.format);
        if (scale.step != m_scale.step || scale.format != m_scale.format)
            m_labels.clear();
        m_scale = scale;
        m_scaleSpan = span;
        m_scaleWidth = m_plot.width();
        m_scaleDigits = digits;
    }
    update();
}

std::vector<TimeAxisItem::Tick> TimeAxisItem::ticks() const
{
    std::vector<Tick> ticks;
    const double min = m_axis->min();
    const double span = m_axis->max() - min;
    const double step = m_scale.step;
    if (m_plot.isEmpty() || !(span > 0.0) || !(step > 0.0))
        return ticks;
    const auto first = static_cast<long long>(std::ceil(min / step - 1e-9));
    const auto last = static_cast<long long>(std::floor(m_axis->max() / step + 1e-9));
    // Only the labels of the ticks in range, and a few about to show, are kept.
    m_labels.erase(m_labels.begin(), m_labels.lower_bound(first - 2));
    m_labels.erase(m_labels.upper_bound(last + 2), m_labels.end());
    const QByteArray format = m_scale.format.toUtf8();
    for (long long index = first; index <= last; ++index) {
        const double value = static_cast<double>(index) * step;
        auto [it, added] = m_labels.try_emplace(index);
        if (added) {
            it->second.setText(QString::asprintf(format.constData(), value));
            it->second.setTextFormat(Qt::PlainText);
            it->second.prepare(QTransform(), m_axis->labelsFont());
        }
        ticks.push_back({m_plot.left() + (value - min) / span * m_plot.width(), &it->second});
    }
    return ticks;
}

bool TimeAxisItem::labelFits(const Tick &tick) const
{
    // As Qt Charts does: a tick's label may hang past the plot's ends, but
    // not off the chart.
    const double half = tick.label->size().width() / 2.0;
    const QRectF area = boundingRect();
    return tick.x - half >= area.left() && tick.x + half <= area.right();
}

QStringList TimeAxisItem::shownLabels() const
{
    QStringList shown;
    for (const Tick &tick : ticks())
        if (labelFits(tick))
            shown.append(tick.label->text());
    return shown;
}

QRectF TimeAxisItem::boundingRect() const
{
    // Across the chart: labels may hang past the plot's ends.
    const QRectF chart = m_chart->rect();
    const double left = std::min(m_plot.left(), chart.left());
    const double right = std::max(m_plot.right(), chart.right());
    return QRectF(left, m_plot.top(), right - left, m_plot.height() + m_labelRoomPx + m_labelDescentPx);
}

void TimeAxisItem::paint(QPainter *painter, const QStyleOptionGraphicsItem *, QWidget *)
{
    const std::vector<Tick> shown = ticks();
    if (shown.empty())
        return;
    painter->save();
    painter->setPen(m_axis->gridLinePen());
    for (const Tick &tick : shown)
        painter->drawLine(QPointF(tick.x, m_plot.top()), QPointF(tick.x, m_plot.bottom()));
    painter->setPen(m_axis->linePen());
    painter->drawLine(m_plot.bottomLeft(), m_plot.bottomRight());
    for (const Tick &tick : shown)
        painter->drawLine(QPointF(tick.x, m_plot.bottom()), QPointF(tick.x, m_plot.bottom() + kTickPx));
    painter->setPen(m_axis->labelsBrush().color());
    painter->setFont(m_axis->labelsFont());
    const double top = m_plot.bottom() + kTickPx;
    for (const Tick &tick : shown)
        if (labelFits(tick))
            painter->drawStaticText(QPointF(std::round(tick.x - tick.label->size().width() / 2.0), top), *tick.label);
    painter->restore();
}

} // namespace reloki
