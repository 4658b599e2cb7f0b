#include "TimeChartView.h"

#include "SoftwareRenderer.h"
#include "ViewExport.h"

#include <QContextMenuEvent>
#include <QGraphicsLineItem>
#include <QGraphicsTextItem>
#include <QGuiApplication>
#include <QMenu>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QPen>
#include <QValueAxis>
#include <QWheelEvent>

#include <cmath>

namespace reloki {

TimeChartView::TimeChartView(QChart *chart, QValueAxis *timeAxis, QWidget *parent)
    : QChartView(chart, parent), m_timeAxis(timeAxis), m_cursorLine(new QGraphicsLineItem(chart)),
      m_cursorText(new QGraphicsTextItem(chart))
{
    setRubberBand(QChartView::HorizontalRubberBand);
    setRenderHint(QPainter::Antialiasing, false); // thousands of segments per frame
    setMouseTracking(true);
    viewport()->setMouseTracking(true);
    QPen pen(QColor(90, 90, 90));
    pen.setStyle(Qt::DashLine);
    pen.setCosmetic(true);
    m_cursorLine->setPen(pen);
    m_cursorLine->setZValue(20);
    m_cursorText->setZValue(21);
    m_cursorLine->hide();
    m_cursorText->hide();
    // Sizes and the range move under the cursor while streaming; keep the
    // line on its time rather than on a stale pixel.
    connect(m_timeAxis, &QValueAxis::rangeChanged, this, &TimeChartView::placeCursor);
    connect(chart, &QChart::plotAreaChanged, this, &TimeChartView::placeCursor);
}

void TimeChartView::setCursorTime(std::optional<double> time)
{
    m_cursorTime = time;
    placeCursor();
}

void TimeChartView::setCursorText(const QString &html)
{
    // The same text again would lay out and repaint it all the same.
    if (html == m_cursorHtml)
        return;
    m_cursorHtml = html;
    m_cursorText->setHtml(html);
    placeCursor();
}

QString TimeChartView::cursorText() const
{
    return m_cursorText->isVisible() ? m_cursorText->toPlainText() : QString();
}

bool TimeChartView::openGlSeriesPay()
{
    static const bool pay = [] {
        const QString platform = QGuiApplication::platformName();
        if (platform == QLatin1String("offscreen") || platform == QLatin1String("minimal"))
            return false;
        QOffscreenSurface surface;
        surface.create();
        QOpenGLContext context;
        if (!context.create() || !surface.isValid() || !context.makeCurrent(&surface))
            return false;
        const auto *renderer = reinterpret_cast<const char *>(context.functions()->glGetString(GL_RENDERER));
        const bool software = !renderer || isSoftwareRendererName(renderer);
        context.doneCurrent();
        return !software;
    }();
    return pay;
}

void TimeChartView::zoomOut()
{
    const double middle = (m_timeAxis->min() + m_timeAxis->max()) / 2.0;
    const double span = m_timeAxis->max() - m_timeAxis->min();
    m_timeAxis->setRange(middle - span, middle + span);
    emit userZoomed();
}

QImage TimeChartView::exportPicture() { return m_exportPicture ? m_exportPicture() : grab().toImage(); }

QMenu *TimeChartView::createContextMenu(QWidget *parent)
{
    auto *menu = new QMenu(parent);
    QAction *save = menu->addAction(tr("Save as PNG…"), this, [this] {
        // The picture of the moment the user asked, not of after the dialog.
        ViewExport::promptSavePng(this, m_exportName, exportPicture());
    });
    save->setObjectName(QStringLiteral("savePngAction"));
    // A right click used to zoom out; the menu keeps that one click away.
    QAction *zoom = menu->addAction(tr("Zoom out"), this, &TimeChartView::zoomOut);
    zoom->setObjectName(QStringLiteral("zoomOutAction"));
    return menu;
}

void TimeChartView::contextMenuEvent(QContextMenuEvent *event)
{
    QMenu *menu = createContextMenu(this);
    menu->setAttribute(Qt::WA_DeleteOnClose);
    menu->popup(event->globalPos());
    event->accept();
}

void TimeChartView::wheelEvent(QWheelEvent *event)
{
    const QRectF plot = chart()->plotArea();
    const QPointF position = chart()->mapFromScene(mapToScene(event->position().toPoint()));
    if (!plot.contains(position) || event->angleDelta().y() == 0) {
        QChartView::wheelEvent(event);
        return;
    }
    // Zoom about the time under the mouse, so that point stays put.
    const double factor = std::pow(0.85, event->angleDelta().y() / 120.0);
    const double fraction = (position.x() - plot.left()) / plot.width();
    const double span = m_timeAxis->max() - m_timeAxis->min();
    const double anchor = m_timeAxis->min() + fraction * span;
    const double newSpan = std::max(span * factor, 1e-3);
    m_timeAxis->setRange(anchor - fraction * newSpan, anchor + (1.0 - fraction) * newSpan);
    emit userZoomed();
    event->accept();
}

void TimeChartView::mouseMoveEvent(QMouseEvent *event)
{
    QChartView::mouseMoveEvent(event);
    const QRectF plot = chart()->plotArea();
    const QPointF position = chart()->mapFromScene(mapToScene(event->position().toPoint()));
    if (!plot.contains(position)) {
        if (m_cursorTime) {
            setCursorTime(std::nullopt);
            emit cursorLeft();
        }
        return;
    }
    const double time = chart()->mapToValue(position).x();
    setCursorTime(time);
    emit cursorMoved(time);
}

void TimeChartView::mouseReleaseEvent(QMouseEvent *event)
{
    const double min = m_timeAxis->min();
    const double max = m_timeAxis->max();
    QChartView::mouseReleaseEvent(event);
    // The rubber band (left drag) and its zoom out (right click) end here.
    if (m_timeAxis->min() != min || m_timeAxis->max() != max)
        emit userZoomed();
}

void TimeChartView::leaveEvent(QEvent *event)
{
    QChartView::leaveEvent(event);
    if (m_cursorTime) {
        setCursorTime(std::nullopt);
        emit cursorLeft();
    }
}

void TimeChartView::resizeEvent(QResizeEvent *event)
{
    QChartView::resizeEvent(event);
    placeCursor();
}

void TimeChartView::placeCursor()
{
    const QRectF plot = chart()->plotArea();
    if (!m_cursorTime || m_timeAxis->max() <= m_timeAxis->min() || *m_cursorTime < m_timeAxis->min() ||
        *m_cursorTime > m_timeAxis->max() || plot.isEmpty()) {
        m_cursorLine->hide();
        m_cursorText->hide();
        return;
    }
    const double fraction = (*m_cursorTime - m_timeAxis->min()) / (m_timeAxis->max() - m_timeAxis->min());
    const double x = plot.left() + fraction * plot.width();
    m_cursorLine->setLine(x, plot.top(), x, plot.bottom());
    m_cursorLine->show();
    // Beside the line, on the side with room for the text.
    const QRectF text = m_cursorText->boundingRect();
    const double textX = x + 6.0 + text.width() < plot.right() ? x + 6.0 : x - 6.0 - text.width();
    m_cursorText->setPos(textX, plot.top() + 4.0);
    m_cursorText->setVisible(!m_cursorText->toPlainText().isEmpty());
}

} // namespace reloki
