#pragma once

#include "MinMaxDecimator.h"
#include "TraceSeries.h"

#include <QObject>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <iterator>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

class QChart;
class QColor;
class QFont;
class QValueAxis;
class QWidget;

namespace reloki {

class RollingWindow;
class TimeChartView;

/// One plot of RangeRateChart: a chart with its own value axis on the time
/// axis the plots share, the view that shows it and what both of its kinds
/// of trace have in common (a bounded buffer of points, decimated per pixel
/// column into the window's span). The chart composes the plots; each one
/// keeps its own buffers, traces and controls.
class TimePlot : public QObject {
    Q_OBJECT
public:
    struct Point {
        qint64 hostTimeUs;
        double value; ///< NaN: a gap (TWR failed)
        bool breakBefore;
        std::uint16_t rppSeq = 0; ///< the RPP's, for range points
    };
    static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

    ~TimePlot() override;

    TimeChartView *view() const { return m_view; }
    void setTimeRange(double min, double max);
    /// The time axis [min, max] (s since the window's origin).
    std::pair<double, double> timeRange() const;
    /// The value axis [min, max] as drawn.
    std::pair<double, double> axisRange() const;
    /// The plot area's width in pixels.
    double plotWidth() const;
    /// Takes effect when the traces are next rebuilt.
    void setUseOpenGl(bool useOpenGl) { m_useOpenGl = useOpenGl; }

protected:
    /// A chart styled for the window (no legend of its own, no margins)
    /// whose time axis is named `timeAxisName`.
    TimePlot(RollingWindow &window, const QString &timeAxisName);

    /// The view of the chart, once its axes are added.
    void createView(const QString &name, const QString &exportName, QWidget *host);
    std::unique_ptr<TraceSeries> makeTrace(const QColor &colour, const QString &name) const;
    /// The points of `source` up to `untilUs`, decimated over [xMin, xMax].
    std::vector<MinMaxDecimator::Run> decimate(const std::deque<Point> &source, qint64 untilUs, double xMin,
                                               double xMax) const;
    static QFont monospaceFont(const QFont &base);

    /// The point of `points` (sorted by time) nearest `targetUs`; `points`
    /// is not empty.
    template <typename Points>
    static auto nearest(const Points &points, qint64 targetUs)
    {
        auto it = std::lower_bound(points.begin(), points.end(), targetUs,
                                   [](const auto &p, qint64 t) { return p.hostTimeUs < t; });
        if (it == points.end() ||
            (it != points.begin() && targetUs - std::prev(it)->hostTimeUs < it->hostTimeUs - targetUs))
            it = it == points.begin() ? it : std::prev(it);
        return it;
    }

    RollingWindow &m_window;
    QChart *m_chart;
    QValueAxis *m_timeAxis;
    QValueAxis *m_axis;
    TimeChartView *m_view = nullptr;
    bool m_useOpenGl;
};

} // namespace reloki
