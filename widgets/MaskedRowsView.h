#pragma once

#include "NeighbourSelection.h"
#include "StationState.h"

#include <QVariantMap>
#include <QWidget>

#include <optional>

class QLabel;
class QTableWidget;

namespace reloki {

/// Why the estimator decided what it did, for the selected neighbour's
/// latest RPP: its six pair rows (pair, baseline, phase difference,
/// incidence angle, used or masked and why, residual) and, beside them, the
/// board's own mask and bearing against the station's recomputation, with
/// disagreements highlighted by colour and a text badge. While the board
/// is not live, all of it is greyed and the badge says so and how old it is.
class MaskedRowsView : public QWidget {
    Q_OBJECT
public:
    enum Column { PairColumn, BaselineColumn, PhaseColumn, IncidenceColumn, StateColumn, ResidualColumn, ColumnCount };

    /// objectNames: "maskedRowsView"; "maskedRowsTable" (6 rows),
    /// "maskedRowsTitle", "maskedRowsBadge", "maskedRowsBoardMask",
    /// "maskedRowsStationMask", "maskedRowsBoardBearing",
    /// "maskedRowsStationBearing".
    explicit MaskedRowsView(NeighbourSelection &selection, QWidget *parent = nullptr);

    void refresh(const StationSnapshot &snapshot);

    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

    /// The width that shows the pair, row state, phase and residual
    /// columns and the board-against-station panel without a scroll.
    int keyColumnsWidth() const;

    /// Whether the latest sample shown has the board disagreeing.
    bool showsDisagreement() const { return m_disagrees; }

private:
    void showNothing(const QString &why);
    void showSample(const NeighbourSample &sample, const BoardView *board);
    /// Greys what showSample showed, its board not live, and says why.
    void showAway(const QString &why);

    NeighbourSelection &m_selection;
    QTableWidget *m_table;
    QLabel *m_title;
    QLabel *m_badge;
    QLabel *m_boardMask;
    QLabel *m_stationMask;
    QLabel *m_boardBearing;
    QLabel *m_stationBearing;
    QWidget *m_compare = nullptr;
    bool m_disagrees = false;
    std::optional<std::pair<qint64, NeighbourKey>> m_shown; ///< the sample on screen
    QString m_shownAway;                                    ///< why its board is not live, or empty
};

} // namespace reloki
