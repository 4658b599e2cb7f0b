#pragma once

#include <QColor>

namespace reloki {

/// One cell of a covariance map drawn on a sphere around the frame board:
/// the patch of directions it covers (board frame, degrees) and its colour.
/// A plain value: the window builds these from the map shown.
struct CoverageCell {
    double azimuthDeg = 0.0;   ///< centre
    double elevationDeg = 0.0; ///< centre
    double widthDeg = 15.0;    ///< azimuth span
    double heightDeg = 15.0;   ///< elevation span (clamped to the poles)
    QColor colour;
};

} // namespace reloki
