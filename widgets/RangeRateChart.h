#pragma once

#include "NeighbourSelection.h"
#include "RatePlot.h"
#include "StationState.h"

#include <QVariantMap>
#include <QWidget>

#include <functional>
#include <memory>
#include <optional>

namespace reloki {

class ElidedLabel;
class RangePlot;
class RollingWindow;
class TimeChartView;

/// Two live plots on one time axis (Qt Charts). Top: the range (m) of the
/// selected neighbour, TWR failures and board reboots drawn as gaps, the y
/// axis autoscaled unless fixed limits are on. Bottom: the RPP rate (Hz) of
/// every neighbour, sampled from the snapshots a few times a second into a
/// bounded buffer, a colour per neighbour and a legend of checkboxes with
/// live values. Rolling window, freeze (buffers keep filling), horizontal
/// zoom (either plot, both follow) and a value cursor, jump to live, clear;
/// every trace is min/max decimated per pixel column. Each plot's "Save as
/// PNG…" saves it (the rate plot with its legend). The two plots are a
/// RangePlot and a RatePlot; the chart lays them out, shares the window,
/// the time axis and the cursor between them and follows the selection.
class RangeRateChart : public QWidget {
    Q_OBJECT
public:
    /// objectNames: "rangeRateChart"; controls "rangeRateTitle",
    /// "rangeRateWindow" (spin box, s), "rangeRateFreeze" (checkable),
    /// "rangeRateLive", "rangeRateClear", "rangeFixedLimits" (checkable),
    /// "rangeMin" and "rangeMax" (spin boxes, m), "rangeValue" (the latest
    /// range); plots "rangeView" and "rateView" with axes "rangeTimeAxis",
    /// "rangeAxis", "rateTimeAxis", "rateAxis"; the rate legend
    /// "rateLegend<slot>_<neighbourId>".
    RangeRateChart(const StationState &state, NeighbourSelection &selection, QWidget *parent = nullptr);
    ~RangeRateChart() override;

    void refresh(const StationSnapshot &snapshot);

    void setWindowSeconds(double seconds);
    double windowSeconds() const;
    void setFrozen(bool frozen);
    bool isFrozen() const;
    /// Follows the newest data again after a zoom.
    void jumpToLive();
    bool isLive() const;
    /// Drops the buffered ranges and rates; only newer ones are drawn.
    void clear();

    /// Fixed range limits instead of autoscaling (m; min < max).
    void setRangeFixed(bool fixed);
    bool isRangeFixed() const;
    void setRangeLimits(double minM, double maxM);
    /// The range axis [min, max] as drawn (m).
    std::pair<double, double> rangeAxisRange() const;
    std::pair<double, double> rateAxisRange() const;

    void setNeighbourVisible(const NeighbourKey &key, bool visible);
    bool isNeighbourVisible(const NeighbourKey &key) const;
    /// The colour of `key`'s rate trace (its colour in every view).
    std::optional<QColor> neighbourColour(const NeighbourKey &key) const;

    /// Draws with OpenGL series (default: when TimeChartView::openGlSeriesPay()).
    void setUseOpenGl(bool useOpenGl);

    /// windowSeconds, rangeFixed, rangeMinM, rangeMaxM, hiddenNeighbours.
    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

    std::size_t bufferedRangeCount() const;
    std::size_t bufferedRateCount(const NeighbourKey &key) const;
    /// The neighbours with a rate trace, in legend order.
    std::vector<NeighbourKey> rateNeighbours() const;
    /// What the range plot draws (x: s since the time origin).
    QList<QPointF> drawnRangePoints() const;
    int drawnRangeRunCount() const;
    QList<QPointF> drawnRatePoints(const NeighbourKey &key) const;
    int drawnRateRunCount(const NeighbourKey &key) const;
    /// The time axis range [min, max] in seconds (both plots share it).
    std::pair<double, double> timeRange() const;
    TimeChartView *rangeView() const;
    TimeChartView *rateView() const;
    /// The rate plot with its legend below it, as "Save as PNG…" saves it.
    QImage ratePicture();
    /// The width that shows the header (a neighbour's title, the latest
    /// range and the controls) whole.
    int headerWidth() const;

private:
    void onSelectionChanged();
    void redraw();
    void followUserZoom(TimeChartView *from);
    void applyTimeRange(double min, double max);
    void updateCursors();
    void rebuildSeries();
    QColor rangeColour() const;

    NeighbourSelection &m_selection;
    std::optional<NeighbourKey> m_key;
    std::uint64_t m_rewinds = 0; ///< the station's, when the buffers last followed it
    RollingWindow *m_window;
    std::unique_ptr<RangePlot> m_range;
    std::unique_ptr<RatePlot> m_rate;
    bool m_useOpenGl;
    ElidedLabel *m_title;
};

} // namespace reloki
