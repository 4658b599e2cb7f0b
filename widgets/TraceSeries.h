#pragma once

#include "MinMaxDecimator.h"

#include <QColor>
#include <QList>
#include <QPointF>
#include <QString>

#include <vector>

class QChart;
class QLineSeries;
class QPen;
class QValueAxis;

namespace reloki {

/// One logical trace of a live chart drawn as several QLineSeries, one per
/// unbroken run, because a QLineSeries joins every point it holds: a gap
/// (reboot, silence, NaN) must stay a gap. The series are pooled, so a
/// refresh replaces points and never recreates series.
class TraceSeries {
public:
    TraceSeries(QChart *chart, QValueAxis *xAxis, QValueAxis *yAxis, const QColor &colour, const QString &name,
                bool useOpenGl);
    /// Removes its series from the chart (the chart must still exist).
    ~TraceSeries();
    TraceSeries(const TraceSeries &) = delete;
    TraceSeries &operator=(const TraceSeries &) = delete;

    /// Draws `runs` (from MinMaxDecimator::decimate).
    void setRuns(const std::vector<MinMaxDecimator::Run> &runs);
    void setVisible(bool visible);
    bool isVisible() const { return m_visible; }
    const QColor &colour() const { return m_colour; }
    /// Recolours the trace (a chart whose trace follows a selection).
    void setColour(const QColor &colour);

    /// What is drawn, run after run (tests).
    QList<QPointF> drawnPoints() const;
    int drawnRunCount() const { return m_runsInUse; }

private:
    /// More runs than this in view are rare (a neighbour flapping in and out
    /// of NaN); the rest share the last series rather than vanish.
    static constexpr int kMaxSeries = 48;

    QLineSeries *seriesAt(int index);
    QPen pen() const;

    QChart *m_chart;
    QValueAxis *m_xAxis;
    QValueAxis *m_yAxis;
    QColor m_colour;
    QString m_name;
    bool m_useOpenGl;
    bool m_visible = true;
    int m_runsInUse = 0;
    std::vector<QLineSeries *> m_series; ///< owned by the chart
};

} // namespace reloki
