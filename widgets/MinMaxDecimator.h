#pragma once

#include <QList>
#include <QPointF>

#include <span>
#include <vector>

namespace reloki {

/// Reduces a time series to what a plot of `columns` pixel columns can show:
/// per column the minimum and the maximum, in their time order, so spikes
/// survive. Plain data in, runs of points out; no Qt Charts.
class MinMaxDecimator {
public:
    struct Point {
        double x = 0.0;
        double y = 0.0;
        /// The line must not join this point to the one before (a board
        /// reboot, a silence): a gap, never an interpolated line.
        bool breakBefore = false;
    };
    /// One unbroken stretch of line.
    using Run = QList<QPointF>;

    /// `points` sorted by x. Points outside [xMin, xMax] are left out, a
    /// non-finite y ends the current run, and every run holds at most two
    /// points per column.
    static std::vector<Run> decimate(std::span<const Point> points, double xMin, double xMax, int columns);
};

} // namespace reloki
