#include "MinMaxDecimator.h"

#include <algorithm>
#include <cmath>

namespace reloki {

std::vector<MinMaxDecimator::Run> MinMaxDecimator::decimate(std::span<const Point> points, double xMin, double xMax,
                                                             int columns)
{
    std::vector<Run> runs;
    if (points.empty() || columns <= 0 || !(xMax > xMin) || !std::isfinite(xMin) || !std::isfinite(xMax))
        return runs;
    const double columnWidth = (xMax - xMin) / columns;

    // The column being gathered: its first-seen extreme is emitted first so
    // the line keeps the order the values arrived in.
    bool haveColumn = false;
    long column = 0;
    const Point *lowest = nullptr;
    const Point *highest = nullptr;
    Run current;

    const auto flushColumn = [&] {
        if (!haveColumn)
            return;
        if (lowest == highest) {
            current.append({lowest->x, lowest->y});
        } else if (lowest->x <= highest->x) {
            current.append({lowest->x, lowest->y});
            current.append({highest->x, highest->y});
        } else {
            current.append({highest->x, highest->y});
            current.append({lowest->x, lowest->y});
        }
        haveColumn = false;
    };
    const auto endRun = [&] {
        flushColumn();
        if (!current.isEmpty())
            runs.push_back(std::move(current));
        current = Run();
    };

    for (const Point &point : points) {
        if (point.x < xMin || !std::isfinite(point.x))
            continue;
        if (point.x > xMax)
            break;
        if (point.breakBefore)
            endRun();
        if (!std::isfinite(point.y)) {
            endRun();
            continue;
        }
        const long pointColumn = std::min(static_cast<long>((point.x - xMin) / columnWidth), static_cast<long>(columns - 1));
        if (haveColumn && pointColumn != column)
            flushColumn();
        if (!haveColumn) {
            haveColumn = true;
            column = pointColumn;
            lowest = highest = &point;
            continue;
        }
        if (point.y < lowest->y)
            lowest = &point;
        if (point.y > highest->y)
            highest = &point;
    }
    endRun();
    return runs;
}

} // namespace reloki
