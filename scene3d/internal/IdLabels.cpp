#include "IdLabels.h"

#include <QFontMetricsF>
#include <QPainter>

#include <algorithm>
#include <cmath>

namespace reloki {

std::vector<IdLabel> placeIdLabels(const std::vector<NeighbourLayer::Label> &labels,
                                   const std::function<std::optional<QPointF>(const Eigen::Vector3d &)> &project,
                                   const QFont &font, const std::vector<QRect> &captions, int viewHeight)
{
    constexpr double kClearPx = 2.0;
    std::vector<IdLabel> placed;
    for (const NeighbourLayer::Label &label : labels) {
        const std::optional<QPointF> at = project(label.at);
        if (!at)
            continue;
        IdLabel entry;
        entry.text = QString::fromStdString(label.text);
        entry.font = font;
        entry.font.setBold(true);
        entry.font.setPixelSize(std::max(1, static_cast<int>(std::lround(label.fontPx))));
        const QFontMetricsF metrics(entry.font);
        // Left-aligned at the point, vertically centred on it.
        entry.rect = QRectF(at->x(), at->y() - metrics.height() / 2.0, metrics.horizontalAdvance(entry.text) + 1.0,
                            metrics.height() + 1.0);
        for (std::size_t pass = 0; pass <= captions.size(); ++pass) {
            const auto covered = std::find_if(captions.begin(), captions.end(), [&](const QRect &box) {
                return QRectF(box).adjusted(-kClearPx, -kClearPx, kClearPx, kClearPx).intersects(entry.rect);
            });
            if (covered == captions.end())
                break;
            const bool top = covered->center().y() < viewHeight / 2;
            entry.rect.moveTop(top ? covered->bottom() + 1.0 + kClearPx
                                   : covered->top() - kClearPx - entry.rect.height());
        }
        entry.baseline = QPointF(entry.rect.left(), entry.rect.top() + metrics.ascent());
        entry.colour = QColor::fromRgbF(float(label.rgb[0]), float(label.rgb[1]), float(label.rgb[2]));
        entry.opacity = label.opacity;
        placed.push_back(std::move(entry));
    }
    return placed;
}

void paintIdLabels(QPainter &painter, const std::vector<IdLabel> &labels)
{
    painter.setRenderHint(QPainter::TextAntialiasing);
    for (const IdLabel &label : labels) {
        painter.setFont(label.font);
        painter.setOpacity(label.opacity);
        painter.setPen(Qt::black);
        painter.drawText(label.baseline + QPointF(1.0, 1.0), label.text);
        painter.setPen(label.colour);
        painter.drawText(label.baseline, label.text);
    }
    painter.setOpacity(1.0);
}

} // namespace reloki
