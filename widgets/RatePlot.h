#pragma once

#include "NeighbourSelection.h"
#include "StationState.h"
#include "TimePlot.h"

#include <QColor>
#include <QList>
#include <QPointF>
#include <QRect>

#include <functional>
#include <map>
#include <optional>

class QCheckBox;
class QLayout;

namespace reloki {

class FlowLayout;

/// The lower plot of RangeRateChart: the RPP rate (Hz) of every neighbour,
/// sampled from the snapshots a few times a second into a bounded buffer,
/// a colour per neighbour and a legend of checkboxes with live values.
class RatePlot : public TimePlot {
    Q_OBJECT
public:
    RatePlot(RollingWindow &window, QWidget *host);
    ~RatePlot() override;

    /// The legend (a label, then a checkbox per neighbour in key order),
    /// for the chart to lay out below the plots.
    QLayout *createLegend();
    QRect legendGeometry() const;

    /// Returns whether a trace gained a point, came or went.
    bool sampleRates(const StationSnapshot &snapshot);
    void rebuildTraces();
    void draw(qint64 untilUs, double xMin, double xMax);
    void updateAxis();
    void updateLegends();
    void updateCursor();
    void clear();
    /// Drops every rate sampled at or after `hostUs` (a replay went back there).
    void dropFrom(qint64 hostUs);

    void setNeighbourVisible(const NeighbourKey &key, bool visible);
    bool isNeighbourVisible(const NeighbourKey &key) const;
    /// The neighbours hidden, including those without a trace yet.
    std::vector<NeighbourKey> hiddenNeighbours() const;
    /// Shows every neighbour but those of `hide`.
    void setHiddenNeighbours(const std::vector<NeighbourKey> &hide);

    std::size_t bufferedCount(const NeighbourKey &key) const;
    std::vector<NeighbourKey> neighbours() const;
    /// The colour of `key`'s trace, the neighbour's in every view; nullopt
    /// before it has a trace.
    std::optional<QColor> colourOf(const NeighbourKey &key) const;
    QList<QPointF> drawnPoints(const NeighbourKey &key) const;
    int drawnRunCount(const NeighbourKey &key) const;

signals:
    /// A neighbour was shown or hidden: the chart draws anew.
    void visibilityChanged();

private:
    struct RateTrace {
        std::deque<Point> points;
        std::unique_ptr<TraceSeries> series;
        QCheckBox *legend = nullptr;
        QColor colour;
        QString board; ///< boardName() of the board hearing it
        double latestHz = 0.0;
        qint64 heardUs = -1;      ///< the neighbour's latest report
        qint64 heardSinceUs = -1; ///< its first report after a silence
        bool visible = true;
    };
    using KeyOrder = std::pair<int, std::uint16_t>;
    static KeyOrder order(const NeighbourKey &key) { return {key.slot, key.neighbourId}; }

    RateTrace &rateTrace(const NeighbourKey &key);
    QString rateLabel(const KeyOrder &at) const;

    QWidget *m_host;
    std::map<KeyOrder, RateTrace> m_rates;
    std::map<KeyOrder, bool> m_hidden; ///< restored before the neighbour appears
    FlowLayout *m_legend = nullptr;    ///< wraps: one entry per neighbour
};

} // namespace reloki
