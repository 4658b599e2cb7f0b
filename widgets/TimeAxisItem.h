#pragma once

#include "ReadableAxis.h"

#include <QGraphicsObject>
#include <QStaticText>
#include <QStringList>

#include <map>

class QChart;
class QValueAxis;

namespace reloki {

/// A chart's time axis drawn by the chart itself in place of Qt Charts':
/// grid lines, ticks and labels at ReadableAxis's round steps, following
/// the axis's range. Qt Charts lays every label out again (each through an
/// HTML document, twice) at every range change, and a time axis changes
/// range at every refresh (docs/performance.md); here a label is laid out
/// once, when its tick first shows, and a moved range is one repaint.
/// The QValueAxis stays in the chart, hidden, and still maps the series;
/// the chart's bottom margin keeps the room its labels had.
class TimeAxisItem : public QGraphicsObject {
    Q_OBJECT
public:
    /// A child of `chart`; `axis` is its bottom axis, already added.
    TimeAxisItem(QChart *chart, QValueAxis *axis, const QString &unit);

    /// The step between ticks now (0 before the plot has a size).
    double step() const { return m_scale.step; }
    /// The labels on screen now, left to right.
    QStringList shownLabels() const;

    QRectF boundingRect() const override;
    void paint(QPainter *painter, const QStyleOptionGraphicsItem *option, QWidget *widget) override;

private:
    struct Tick {
        double x = 0.0;
        const QStaticText *label = nullptr;
    };
    void rangeChanged();
    void plotAreaChanged();
    void fontChanged();
    /// The ticks of the range now, with their labels laid out.
    std::vector<Tick> ticks() const;
    bool labelFits(const Tick &tick) const;

    QChart *m_chart;
    QValueAxis *m_axis;
    QString m_unit;
    int m_baseBottomMargin = 0;
    /// From the plot's bottom to the labels' baseline and a pixel.
    double m_labelRoomPx = 0.0;
    double m_labelDescentPx = 0.0;
    QRectF m_plot;
    ReadableAxis::Scale m_scale;
    /// What m_scale was chosen for: a range that only moves keeps its scale
    /// until its widest label gains a digit.
    double m_scaleSpan = 0.0;
    double m_scaleWidth = 0.0;
    int m_scaleDigits = 0;
    /// Laid-out labels by tick index (value / step) for the scale in use.
    mutable std::map<long long, QStaticText> m_labels;
};

} // namespace reloki
