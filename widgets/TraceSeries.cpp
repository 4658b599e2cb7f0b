#include "TraceSeries.h"

#include <QChart>
#include <QLineSeries>
#include <QPen>
#include <QScatterSeries>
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
    if (m_dots) {
        m_chart->removeSeries(m_dots);
        delete m_dots;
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
    if (m_dots)
        m_dots->setColor(colour);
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

QScatterSeries *TraceSeries::dots()
{
    if (!m_dots) {
        m_dots = new QScatterSeries(m_chart);
        m_dots->setObjectName(m_name + QStringLiteral("Dots"));
        m_dots->setName(m_name);
        m_dots->setMarkerShape(QScatterSeries::MarkerShapeCircle);
        m_dots->setMarkerSize(kDotSizePx);
        m_dots->setColor(m_colour);
        m_dots->setPen(Qt::NoPen);
        m_dots->setUseOpenGL(m_useOpenGl);
        m_dots->setVisible(m_visible);
        m_chart->addSeries(m_dots);
        m_dots->attachAxis(m_xAxis);
        m_dots->attachAxis(m_yAxis);
    }
    return m_dots;
}

void TraceSeries::setRuns(const std::vector<MinMaxDecimator::Run> &runs)
{
    m_drawn.clear();
    QList<QPointF> dotPoints;
    int lines = 0;
    for (const MinMaxDecimator::Run &run : runs) {
        // A lone sample draws no line; a run beyond the pool must not join
        // another: both are dots.
        if (run.size() >= 2 && lines < kMaxSeries) {
            seriesAt(lines)->replace(run);
            m_drawn.push_back({false, lines++, static_cast<int>(run.size())});
        } else {
            m_drawn.push_back({true, static_cast<int>(dotPoints.size()), static_cast<int>(run.size())});
            dotPoints.append(run);
        }
    }
    for (int i = lines; i < m_linesInUse; ++i)
        m_series[static_cast<std::size_t>(i)]->clear();
    m_linesInUse = lines;
    if (m_dots || !dotPoints.isEmpty())
        dots()->replace(dotPoints);
}

void TraceSeries::setVisible(bool visible)
{
    m_visible = visible;
    for (QLineSeries *series : m_series)
        series->setVisible(visible);
    if (m_dots)
        m_dots->setVisible(visible);
}

QList<QPointF> TraceSeries::drawnPoints() const
{
    // In the runs' order, whether drawn as lines or as dots.
    const QList<QPointF> dotPoints = m_dots ? m_dots->points() : QList<QPointF>();
    QList<QPointF> points;
    for (const DrawnRun &run : m_drawn)
        points.append(run.asDots ? dotPoints.mid(run.first, run.count)
                                 : m_series[static_cast<std::size_t>(run.first)]->points());
    return points;
}

} // namespace reloki
