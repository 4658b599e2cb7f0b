#pragma once

#include "NeighbourSelection.h"
#include "NeighbourSample.h"
#include "StationState.h"

#include <QAbstractTableModel>

#include <limits>
#include <optional>
#include <vector>

namespace reloki {

/// One row per neighbour and receiving board (NeighbourKey), in (slot, id)
/// order: the latest range, bearing and position, the RPP rate, how long
/// ago it was last heard and its status ("ok", "no bearing: ..." or
/// "stale"; greyed with "board 3 away (reconnecting) · last seen 12 s ago"
/// while the receiving board is not live), and while the swarm frame is on
/// its position in the reference board's frame. refresh() inserts new rows and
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
        /// The neighbour in the swarm frame's reference board's frame, while
        /// the swarm frame is on (blank while the receiving board is not placed).
        SwarmXColumn,
        SwarmYColumn,
        SwarmZColumn,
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
    /// Whether the last snapshot had the swarm frame on (its columns are shown then).
    bool swarmShown() const { return m_swarmReference.has_value(); }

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
        /// The neighbour in the swarm frame (NaN: the swarm frame is off or
        /// the receiving board not placed, `unplaced` then says why).
        Eigen::Vector3d swarmPosition = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
        QString unplaced;
    };
    void placeInSwarm(Row &row, const StationSnapshot &snapshot) const;
    QVariant rawValue(const Row &row, int column) const;

    std::vector<Row> m_rows;
    qint64 m_nowUs = 0;
    std::optional<std::uint16_t> m_swarmReference;
};

} // namespace reloki
