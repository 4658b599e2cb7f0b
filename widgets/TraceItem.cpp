#include "TraceItem.h"

#include <QChart>
#include <QPainter>
#include <QValueAxis>

#include <algorithm>

namespace reloki {

TraceItem::TraceItem(QChart *chart, QValueAxis *xAxis, QValueAxis *yAxis)
    : QGraphicsObject(chart), m_chart(chart), m_xAxis(xAxis), m_yAxis(yAxis), m_plot(chart->plotArea())
{
    // Above the grid and Qt Charts' own series, below the value cursor.
    setZValue(10);
    connect(chart, &QChart::plotAreaChanged, this, &TraceItem::plotAreaChanged);
    connect(xAxis, &QValueAxis::rangeChanged, this, [this] { update(); });
    connect(yAxis, &QValueAxis::rangeChanged, this, [this] { update(); });
}

void TraceItem::plotAreaChanged()
{
    prepareGeometryChange();
    m_plot = m_chart->plotArea();
    update();
}

void TraceItem::setContent(const std::vector<QList<QPointF>> &lines, const QList<QPointF> &dots)
{
    if (lines == m_lines && dots == m_dots)
        return;
    m_lines = lines;
    m_dots = dots;
    update();
}

void TraceItem::setStyle(const QColor &colour, double lineWidthPx, double dotDiameterPx)
{
    m_colour = colour;
    m_lineWidthPx = lineWidthPx;
    m_dotDiameterPx = dotDiameterPx;
    update();
}

QRectF TraceItem::boundingRect() const
{
    const double margin = std::max(m_lineWidthPx, m_dotDiameterPx);
    return m_plot.adjusted(-margin, -margin, margin, margin);
}

void TraceItem::paint(QPainter *painter, const QStyleOptionGraphicsItem *, QWidget *)
{
    const double xSpan = m_xAxis->max() - m_xAxis->min();
    const double ySpan = m_yAxis->max() - m_yAxis->min();
    if (m_plot.isEmpty() || xSpan <= 0.0 || ySpan <= 0.0)
        return;
    const double xScale = m_plot.width() / xSpan;
    const double yScale = m_plot.height() / ySpan;
    const double xMin = m_xAxis->min();
    const double yMin = m_yAxis->min();
    const auto toPixel = [&](const QPointF &p) {
        return QPointF(m_plot.left() + (p.x() - xMin) * xScale, m_plot.bottom() - (p.y() - yMin) * yScale);
    };
    painter->save();
    painter->setClipRect(m_plot);
    QPen pen(m_colour);
    pen.setWidthF(m_lineWidthPx);
    // In device pixels: a width of one stays on the fast path at any scale.
    pen.setCosmetic(true);
    painter->setPen(pen);
    for (const QList<QPointF> &line : m_lines) {
        m_mapped.clear();
        for (const QPointF &p : line)
            m_mapped.append(toPixel(p));
        painter->drawPolyline(m_mapped);
    }
    if (!m_dots.isEmpty()) {
        painter->setPen(Qt::NoPen);
        painter->setBrush(m_colour);
        const double radius = m_dotDiameterPx / 2.0;
        for (const QPointF &p : m_dots)
            painter->drawEllipse(toPixel(p), radius, radius);
    }
    painter->restore();
}

} // namespace reloki
