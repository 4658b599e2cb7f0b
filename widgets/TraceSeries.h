#pragma once

#include "MinMaxDecimator.h"

#include <QColor>
#include <QList>
#include <QPointF>
#include <QString>

#include <vector>

class QChart;
class QLineSeries;
class QScatterSeries;
class QPen;
class QValueAxis;

namespace reloki {

class TraceItem;

/// One logical trace of a live chart drawn as several QLineSeries, one per
/// unbroken run, because a QLineSeries joins every point it holds: a gap
/// (reboot, silence, NaN) must stay a gap. A lone sample between two gaps
/// (frequent when a few percent of the RPPs are lost) is a dot, so sparse
/// data stays readable, and so are the runs beyond the pool of lines: never
/// a line across a gap. With OpenGL the series are pooled, so a refresh
/// replaces points and never recreates series; without it the trace is one
/// TraceItem, which has no hover shape to stroke at every change.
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
    int drawnRunCount() const { return static_cast<int>(m_drawn.size()); }
    /// The runs drawn as lines, and the points drawn as dots (tests).
    const std::vector<QList<QPointF>> &drawnLines() const { return m_lines; }
    const QList<QPointF> &drawnDots() const { return m_dotPoints; }

    /// The diameter of a lone sample's dot, in pixels.
    static constexpr double kDotSizePx = 5.0;

private:
    /// More runs than this in view are rare (a neighbour flapping in and out
    /// of NaN); the rest are drawn as dots.
    static constexpr int kMaxSeries = 48;

    /// Where a run went: a line of the pool, or dots from `first` on.
    struct DrawnRun {
        bool asDots;
        int first; ///< the line's index, or the first dot's
        int count;
    };

    QLineSeries *seriesAt(int index);
    QScatterSeries *dots();
    QPen pen() const;
    void showInSeries();

    QChart *m_chart;
    QValueAxis *m_xAxis;
    QValueAxis *m_yAxis;
    QColor m_colour;
    QString m_name;
    bool m_useOpenGl;
    bool m_visible = true;
    int m_linesInUse = 0;
    std::vector<DrawnRun> m_drawn;
    std::vector<QList<QPointF>> m_lines;
    QList<QPointF> m_dotPoints;
    TraceItem *m_item = nullptr;         ///< without OpenGL: a child of the chart
    std::vector<QLineSeries *> m_series; ///< with OpenGL: owned by the chart
    QScatterSeries *m_dots = nullptr;    ///< with OpenGL: owned by the chart, made on first use
};

} // namespace reloki
