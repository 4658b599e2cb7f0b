#include "ReplayTimeline.h"

#include <QHelpEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPolygon>
#include <QStyle>
#include <QStringList>
#include <QStyleOptionSlider>
#include <QToolTip>

#include <cstdlib>
#include <set>
#include <utility>

namespace reloki {

namespace {

constexpr int kMaxToolTipMarkers = 5;

} // namespace

ReplayTimeline::ReplayTimeline(QWidget *parent) : QSlider(Qt::Horizontal, parent)
{
    setMinimumHeight(26); // room for the ticks above and below the groove
    setMouseTracking(true);
}

void ReplayTimeline::setMarkers(std::vector<Marker> markers)
{
    m_markers = std::move(markers);
    update();
}

std::pair<int, int> ReplayTimeline::ends() const
{
    QStyleOptionSlider option;
    initStyleOption(&option);
    const auto centreAt = [&](int value) {
        option.sliderPosition = value;
        option.sliderValue = value;
        return style()->subControlRect(QStyle::CC_Slider, &option, QStyle::SC_SliderHandle, this).center().x();
    };
    return {centreAt(minimum()), centreAt(maximum())};
}

int ReplayTimeline::xOf(int value, std::pair<int, int> ends) const
{
    // The style places the handle linearly between its two ends.
    return ends.first + QStyle::sliderPositionFromValue(minimum(), maximum(), value, ends.second - ends.first);
}

int ReplayTimeline::xOfValue(int value) const { return xOf(value, ends()); }

int ReplayTimeline::markerNear(int x) const
{
    const std::pair<int, int> span = ends();
    int nearest = -1;
    int nearestDistance = kHitPixels + 1;
    for (std::size_t i = 0; i < m_markers.size(); ++i) {
        const int distance = std::abs(xOf(m_markers[i].value, span) - x);
        if (distance < nearestDistance) {
            nearest = static_cast<int>(i);
            nearestDistance = distance;
        }
    }
    return nearest;
}

void ReplayTimeline::paintEvent(QPaintEvent *event)
{
    QSlider::paintEvent(event);
    if (m_markers.empty())
        return;
    QPainter painter(this);
    painter.setRenderHint(QPainter::Antialiasing, false);
    // A tick from top to bottom with a small flag on top; many markers on
    // one pixel column (a sweep's cells) are drawn once.
    std::set<std::pair<int, QRgb>> drawn;
    const std::pair<int, int> span = ends();
    const int top = 1;
    const int bottom = height() - 2;
    for (const Marker &marker : m_markers) {
        const int x = xOf(marker.value, span);
        if (!drawn.insert({x, marker.colour.rgb()}).second)
            continue;
        painter.setPen(Qt::NoPen);
        painter.setBrush(marker.colour);
        painter.drawRect(x - 1, top, 2, bottom - top);
        painter.drawPolygon(QPolygon({QPoint(x - 3, top), QPoint(x + 3, top), QPoint(x, top + 4)}));
    }
}

bool ReplayTimeline::event(QEvent *event)
{
    if (event->type() == QEvent::ToolTip) {
        const auto *help = static_cast<QHelpEvent *>(event);
        QStringList lines;
        // Every marker under the pointer, the nearest first.
        const int nearest = markerNear(help->pos().x());
        if (nearest >= 0) {
            lines << m_markers[static_cast<std::size_t>(nearest)].toolTip;
            const std::pair<int, int> span = ends();
            const int x = xOf(m_markers[static_cast<std::size_t>(nearest)].value, span);
            for (std::size_t i = 0; i < m_markers.size() && lines.size() < kMaxToolTipMarkers; ++i)
                if (static_cast<int>(i) != nearest && std::abs(xOf(m_markers[i].value, span) - x) <= 1)
                    lines << m_markers[i].toolTip;
            QToolTip::showText(help->globalPos(), lines.join(QLatin1Char('\n')), this);
            return true;
        }
    }
    return QSlider::event(event);
}

void ReplayTimeline::mousePressEvent(QMouseEvent *event)
{
    if (event->button() == Qt::LeftButton && isEnabled()) {
        QStyleOptionSlider option;
        initStyleOption(&option);
        const bool onHandle = style()->hitTestComplexControl(QStyle::CC_Slider, &option, event->position().toPoint(),
                                                             this) == QStyle::SC_SliderHandle;
        const int marker = onHandle ? -1 : markerNear(event->position().toPoint().x());
        if (marker >= 0) {
            event->accept();
            emit markerClicked(marker);
            return;
        }
    }
    QSlider::mousePressEvent(event);
}

} // namespace reloki
