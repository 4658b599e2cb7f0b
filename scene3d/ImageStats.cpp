#include "ImageStats.h"

#include <QHash>
#include <QImage>

#include <cstdlib>

namespace reloki {

namespace {

// Summed over r, g and b: above dithering and gradient steps, below any
// line or text the view draws.
constexpr int kForegroundThreshold = 30;

QRgb mostCommon(const QHash<QRgb, int> &counts, int *count)
{
    QRgb best = 0;
    int bestCount = 0;
    for (auto it = counts.cbegin(); it != counts.cend(); ++it) {
        if (it.value() > bestCount) {
            bestCount = it.value();
            best = it.key();
        }
    }
    *count = bestCount;
    return best;
}

} // namespace

int ImageStats::colourDistance(QRgb a, QRgb b)
{
    return std::abs(qRed(a) - qRed(b)) + std::abs(qGreen(a) - qGreen(b)) + std::abs(qBlue(a) - qBlue(b));
}

ImageStats ImageStats::of(const QImage &image)
{
    ImageStats stats;
    if (image.isNull())
        return stats;
    // Alpha is dropped: a view grabbed with alpha 0 and one that is really
    // dark must count the same.
    const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
    QHash<QRgb, int> counts;
    QHash<QRgb, int> rowCounts;
    double levelSum = 0.0;
    long foreground = 0;
    for (int y = 0; y < rgb.height(); ++y) {
        const auto *line = reinterpret_cast<const QRgb *>(rgb.constScanLine(y));
        rowCounts.clear();
        for (int x = 0; x < rgb.width(); ++x) {
            const QRgb pixel = line[x] | 0xff000000u;
            ++counts[pixel];
            ++rowCounts[pixel];
            levelSum += (qRed(pixel) + qGreen(pixel) + qBlue(pixel)) / 3.0;
        }
        int rowModeCount = 0;
        const QRgb rowMode = mostCommon(rowCounts, &rowModeCount);
        for (int x = 0; x < rgb.width(); ++x) {
            if (colourDistance(line[x] | 0xff000000u, rowMode) > kForegroundThreshold)
                ++foreground;
        }
    }
    stats.pixelCount = rgb.width() * rgb.height();
    int dominantCount = 0;
    stats.dominantColor = QColor::fromRgb(mostCommon(counts, &dominantCount));
    if (stats.pixelCount > 0) {
        stats.dominantShare = double(dominantCount) / stats.pixelCount;
        stats.foregroundShare = double(foreground) / stats.pixelCount;
        stats.meanLevel = levelSum / stats.pixelCount;
    }
    return stats;
}

bool ImageStats::looksRendered(double minForeground) const
{
    return pixelCount > 0 && meanLevel > 8.0 && dominantShare < 0.97 && foregroundShare >= minForeground;
}

} // namespace reloki
