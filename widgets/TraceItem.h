#pragma once

#include <QColor>
#include <QGraphicsObject>
#include <QList>
#include <QPointF>
#include <QPolygonF>

#include <vector>

class QChart;
class QValueAxis;

namespace reloki {

/// A trace drawn straight into a chart's plot area: polylines and dots,
/// mapped through the chart's axes at paint time. A QLineSeries drawn
/// without OpenGL strokes its whole path for a hover shape at every change
/// (docs/performance.md); this item has no hover shape, so a new point or a
/// moved axis costs only the repaint.
class TraceItem : public QGraphicsObject {
    Q_OBJECT
public:
    /// A child of `chart`, over its plot area, in the frame of `xAxis` and
    /// `yAxis` (both attached to `chart`).
    TraceItem(QChart *chart, QValueAxis *xAxis, QValueAxis *yAxis);

    /// What is drawn: each of `lines` as one polyline, each of `dots` as a
    /// dot of `dotDiameterPx`. Repaints only when they differ from the last.
    void setContent(const std::vector<QList<QPointF>> &lines, const QList<QPointF> &dots);
    void setStyle(const QColor &colour, double lineWidthPx, double dotDiameterPx);

    QRectF boundingRect() const override;
    void paint(QPainter *painter, const QStyleOptionGraphicsItem *option, QWidget *widget) override;

private:
    void plotAreaChanged();

    QChart *m_chart;
    QValueAxis *m_xAxis;
    QValueAxis *m_yAxis;
    QRectF m_plot;
    QColor m_colour;
    double m_lineWidthPx = 1.5;
    double m_dotDiameterPx = 5.0;
    std::vector<QList<QPointF>> m_lines;
    QList<QPointF> m_dots;
    QPolygonF m_mapped; ///< reused from paint to paint
};

} // namespace reloki
