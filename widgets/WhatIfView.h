#pragma once

#include "BearingEstimator.h"
#include "EstimationSettings.h"
#include "NeighbourSelection.h"
#include "StationState.h"

#include <QVariantMap>
#include <QWidget>

#include <optional>

class QLabel;
class QTableWidget;

namespace reloki {

class ConfigDocument;

/// What the editor's unwritten edits would do to the selected neighbour's
/// latest estimate: its six pair rows, mask and bearing as the station
/// computes them now, beside the same raw phases estimated again with the
/// edited parameters (model/EstimationSettings and BearingEstimator), rows
/// that would change highlighted. It previews the edited board's
/// neighbours only.
///
/// The estimate with the edits is made in the pipeline thread, like the
/// station's own: the view asks for it (previewRequested, routed by the
/// window to PipelineHost::setWhatIf) and shows the first sample that
/// carries the current version of the edits.
class WhatIfView : public QWidget {
    Q_OBJECT
public:
    enum Column { PairColumn, PhaseNowColumn, RowNowColumn, PhaseEditedColumn, RowEditedColumn, ColumnCount };

    /// objectNames: "whatIfView", "whatIfTitle", "whatIfTable",
    /// "whatIfMaskNow", "whatIfMaskEdited", "whatIfBearingNow",
    /// "whatIfBearingEdited", "whatIfSummary".
    WhatIfView(ConfigDocument &document, NeighbourSelection &selection, QWidget *parent = nullptr);

    void refresh(const StationSnapshot &snapshot);

    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

    /// The estimate shown as "now" and the one with the edits, when a
    /// sample of the edited board's selected neighbour is shown.
    const std::optional<BearingEstimate> &liveEstimate() const { return m_live; }
    const std::optional<BearingEstimate> &editedEstimate() const { return m_edited; }
    QString summaryText() const;

signals:
    /// The edited board's samples should carry their phases estimated with
    /// `settings` (nullopt: no preview), tagged `generation`.
    void previewRequested(int slot, const std::optional<reloki::EstimationSettings> &settings, quint64 generation);

private:
    /// Asks for the preview of the edits as they are now.
    void requestPreview();
    void showNothing(const QString &why);
    void recompute();

    ConfigDocument &m_document;
    NeighbourSelection &m_selection;
    QLabel *m_title;
    QTableWidget *m_table;
    QLabel *m_maskNow;
    QLabel *m_maskEdited;
    QLabel *m_bearingNow;
    QLabel *m_bearingEdited;
    QLabel *m_summary;
    std::optional<NeighbourSample> m_sample;
    std::optional<BearingEstimate> m_live;
    std::optional<BearingEstimate> m_edited;
    bool m_dirty = true;
    /// Set while the edited board is away: "board 3 away (...), last seen 12 s ago".
    QString m_away;
    quint64 m_generation = 0;
    std::optional<int> m_previewSlot;           ///< the slot asked for last
    std::optional<std::string> m_settingsError; ///< why the edits make no estimator
};

} // namespace reloki
