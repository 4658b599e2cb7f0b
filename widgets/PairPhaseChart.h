#pragma once

#include "AntennaPairs.h"
#include "NeighbourSelection.h"
#include "StationState.h"
#include "TraceSeries.h"

#include <QVariantMap>
#include <QWidget>

#include <array>
#include <deque>
#include <memory>
#include <optional>

class QChart;
class QCheckBox;
class QLayout;
class QLineSeries;
class QValueAxis;

namespace reloki {

class ElidedLabel;
class RollingWindow;
class TimeChartView;

/// The six pair phase differences (deg) of the selected neighbour over
/// time (Qt Charts): fixed -180..180 axis, the threshold at +T and -T, a
/// rolling window, freeze (the buffer keeps filling), horizontal zoom and a
/// value cursor while streaming, jump to live, clear, a colour per pair and
/// a legend of checkboxes with live values. Each refresh pulls only new
/// samples and hands every series at most two points per pixel column. A
/// trace that wraps between +180 and -180 leaves at one edge and comes back
/// at the other (MinMaxDecimator::decimateWrapped), never a line across.
/// The plot's "Save as PNG…" saves it with the legend.
class PairPhaseChart : public QWidget {
    Q_OBJECT
public:
    /// objectNames: "pairPhaseChart"; controls "pairPhaseWindow" (spin box,
    /// s), "pairPhaseFreeze" (checkable), "pairPhaseLive", "pairPhaseClear",
    /// "pairPhaseTitle", "pairPhaseView" and "pairPhaseLegend0".."5".
    PairPhaseChart(const StationState &state, NeighbourSelection &selection, QWidget *parent = nullptr);
    ~PairPhaseChart() override;

    void refresh(const StationSnapshot &snapshot);

    /// The mask threshold of the board the neighbour is seen by (its
    /// pdoa.threshold_deg).
    void setThresholdDeg(double degrees);
    double thresholdDeg() const { return m_thresholdDeg; }

    void setWindowSeconds(double seconds);
    double windowSeconds() const;
    void setFrozen(bool frozen);
    bool isFrozen() const;
    /// Follows the newest data again after a zoom.
    void jumpToLive();
    bool isLive() const;
    /// Drops the buffered samples; only newer ones are drawn.
    void clear();
    void setPairVisible(std::size_t pair, bool visible);
    bool isPairVisible(std::size_t pair) const;
    /// Draws with OpenGL series (default: when TimeChartView::openGlSeriesPay()).
    void setUseOpenGl(bool useOpenGl);

    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

    std::size_t bufferedSampleCount() const { return m_buffer.size(); }
    /// What the chart currently draws for `pair` (x: s since the first
    /// sample); beyond +-180 deg, the parts of a wrapped trace the plot clips.
    QList<QPointF> drawnPoints(std::size_t pair) const;
    /// Unbroken stretches drawn for `pair`: gaps split them, and a stretch
    /// that wraps is drawn once per turn it reaches.
    int drawnRunCount(std::size_t pair) const;
    /// The trace of `pair` (< kPairCount), as drawn.
    const TraceSeries &trace(std::size_t pair) const { return *m_traces.at(pair); }
    /// The time axis range [min, max] in seconds.
    std::pair<double, double> timeRange() const;
    TimeChartView *chartView() const { return m_view; }
    /// The plot with its legend below it, as "Save as PNG…" saves it.
    QImage exportPicture();
    /// The width that shows the header (a neighbour's title and the
    /// controls) whole.
    int headerWidth() const;

    static QColor pairColour(std::size_t pair);

private:
    struct Entry {
        qint64 hostTimeUs;
        std::array<double, kPairCount> phaseDeg; ///< NaN: no phase difference
        bool breakBefore;
        std::uint16_t rppSeq;
    };
    void onSelectionChanged();
    /// Drops the buffer and takes the history the station holds afresh.
    void reload();
    /// Buffers the samples newer than the last; returns how many came.
    std::size_t pull();
    /// Whether a live redraw would move the time axis by a pixel or more.
    bool liveAxisWouldMove() const;
    void redraw();
    void applyTimeRange(double min, double max);
    void updateThresholdLines();
    void updateLegend();
    void updateCursorText();
    void buildSeries();

    const StationState &m_state;
    NeighbourSelection &m_selection;
    std::optional<NeighbourKey> m_key;
    std::deque<Entry> m_buffer;
    std::uint64_t m_rewinds = 0; ///< the station's, when the buffer was last filled afresh
    RollingWindow *m_window;
    double m_thresholdDeg;
    bool m_useOpenGl;
    std::array<bool, kPairCount> m_pairVisible{};

    QChart *m_chart;
    QValueAxis *m_timeAxis;
    QValueAxis *m_phaseAxis;
    QLineSeries *m_thresholdUpper;
    QLineSeries *m_thresholdLower;
    std::array<std::unique_ptr<TraceSeries>, kPairCount> m_traces;
    TimeChartView *m_view;
    ElidedLabel *m_title;
    QLayout *m_legendRow;
    std::array<QCheckBox *, kPairCount> m_legend{};
};

} // namespace reloki
