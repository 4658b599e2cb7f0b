#include "NeighbourTableModel.h"

#include "Angles.h"
#include "StationColours.h"
#include "AwayText.h"
#include "SwarmPlacement.h"
#include "TableStyle.h"

#include <QBrush>
#include <QColor>

#include <algorithm>
#include <cmath>
#include <limits>

namespace reloki {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const QColor kNoBearingColour(200, 110, 0);

bool keyLess(const NeighbourKey &a, const NeighbourKey &b)
{
    return a.slot != b.slot ? a.slot < b.slot : a.neighbourId < b.neighbourId;
}

} // namespace

NeighbourTableModel::NeighbourTableModel(QObject *parent) : QAbstractTableModel(parent) {}

QString NeighbourTableModel::statusText(const NeighbourSample &latest, qint64 lastSeenHostUs, qint64 nowUs)
{
    if (nowUs - lastSeenHostUs > kStaleAfterUs)
        return tr("stale");
    if (!latest.twrOk)
        return tr("no bearing: TWR failed");
    switch (latest.station.status) {
    case BearingStatus::Ok:
        return tr("ok");
    case BearingStatus::TooFewRows:
        return tr("no bearing: too few rows");
    case BearingStatus::RankDeficient:
        return tr("no bearing: rank deficient");
    case BearingStatus::Ambiguous:
        return tr("no bearing: ambiguous");
    case BearingStatus::BadInput:
        break;
    }
    return tr("no bearing: no raw I/Q (bad_input)");
}

void NeighbourTableModel::refresh(const StationSnapshot &snapshot)
{
    m_nowUs = snapshot.takenHostUs;
    const int existing = static_cast<int>(m_rows.size());
    for (const NeighbourView &view : snapshot.neighbours) {
        const NeighbourKey key{view.slot, view.neighbourId};
        const auto at = std::lower_bound(m_rows.begin(), m_rows.end(), key,
                                         [](const Row &row, const NeighbourKey &k) { return keyLess(row.key, k); });
        Row fresh;
        fresh.key = key;
        fresh.latest = view.latest;
        fresh.rateHz = view.rateHz;
        fresh.lastSeenHostUs = view.lastSeenHostUs;
        if (at != m_rows.end() && at->key == key) {
            *at = fresh;
            continue;
        }
        const int row = static_cast<int>(at - m_rows.begin());
        beginInsertRows({}, row, row);
        m_rows.insert(at, fresh);
        endInsertRows();
    }
    // Neighbours missing from the snapshot (their board rebooted) keep their
    // row: "last seen" grows and they turn stale, as in the 3D view. A board
    // that is not live has every row greyed at once, saying why.
    for (Row &row : m_rows) {
        const BoardView *away = boardAway(snapshot, row.key.slot);
        row.away = away ? awayText(*away) : QString();
        placeInSwarm(row, snapshot);
    }
    m_swarmReference = snapshot.swarm ? std::optional(snapshot.swarm->referenceBoardId) : std::nullopt;
    // Every value ("last seen" at least) moves with time: one signal for all.
    if (existing > 0 && !m_rows.empty())
        emit dataChanged(index(0, 0), index(rowCount() - 1, ColumnCount - 1));
}

void NeighbourTableModel::placeInSwarm(Row &row, const StationSnapshot &snapshot) const
{
    row.swarmPosition = Eigen::Vector3d::Constant(kNaN);
    row.unplaced.clear();
    if (!snapshot.swarm)
        return;
    const BoardView *board = snapshot.board(row.key.slot);
    const SwarmPose *pose = board && board->info ? swarmPoseOf(*snapshot.swarm, board->info->boardId) : nullptr;
    if (!pose) {
        row.unplaced = board && board->info
                           ? tr("board %1 not placed: not seen by enough boards").arg(board->info->boardId)
                           : tr("The receiving board has not said its id yet");
        return;
    }
    if (pose->status != SwarmStatus::Ok) {
        row.unplaced = swarmPlacementReason(*pose, *snapshot.swarm);
        return;
    }
    if (row.latest.hasBearing())
        row.swarmPosition = toSwarmFrame(*pose, row.latest.position);
}

std::optional<NeighbourKey> NeighbourTableModel::keyAt(int row) const
{
    if (row < 0 || row >= rowCount())
        return std::nullopt;
    return m_rows[static_cast<std::size_t>(row)].key;
}

int NeighbourTableModel::rowOf(const NeighbourKey &key) const
{
    for (std::size_t i = 0; i < m_rows.size(); ++i) {
        if (m_rows[i].key == key)
            return static_cast<int>(i);
    }
    return -1;
}

int NeighbourTableModel::rowCount(const QModelIndex &parent) const
{
    return parent.isValid() ? 0 : static_cast<int>(m_rows.size());
}

int NeighbourTableModel::columnCount(const QModelIndex &parent) const { return parent.isValid() ? 0 : ColumnCount; }

QVariant NeighbourTableModel::rawValue(const Row &row, int column) const
{
    const NeighbourSample &s = row.latest;
    const bool bearing = s.hasBearing();
    switch (column) {
    case IdColumn:
        return QString::number(row.key.neighbourId);
    case BoardColumn:
        return s.boardId != 0 ? QString::number(s.boardId) : tr("not yet identified");
    case RangeColumn:
        return s.twrOk ? s.rangeM : kNaN;
    case AzimuthColumn:
        return bearing ? radToDeg(s.station.azEl.azimuth) : kNaN;
    case ElevationColumn:
        return bearing ? radToDeg(s.station.azEl.elevation) : kNaN;
    case XColumn:
    case YColumn:
    case ZColumn:
        return bearing ? s.position(column - XColumn) : kNaN;
    case RateColumn:
        return row.rateHz;
    case LastSeenColumn:
        return static_cast<double>(m_nowUs - row.lastSeenHostUs) / 1e6;
    case SwarmXColumn:
    case SwarmYColumn:
    case SwarmZColumn:
        return row.swarmPosition[column - SwarmXColumn];
    case StatusColumn:
        if (!row.away.isEmpty())
            return tr("%1 \u00b7 %2").arg(row.away, lastSeenText(row.lastSeenHostUs, m_nowUs));
        return statusText(s, row.lastSeenHostUs, m_nowUs);
    default:
        break;
    }
    return {};
}

QVariant NeighbourTableModel::data(const QModelIndex &index, int role) const
{
    if (!checkIndex(index, CheckIndexOption::IndexIsValid | CheckIndexOption::ParentIsInvalid))
        return {};
    const Row &row = m_rows[static_cast<std::size_t>(index.row())];
    const int column = index.column();
    const bool stale = m_nowUs - row.lastSeenHostUs > kStaleAfterUs || !row.away.isEmpty();

    switch (role) {
    case Qt::DisplayRole: {
        QVariant raw = rawValue(row, column);
        switch (column) {
        case RangeColumn:
        case XColumn:
        case YColumn:
        case ZColumn:
        case SwarmXColumn:
        case SwarmYColumn:
        case SwarmZColumn:
            return numberText(raw.toDouble(), 2);
        case AzimuthColumn:
        case ElevationColumn:
        case RateColumn:
        case LastSeenColumn:
            return numberText(raw.toDouble(), 1);
        default:
            return raw;
        }
    }
    case RawValueRole:
        return rawValue(row, column);
    case Qt::DecorationRole:
        if (column == IdColumn)
            return StationColours::neighbour(row.key);
        break;
    case Qt::TextAlignmentRole:
        return column == StatusColumn ? QVariant(Qt::AlignLeft | Qt::AlignVCenter)
                                      : QVariant(Qt::AlignRight | Qt::AlignVCenter);
    case Qt::ForegroundRole:
        if (stale)
            return QBrush(kStaleColour);
        if (column == StatusColumn && !row.latest.hasBearing())
            return QBrush(kNoBearingColour);
        break;
    case Qt::ToolTipRole:
        if (column >= SwarmXColumn && column <= SwarmZColumn && !row.unplaced.isEmpty())
            return row.unplaced;
        if (!row.away.isEmpty())
            return tr("The board is not connected: the last values it reported, not live ones.");
        if (column == StatusColumn && row.latest.boardDisagrees())
            return tr("The board's own mask or bearing differs from the station's recomputation "
                      "(see the masked rows view).");
        break;
    default:
        break;
    }
    return {};
}

QVariant NeighbourTableModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal)
        return {};
    if (role == Qt::DisplayRole) {
        switch (section) {
        case IdColumn:
            return tr("Id");
        case BoardColumn:
            return tr("Board");
        case RangeColumn:
            return tr("Range (m)");
        case AzimuthColumn:
            return tr("Az (deg)");
        case ElevationColumn:
            return tr("El (deg)");
        case XColumn:
            return tr("x (m)");
        case YColumn:
            return tr("y (m)");
        case ZColumn:
            return tr("z (m)");
        case RateColumn:
            return tr("Rate (Hz)");
        case LastSeenColumn:
            return tr("Last seen (s)");
        case StatusColumn:
            return tr("Status");
        case SwarmXColumn:
            return tr("Swarm x (m)");
        case SwarmYColumn:
            return tr("Swarm y (m)");
        case SwarmZColumn:
            return tr("Swarm z (m)");
        default:
            break;
        }
    } else if (role == Qt::ToolTipRole) {
        switch (section) {
        case BoardColumn:
            return tr("The receiving board's id");
        case AzimuthColumn:
        case ElevationColumn:
            return tr("The station's recomputed bearing, board frame");
        case XColumn:
        case YColumn:
        case ZColumn:
            return tr("Range times the bearing's unit vector, board frame (x forward, y left, z up)");
        case RateColumn:
            return tr("RPPs per second over the last few seconds");
        case LastSeenColumn:
            return tr("Seconds since the last RPP");
        case StatusColumn:
            return tr("Why there is no bearing, or \"stale\" after 2 s without an RPP");
        case SwarmXColumn:
        case SwarmYColumn:
        case SwarmZColumn:
            return m_swarmReference ? tr("The neighbour in the swarm frame: in board %1's frame (x forward, y left, "
                                         "z up), through the receiving board's estimated pose")
                                          .arg(*m_swarmReference)
                                    : tr("The neighbour in the swarm frame");
        default:
            break;
        }
    }
    return {};
}

Qt::ItemFlags NeighbourTableModel::flags(const QModelIndex &index) const
{
    if (!index.isValid())
        return Qt::NoItemFlags;
    return Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemNeverHasChildren;
}

} // namespace reloki
