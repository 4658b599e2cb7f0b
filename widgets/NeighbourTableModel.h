#pragma once

#include "NeighbourSelection.h"
#include "NeighbourSample.h"
#include "StationState.h"

#include <QAbstractTableModel>

#include <optional>
#include <vector>

namespace reloki {

/// One row per neighbour and receiving board (NeighbourKey), in (slot, id)
/// order: the latest range, bearing and position, the RPP rate, how long
/// ago it was last heard and its status ("ok", "no bearing: ..." or
/// "stale"; greyed with "board 3 away (reconnecting) · last seen 12 s ago"
/// while the receiving board is not live). refresh() inserts new rows and
/// updates the others with one dataChanged; rows are never reset, so
/// selections and scroll positions survive the 30 Hz refresh.
class NeighbourTableModel : public QAbstractTableModel {
    Q_OBJECT
public:
    enum Column {
        IdColumn,
        BoardColumn,
        RangeColumn,
        AzimuthColumn,
        ElevationColumn,
        XColumn,
        YColumn,
        ZColumn,
        RateColumn,
        LastSeenColumn,
        StatusColumn,
        ColumnCount
    };

    /// Raw values: double (NaN when there is none) for numbers, QString
    /// for id, board and status.
    static constexpr int RawValueRole = Qt::UserRole + 1;
    /// Silence after which a neighbour is "stale" (the board session's
    /// stale timeout).
    static constexpr qint64 kStaleAfterUs = 2'000'000;

    explicit NeighbourTableModel(QObject *parent = nullptr);

    void refresh(const StationSnapshot &snapshot);

    std::optional<NeighbourKey> keyAt(int row) const;
    /// The row of `key`, or -1.
    int rowOf(const NeighbourKey &key) const;
    /// "ok", "no bearing: too few rows", ..., "stale".
    static QString statusText(const NeighbourSample &latest, qint64 lastSeenHostUs, qint64 nowUs);

    int rowCount(const QModelIndex &parent = {}) const override;
    int columnCount(const QModelIndex &parent = {}) const override;
    QVariant data(const QModelIndex &index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;
    Qt::ItemFlags flags(const QModelIndex &index) const override;

private:
    struct Row {
        NeighbourKey key;
        NeighbourSample latest;
        double rateHz = 0.0;
        qint64 lastSeenHostUs = 0;
        /// Why the receiving board is not live ("board 3 away (reconnecting)"), or empty.
        QString away;
    };
    QVariant rawValue(const Row &row, int column) const;

    std::vector<Row> m_rows;
    qint64 m_nowUs = 0;
};

} // namespace reloki
