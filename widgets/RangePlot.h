#pragma once

#include "NeighbourSelection.h"
#include "StationState.h"
#include "TimePlot.h"

#include <QList>
#include <QPointF>

#include <optional>

class QDoubleSpinBox;
class QHBoxLayout;
class QLabel;
class QToolButton;

namespace reloki {

/// The upper plot of RangeRateChart: the range (m) of the selected
/// neighbour, TWR failures and board reboots drawn as gaps, the y axis
/// autoscaled unless fixed limits are on; its controls show the latest
/// range and set the limits.
class RangePlot : public TimePlot {
    Q_OBJECT
public:
    RangePlot(const StationState &state, RollingWindow &window, QWidget *host);
    ~RangePlot() override;

    /// The latest range and the fixed-limit controls, appended to `controls`.
    void addControls(QHBoxLayout *controls, QWidget *host);

    /// Drops the ranges of the previous neighbour; `colour` is the new one's.
    void setNeighbour(const std::optional<NeighbourKey> &key, const QColor &colour);
    /// Buffers the state's samples of the neighbour newer than the last;
    /// returns how many came.
    std::size_t pullRanges();
    void rebuildTrace(const QColor &colour);
    void draw(qint64 untilUs, double xMin, double xMax);
    void updateAxis();
    void updateValue();
    void updateCursor();
    void clear() { m_ranges.clear(); }

    void setFixed(bool fixed);
    bool isFixed() const { return m_fixed; }
    void setLimits(double minM, double maxM);
    double minM() const { return m_minM; }
    double maxM() const { return m_maxM; }

    std::size_t bufferedCount() const { return m_ranges.size(); }
    QList<QPointF> drawnPoints() const;
    int drawnRunCount() const;

private:
    void updateLimitControls();

    const StationState &m_state;
    std::optional<NeighbourKey> m_key;
    std::deque<Point> m_ranges;
    std::unique_ptr<TraceSeries> m_trace;
    double m_minM = 0.0;
    double m_maxM = 10.0;
    bool m_fixed = false;
    QLabel *m_value = nullptr;
    QToolButton *m_fixedButton = nullptr;
    QDoubleSpinBox *m_minSpin = nullptr;
    QDoubleSpinBox *m_maxSpin = nullptr;
};

} // namespace reloki
