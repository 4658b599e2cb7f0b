#include "TraceSeries.h"

#include <QChart>
#include <QLineSeries>
#include <QPen>
#include <QValueAxis>

namespace reloki {

TraceSeries::TraceSeries(QChart *chart, QValueAxis *xAxis, QValueAxis *yAxis, const QColor &colour, const QString &name,
                         bool useOpenGl)
    : m_chart(chart), m_xAxis(xAxis), m_yAxis(yAxis), m_colour(colour), m_name(name), m_useOpenGl(useOpenGl)
{}

TraceSeries::~TraceSeries()
{
    for (QLineSeries *series : m_series) {
        m_chart->removeSeries(series);
        delete series;
    }
}

QPen TraceSeries::pen() const
{
    QPen pen(m_colour);
    pen.setWidthF(1.5);
    return pen;
}

void TraceSeries::setColour(const QColor &colour)
{
    m_colour = colour;
    for (QLineSeries *series : m_series)
        series->setPen(pen());
}

QLineSeries *TraceSeries::seriesAt(int index)
{
    while (static_cast<int>(m_series.size()) <= index) {
        auto *series = new QLineSeries(m_chart);
        series->setObjectName(QStringLiteral("%1Run%2").arg(m_name).arg(m_series.size()));
        series->setName(m_name);
        series->setPen(pen());
        series->setUseOpenGL(m_useOpenGl);
        series->setVisible(m_visible);
        m_chart->addSeries(series);
        series->attachAxis(m_xAxis);
        series->attachAxis(m_yAxis);
        m_series.push_back(series);
    }
    return m_series[static_cast<std::size_t>(index)];
}

void TraceSeries::setRuns(const std::vector<MinMaxDecimator::Run> &runs)
{
    const int count = std::min(static_cast<int>(runs.size()), kMaxSeries);
    for (int i = 0; i < count; ++i) {
        QList<QPointF> points = runs[static_cast<std::size_t>(i)];
        if (i == kMaxSeries - 1) {
            for (std::size_t rest = static_cast<std::size_t>(count); rest < runs.size(); ++rest)
                points.append(runs[rest]);
        }
        QLineSeries *series = seriesAt(i);
        // A lone point draws no line: show it as a marker instead.
        series->setPointsVisible(points.size() == 1);
        series->replace(points);
    }
    for (int i = count; i < m_runsInUse; ++i)
        m_series[static_cast<std::size_t>(i)]->clear();
    m_runsInUse = count;
}

void TraceSeries::setVisible(bool visible)
{
    m_visible = visible;
    for (QLineSeries *series : m_series)
        series->setVisible(visible);
}

QList<QPointF> TraceSeries::drawnPoints() const
{
    QList<QPointF> points;
    for (int i = 0; i < m_runsInUse; ++i)
        points.append(m_series[static_cast<std::size_t>(i)]->points());
    return points;
}

} // namespace reloki
