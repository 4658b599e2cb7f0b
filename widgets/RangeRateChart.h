#pragma once

#include "NeighbourSelection.h"
#include "StationState.h"
#include "TraceSeries.h"

#include <QVariantMap>
#include <QWidget>

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>

class QChart;
class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QToolButton;
class QValueAxis;

namespace reloki {

class ElidedLabel;
class FlowLayout;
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
/// PNG…" saves it (the rate plot with its legend).
class RangeRateChart : public QWidget {
    Q_OBJECT
public:
    using NeighbourColours = std::function<QColor(std::uint16_t neighbourId)>;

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
    bool isRangeFixed() const { return m_rangeFixed; }
    void setRangeLimits(double minM, double maxM);
    /// The range axis [min, max] as drawn (m).
    std::pair<double, double> rangeAxisRange() const;
    std::pair<double, double> rateAxisRange() const;

    void setNeighbourVisible(const NeighbourKey &key, bool visible);
    bool isNeighbourVisible(const NeighbourKey &key) const;
    /// The colour of each neighbour's rate trace (default: neighbourColour),
    /// so the window can give a neighbour the same colour in every view.
    void setNeighbourColours(NeighbourColours colours);
    static QColor neighbourColour(std::uint16_t neighbourId);

    /// Draws with OpenGL series (default: when TimeChartView::openGlSeriesPay()).
    void setUseOpenGl(bool useOpenGl);

    /// windowSeconds, rangeFixed, rangeMinM, rangeMaxM, hiddenNeighbours.
    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

    std::size_t bufferedRangeCount() const { return m_ranges.size(); }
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
    TimeChartView *rangeView() const { return m_rangeView; }
    TimeChartView *rateView() const { return m_rateView; }
    /// The rate plot with its legend below it, as "Save as PNG…" saves it.
    QImage ratePicture();

private:
    struct Point {
        qint64 hostTimeUs;
        double value; ///< NaN: a gap (TWR failed)
        bool breakBefore;
        std::uint16_t rppSeq = 0; ///< the RPP's, for range points
    };
    struct RateTrace {
        std::deque<Point> points;
        std::unique_ptr<TraceSeries> series;
        QCheckBox *legend = nullptr;
        double latestHz = 0.0;
        bool visible = true;
    };
    using KeyOrder = std::pair<int, std::uint16_t>;
    static KeyOrder order(const NeighbourKey &key) { return {key.slot, key.neighbourId}; }

    void onSelectionChanged();
    void pullRanges();
    void sampleRates(const StationSnapshot &snapshot);
    RateTrace &rateTrace(const NeighbourKey &key);
    void redraw();
    void followUserZoom(TimeChartView *from);
    void applyTimeRange(double min, double max);
    void updateRangeAxis();
    void updateRateAxis();
    void updateLegends();
    void updateRangeCursor();
    void updateRateCursor();
    void updateLimitControls();
    void rebuildSeries();
    QString rateLabel(const KeyOrder &at) const;
    QColor rangeColour() const;
    std::unique_ptr<TraceSeries> makeTrace(QChart *chart, QValueAxis *yAxis, const QColor &colour,
                                           const QString &name) const;

    const StationState &m_state;
    NeighbourSelection &m_selection;
    std::optional<NeighbourKey> m_key;
    std::deque<Point> m_ranges;
    std::map<KeyOrder, RateTrace> m_rates;
    std::map<KeyOrder, bool> m_hidden; ///< restored before the neighbour appears
    NeighbourColours m_colours;
    RollingWindow *m_window;
    double m_rangeMinM = 0.0;
    double m_rangeMaxM = 10.0;
    bool m_rangeFixed = false;
    bool m_useOpenGl;

    QChart *m_rangeChart;
    QValueAxis *m_rangeTimeAxis;
    QValueAxis *m_rangeAxis;
    std::unique_ptr<TraceSeries> m_rangeTrace;
    QChart *m_rateChart;
    QValueAxis *m_rateTimeAxis;
    QValueAxis *m_rateAxis;
    TimeChartView *m_rangeView;
    TimeChartView *m_rateView;
    ElidedLabel *m_title;
    QLabel *m_rangeValue;
    QToolButton *m_fixedButton;
    QDoubleSpinBox *m_minSpin;
    QDoubleSpinBox *m_maxSpin;
    FlowLayout *m_rateLegend; ///< wraps: one entry per neighbour
};

} // namespace reloki
