#pragma once

#include "CovarianceHeatmap.h"
#include "Result.h"
#include "SessionSweep.h"

#include <QString>
#include <QVariantMap>
#include <QWidget>

#include <vector>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace reloki {

/// The covariance map of a recorded sweep, or the comparison of two
/// (A against B), with the controls of the heatmap: estimate source,
/// range (or all ranges), metric, colour scale, PNG and CSV export.
/// Recordings are read and mapped on a pool thread; the GUI thread only
/// draws.
class CovarianceMapView : public QWidget {
    Q_OBJECT
public:
    /// objectName "covarianceMapView".
    explicit CovarianceMapView(QWidget *parent = nullptr);

    /// Maps `path` in the background; loaded() or failed() follows.
    void openSweep(const QString &path);
    /// Compares the maps of `pathA` and `pathB` (each with the source chosen).
    void openComparison(const QString &pathA, const QString &pathB);
    /// The dialogs around openSweep and openComparison.
    void promptOpenSweep();
    void promptCompare();

    void setSource(SweepEstimateSource source);
    SweepEstimateSource source() const;

    CovarianceHeatmap *heatmap() const { return m_heatmap; }
    /// What the view says about the files shown, or why it shows nothing.
    QString statusText() const;
    bool isLoading() const { return m_loading > 0; }
    /// "Show on the 3D sphere" is on (the window draws the map around the board).
    bool isSphereShown() const;
    void setSphereShown(bool shown);

    /// The map or the comparison as `reloki covmap` / `covmap-compare`
    /// write it (every cell, every range), written through saveWholeFile on a
    /// pool thread; exported() or failed() follows.
    void exportCsv(const QString &path);

    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

    /// The CSV text of what is shown (header and rows).
    static std::string csvOf(const CovarianceHeatmap &heatmap);
    /// A recording's map with one estimate source; errors name the file.
    static Result<std::vector<CellFigures>> loadMap(const QString &path, SweepEstimateSource source);

signals:
    void loaded();
    void exported(const QString &path);
    void failed(const QString &message);
    /// The sphere was switched on or off, or what it should show changed.
    void sphereChanged();

private:
    void reload();
    void setStatus(const QString &text);
    void syncRanges();
    void updateFixedLimits();

    CovarianceHeatmap *m_heatmap;
    QComboBox *m_source;
    QComboBox *m_range;
    QComboBox *m_metric;
    QComboBox *m_scale;
    QDoubleSpinBox *m_fixedLow;
    QDoubleSpinBox *m_fixedHigh;
    QPushButton *m_exportPng;
    QPushButton *m_exportCsv;
    QPushButton *m_sphere;
    QLabel *m_status;
    QString m_pathA;
    QString m_pathB; ///< set: a comparison
    int m_loading = 0;
    int m_generation = 0; ///< a newer request makes older results stale
};

} // namespace reloki
