#pragma once

// Internal to scene3d: never include from outside scene3d/.

#include "NeighbourLayer.h"

#include <QColor>
#include <QFont>
#include <QPointF>
#include <QRect>
#include <QRectF>
#include <QString>

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <vector>

class QPainter;

namespace reloki {

/// A neighbour's or a swarm board's id as painted over the 3D frame.
struct IdLabel {
    QString text;
    QFont font;
    QPointF baseline;
    QRectF rect; ///< widget coordinates
    QColor colour;
    double opacity = 1.0;
};

/// Places each label beside where `project` draws its point (widget
/// coordinates; nullopt when it is not drawn), in `font` made bold at the
/// label's size. A caption stays readable: a label that would cover one of
/// `captions` goes just below it (above it, for a caption in the lower half
/// of a view `viewHeight` tall), beside its marker still.
std::vector<IdLabel> placeIdLabels(const std::vector<NeighbourLayer::Label> &labels,
                                   const std::function<std::optional<QPointF>(const Eigen::Vector3d &)> &project,
                                   const QFont &font, const std::vector<QRect> &captions, int viewHeight);

/// Each label in its colour over a one-pixel black shadow.
void paintIdLabels(QPainter &painter, const std::vector<IdLabel> &labels);

} // namespace reloki
