#pragma once

#include "CovarianceMap.h"

#include <QColor>
#include <QString>
#include <QWidget>

#include <map>
#include <optional>
#include <vector>

namespace reloki {

/// A covariance map (or the comparison of two) drawn as a heatmap:
/// azimuth (pan) across, elevation (tilt) up, one range at a time or every
/// range side by side; a metric, a colour scale with its bar, hover text
/// with the cell, its value and its count. Cells without a value are left
/// empty. Paints with QPainter only: no GL, cheap to redraw.
class CovarianceHeatmap : public QWidget {
    Q_OBJECT
public:
    enum class Metric {
        GreatCircleError,  ///< mean great-circle error (deg)
        AzimuthError,      ///< mean signed azimuth error (deg)
        ElevationError,    ///< mean signed elevation error (deg)
        AzimuthAbsError,   ///< mean |azimuth error| (deg)
        ElevationAbsError, ///< mean |elevation error| (deg)
        Log10DetCov,       ///< the paper's figure of merit, log10 det(Cov_e + Cov_s)
        NoBearingRate,     ///< readings without a position / readings
        Readings,          ///< readings in the cell
    };
    enum class Scale {
        Auto,  ///< from the smallest to the largest value of the map
        Fixed, ///< setFixedLimits()
        Log,   ///< log10 of the value, auto limits; values <= 0 stay empty
    };
    /// Every range of the map side by side.
    static constexpr int kAllRanges = -1;

    /// objectName "covarianceHeatmap".
    explicit CovarianceHeatmap(QWidget *parent = nullptr);

    /// Shows one map; the range shown stays if the new map has it.
    void setMap(std::vector<CellFigures> figures);
    /// Shows the comparison of two maps in the paper's three colours.
    void setComparison(MapComparison comparison);
    void clear();

    bool isComparison() const { return m_comparison.has_value(); }
    const std::vector<CellFigures> &figures() const { return m_figures; }
    const std::optional<MapComparison> &comparison() const { return m_comparison; }

    /// The distinct ranges, pans and tilts of the map, ascending.
    const std::vector<double> &ranges() const { return m_ranges; }
    const std::vector<double> &pans() const { return m_pans; }
    const std::vector<double> &tilts() const { return m_tilts; }
    /// The range of a single-range view (the first with every range shown).
    std::optional<double> shownRange() const;
    /// An index into ranges(), or kAllRanges.
    void setRangeIndex(int index);
    int rangeIndex() const { return m_rangeIndex; }

    void setMetric(Metric metric);
    Metric metric() const { return m_metric; }
    void setScale(Scale scale);
    Scale scale() const { return m_scale; }
    /// The limits of the Fixed scale (in the metric's unit).
    void setFixedLimits(double low, double high);

    /// The limits the colour bar shows now (after the scale); nullopt
    /// when no cell has a value.
    std::optional<std::pair<double, double>> colourLimits() const;
    /// The metric's value of a cell (nullopt: empty), before the scale.
    std::optional<double> metricValue(const CellFigures &figures) const;

    /// Where a cell is drawn (widget coordinates), if it is shown.
    std::optional<QRect> cellRect(const SweepCellTruth &cell) const;
    /// The hover text of the cell under `point`; empty outside every cell.
    QString describeAt(const QPoint &point) const;
    /// The colour a cell is filled with; nullopt when it is left empty.
    std::optional<QColor> cellColour(const SweepCellTruth &cell) const;

    static QString metricName(Metric metric);
    static QString metricUnit(Metric metric);

    QSize sizeHint() const override { return {720, 420}; }
    QSize minimumSizeHint() const override { return {320, 200}; }

signals:
    /// What is drawn changed: the map, the range, the metric or the scale.
    void changed();

protected:
    void paintEvent(QPaintEvent *event) override;
    void mouseMoveEvent(QMouseEvent *event) override;
    void resizeEvent(QResizeEvent *event) override;

private:
    struct Panel {
        double rangeM = 0.0;
        QRect plot;  ///< the cells' area
        QRect title; ///< the range above it
    };
    struct Hit {
        const CellFigures *figures = nullptr;
        const CellComparison *comparison = nullptr;
        QRect rect;
    };
    void rebuildAxes();
    void layoutPanels();
    std::optional<Hit> hitAt(const QPoint &point) const;
    /// The cell's data, wherever it is drawn (no rect).
    Hit entryOf(const SweepCellTruth &cell) const;
    std::optional<Hit> hitOf(const SweepCellTruth &cell) const;
    QRect rectIn(const Panel &panel, double panDeg, double tiltDeg) const;
    std::optional<double> scaled(std::optional<double> value) const;
    QColor colourOf(double scaledValue, double low, double high) const;
    std::optional<QColor> colourOfHit(const Hit &hit, const std::optional<std::pair<double, double>> &limits) const;
    void drawPanel(QPainter &painter, const Panel &panel) const;
    void drawColourBar(QPainter &painter) const;
    /// The elevation axis's name, upright along the left of `panel`.
    void drawElevationName(QPainter &painter, const Panel &panel) const;
    void drawComparisonLegend(QPainter &painter) const;

    std::vector<CellFigures> m_figures;
    std::optional<MapComparison> m_comparison;
    std::vector<double> m_ranges;
    std::vector<double> m_pans;  ///< distinct pan values, ascending
    std::vector<double> m_tilts; ///< distinct tilt values, ascending
    /// Cell -> index into m_figures, or into the comparison's cells.
    std::map<SweepCellTruth, std::size_t, SweepCellOrder> m_index;
    int m_rangeIndex = 0;
    Metric m_metric = Metric::GreatCircleError;
    Scale m_scale = Scale::Auto;
    double m_fixedLow = 0.0;
    double m_fixedHigh = 90.0;
    std::vector<Panel> m_panels;
    QRect m_legend;
};

} // namespace reloki
