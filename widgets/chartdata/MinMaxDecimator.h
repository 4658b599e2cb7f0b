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

    /// decimate() for an angle that wraps, y in [-period/2, period/2] (a
    /// phase in degrees: period 360). Each run is unwrapped, every step taken
    /// the short way round, decimated, and drawn once for each turn it
    /// reaches, shifted by whole periods into view. A wrap is then the line
    /// leaving at one edge and coming back at the other, never a line
    /// across the plot; points beyond the edges are the part of a turn the
    /// plot clips. A trace hugging +-period/2 costs two runs, not one per
    /// wrap, and no drawn segment spans more than half a period unless the
    /// values of one column do.
    static std::vector<Run> decimateWrapped(std::span<const Point> points, double xMin, double xMax, int columns,
                                            double period);
};

} // namespace reloki
