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
        const long pointColumn =
            std::min(static_cast<long>((point.x - xMin) / columnWidth), static_cast<long>(columns - 1));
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

std::vector<MinMaxDecimator::Run> MinMaxDecimator::decimateWrapped(std::span<const Point> points, double xMin,
                                                                   double xMax, int columns, double period)
{
    if (!(period > 0.0) || !std::isfinite(period))
        return decimate(points, xMin, xMax, columns);
    const double half = period / 2.0;

    std::vector<Point> unwrapped;
    unwrapped.reserve(points.size());
    bool haveLast = false;
    Point last; // the previous point, raw and unwrapped
    double lastUnwrapped = 0.0;
    for (const Point &point : points) {
        if (point.x < xMin || !std::isfinite(point.x))
            continue;
        if (point.x > xMax)
            break;
        if (point.breakBefore || !std::isfinite(point.y))
            haveLast = false;
        if (!std::isfinite(point.y)) {
            unwrapped.push_back(point);
            continue;
        }
        double y = point.y;
        if (haveLast) {
            y = lastUnwrapped + std::remainder(point.y - last.y, period);
            // A trace that keeps turning one way stays within a turn of the
            // view, so it needs at most three copies: a fresh run from the
            // previous point, whole turns back, keeps the line unbroken.
            if (std::abs(y) > period) {
                const double turns = period * std::round(y / period);
                unwrapped.push_back({last.x, lastUnwrapped - turns, true});
                y -= turns;
            }
        }
        unwrapped.push_back({point.x, y, point.breakBefore});
        last = point;
        lastUnwrapped = y;
        haveLast = true;
    }

    std::vector<Run> runs;
    for (Run &run : decimate(unwrapped, xMin, xMax, columns)) {
        double low = run.first().y();
        double high = low;
        for (const QPointF &p : run) {
            low = std::min(low, p.y());
            high = std::max(high, p.y());
        }
        // The turns k whose copy, y - k * period, reaches into [-half, half).
        const long first = static_cast<long>(std::floor((low - half) / period)) + 1;
        const long lastTurn = static_cast<long>(std::floor((high + half) / period));
        for (long k = first; k <= lastTurn; ++k) {
            if (k == 0) {
                runs.push_back(run);
                continue;
            }
            Run shifted = run;
            for (QPointF &p : shifted)
                p.setY(p.y() - static_cast<double>(k) * period);
            runs.push_back(std::move(shifted));
        }
    }
    return runs;
}

} // namespace reloki
