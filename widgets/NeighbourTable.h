#pragma once

#include "NeighbourSelection.h"
#include "StationState.h"

#include <QVariantMap>
#include <QWidget>

class QTableView;

namespace reloki {

class NeighbourTableModel;

/// The neighbour table dock: a NeighbourTableModel in a QTableView whose
/// selection is the shared NeighbourSelection, both ways.
class NeighbourTable : public QWidget {
    Q_OBJECT
public:
    /// objectNames: "neighbourTable", its view "neighbourTableView", the
    /// model "neighbourTableModel".
    explicit NeighbourTable(NeighbourSelection &selection, QWidget *parent = nullptr);

    void refresh(const StationSnapshot &snapshot);

    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

    /// The width that shows every column users read first (all but the
    /// position) without a horizontal scroll.
    int keyColumnsWidth() const;

    NeighbourTableModel *model() const { return m_model; }
    QTableView *view() const { return m_view; }

private:
    void onViewSelectionChanged();
    void followSelection();
    void fitStatusColumn();
    void showSwarmColumns(bool shown);

    NeighbourSelection &m_selection;
    NeighbourTableModel *m_model;
    QTableView *m_view;
    bool m_syncing = false;
};

} // namespace reloki
