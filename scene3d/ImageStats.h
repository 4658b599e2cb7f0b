#pragma once

#include <QColor>

class QImage;

namespace reloki {

/// How much of an image is background: the check that tells a rendered 3D
/// view from a black, blank or background-only one, used by --screenshot
/// and the GL tests.
struct ImageStats {
    /// Share of pixels (0..1) that have the image's most common colour.
    double dominantShare = 1.0;
    QColor dominantColor;
    /// Share of pixels that differ clearly from their row's most common
    /// colour. A background gradient varies by row only, so this counts
    /// what is drawn over it.
    double foregroundShare = 0.0;
    /// Mean of (r + g + b) / 3 over all pixels, 0..255.
    double meanLevel = 0.0;
    int pixelCount = 0;

    static ImageStats of(const QImage &image);
    /// How far apart two colours are: the sum of the r, g and b differences.
    static int colourDistance(QRgb a, QRgb b);

    /// Not black, not one colour, and at least `minForeground` of the pixels
    /// stand out from the background.
    bool looksRendered(double minForeground = 0.01) const;
};

} // namespace reloki
