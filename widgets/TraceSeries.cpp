#include "TraceSeries.h"

#include "TraceItem.h"

#include <QChart>
#include <QLineSeries>
#include <QPen>
#include <QScatterSeries>
#include <QValueAxis>

namespace reloki {

namespace {

/// The OpenGL series' traces (on a GPU).
constexpr double kLineWidthPx = 1.5;
/// The traces drawn without OpenGL: a pen of one device pixel takes the
/// raster engine's cosmetic stroker, a wider one its general stroker, which
/// outlines every segment and join (about 30 times the time for the same
/// polylines, antialiased: docs/performance.md).
constexpr double kRasterLineWidthPx = 1.0;

} // namespace

TraceSeries::TraceSeries(QChart *chart, QValueAxis *xAxis, QValueAxis *yAxis, const QColor &colour, const QString &name,
                         bool useOpenGl)
    : m_chart(chart), m_xAxis(xAxis), m_yAxis(yAxis), m_colour(colour), m_name(name), m_useOpenGl(useOpenGl)
{
    if (!m_useOpenGl) {
        m_item = new TraceItem(chart, xAxis, yAxis);
        m_item->setObjectName(name);
        m_item->setStyle(colour, kRasterLineWidthPx, kDotSizePx);
    }
}

TraceSeries::~TraceSeries()
{
    delete m_item;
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
    pen.setWidthF(kLineWidthPx);
    return pen;
}

void TraceSeries::setColour(const QColor &colour)
{
    m_colour = colour;
    if (m_item)
        m_item->setStyle(colour, kRasterLineWidthPx, kDotSizePx);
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
    m_lines.clear();
    m_dotPoints.clear();
    for (const MinMaxDecimator::Run &run : runs) {
        // A lone sample draws no line; a run beyond the pool must not join
        // another: both are dots.
        if (run.size() >= 2 && static_cast<int>(m_lines.size()) < kMaxSeries) {
            m_drawn.push_back({false, static_cast<int>(m_lines.size()), static_cast<int>(run.size())});
            m_lines.push_back(run);
        } else {
            m_drawn.push_back({true, static_cast<int>(m_dotPoints.size()), static_cast<int>(run.size())});
            m_dotPoints.append(run);
        }
    }
    if (m_item)
        m_item->setContent(m_lines, m_dotPoints);
    else
        showInSeries();
}

void TraceSeries::showInSeries()
{
    const int lines = static_cast<int>(m_lines.size());
    for (int i = 0; i < lines; ++i)
        seriesAt(i)->replace(m_lines[static_cast<std::size_t>(i)]);
    for (int i = lines; i < m_linesInUse; ++i)
        m_series[static_cast<std::size_t>(i)]->clear();
    m_linesInUse = lines;
    if (m_dots || !m_dotPoints.isEmpty())
        dots()->replace(m_dotPoints);
}

void TraceSeries::setVisible(bool visible)
{
    m_visible = visible;
    if (m_item)
        m_item->setVisible(visible);
    for (QLineSeries *series : m_series)
        series->setVisible(visible);
    if (m_dots)
        m_dots->setVisible(visible);
}

QList<QPointF> TraceSeries::drawnPoints() const
{
    // In the runs' order, whether drawn as lines or as dots.
    QList<QPointF> points;
    for (const DrawnRun &run : m_drawn)
        points.append(run.asDots ? m_dotPoints.mid(run.first, run.count)
                                 : m_lines[static_cast<std::size_t>(run.first)]);
    return points;
}

} // namespace reloki
