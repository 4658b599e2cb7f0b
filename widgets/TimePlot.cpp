#include "TimePlot.h"

#include "TimeAxisItem.h"
#include "RollingWindow.h"
#include "TimeChartView.h"

#include <QChart>
#include <QFont>
#include <QGraphicsLayout>
#include <QValueAxis>

namespace reloki {

TimePlot::TimePlot(RollingWindow &window, const QString &timeAxisName)
    : m_window(window), m_chart(new QChart), m_timeAxis(new QValueAxis(m_chart)), m_axis(new QValueAxis(m_chart)),
      m_useOpenGl(TimeChartView::openGlSeriesPay())
{
    m_chart->legend()->hide(); // the widgets around the plot are the legend, with values
    m_chart->setMargins(QMargins(2, 2, 2, 2));
    m_chart->layout()->setContentsMargins(0, 0, 0, 0);
    m_chart->setBackgroundRoundness(0);
    m_timeAxis->setObjectName(timeAxisName);
}

TimePlot::~TimePlot() = default;

void TimePlot::createView(const QString &name, const QString &exportName, QWidget *host)
{
    new TimeAxisItem(m_chart, m_timeAxis, tr("s"));
    m_view = new TimeChartView(m_chart, m_timeAxis, host);
    m_view->setObjectName(name);
    // Range and rate share a dock: both fit the bottom of a 768-pixel screen.
    m_view->setMinimumSize(320, 90);
    m_view->setExportName(exportName);
}

void TimePlot::setTimeRange(double min, double max) { m_timeAxis->setRange(min, max); }

std::pair<double, double> TimePlot::timeRange() const { return {m_timeAxis->min(), m_timeAxis->max()}; }

std::pair<double, double> TimePlot::axisRange() const { return {m_axis->min(), m_axis->max()}; }

double TimePlot::plotWidth() const { return m_chart->plotArea().width(); }

std::unique_ptr<TraceSeries> TimePlot::makeTrace(const QColor &colour, const QString &name) const
{
    return std::make_unique<TraceSeries>(m_chart, m_timeAxis, m_axis, colour, name, m_useOpenGl);
}

std::vector<MinMaxDecimator::Run> TimePlot::decimate(const std::deque<Point> &source, qint64 untilUs, double xMin,
                                                     double xMax) const
{
    std::vector<MinMaxDecimator::Point> points;
    for (const Point &p : source) {
        if (p.hostTimeUs > untilUs)
            break;
        points.push_back({m_window.toSeconds(p.hostTimeUs), p.value, p.breakBefore});
    }
    const int columns = std::max(1, static_cast<int>(m_chart->plotArea().width()));
    return MinMaxDecimator::decimate(points, xMin, xMax, columns);
}

QFont TimePlot::monospaceFont(const QFont &base)
{
    QFont mono = base;
    mono.setFamily(QStringLiteral("monospace"));
    mono.setStyleHint(QFont::TypeWriter);
    return mono;
}

} // namespace reloki
