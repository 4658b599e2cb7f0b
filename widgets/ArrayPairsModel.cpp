#include "ArrayPairsModel.h"

#include <QBrush>
#include <QColor>

#include <cmath>

namespace reloki {

namespace {

// The 3D view draws ambiguous baselines in this orange; the table matches.
const QColor kAmbiguousColour(230, 120, 20);

QString fixed(double value, int decimals)
{
    // 'f' is locale-independent, so the table reads the same everywhere;
    // a "-0.000" would only be rounding noise.
    if (std::abs(value) < 0.5 * std::pow(10.0, -decimals))
        value = 0.0;
    return QString::number(value, 'f', decimals);
}

} // namespace

ArrayPairsModel::ArrayPairsModel(QObject *parent) : QAbstractTableModel(parent) {}

void ArrayPairsModel::setArray(const ArrayGeometry &array)
{
    beginResetModel();
    m_array = array;
    endResetModel();
}

void ArrayPairsModel::clear()
{
    beginResetModel();
    m_array.reset();
    endResetModel();
}

int ArrayPairsModel::rowCount(const QModelIndex &parent) const
{
    if (parent.isValid() || !m_array)
        return 0;
    return static_cast<int>(kPairCount);
}

int ArrayPairsModel::columnCount(const QModelIndex &parent) const { return parent.isValid() ? 0 : ColumnCount; }

QVariant ArrayPairsModel::data(const QModelIndex &index, int role) const
{
    if (!checkIndex(index, CheckIndexOption::IndexIsValid | CheckIndexOption::ParentIsInvalid) || !m_array)
        return {};
    const auto pair = static_cast<std::size_t>(index.row());
    const bool ambiguous = m_array->isAmbiguous(pair);
    const double length = m_array->baselineLengths()(Eigen::Index(pair));
    const int column = index.column();
    const auto rowComponent = [&](int axis) { return m_array->rows()(Eigen::Index(pair), axis); };

    switch (role) {
    case Qt::DisplayRole:
        switch (column) {
        case PairColumn:
            return QString::fromStdString(pairLabel(pair));
        case BaselineColumn:
            return fixed(length * 1e3, 2);
        case RowXColumn:
        case RowYColumn:
        case RowZColumn:
            return fixed(rowComponent(column - RowXColumn), 3);
        case AmbiguousColumn:
            return ambiguous ? tr("yes") : tr("no");
        }
        break;
    case RawValueRole:
        switch (column) {
        case PairColumn:
            return QString::fromStdString(pairLabel(pair));
        case BaselineColumn:
            return length;
        case RowXColumn:
        case RowYColumn:
        case RowZColumn:
            return rowComponent(column - RowXColumn);
        case AmbiguousColumn:
            return ambiguous;
        }
        break;
    case Qt::TextAlignmentRole:
        return column == PairColumn || column == AmbiguousColumn ? QVariant(Qt::AlignCenter)
                                                                 : QVariant(Qt::AlignRight | Qt::AlignVCenter);
    case Qt::ForegroundRole:
        if (ambiguous && column == AmbiguousColumn)
            return QBrush(kAmbiguousColour);
        break;
    case Qt::ToolTipRole:
        if (ambiguous) {
            const double halfLambdaMm = m_array->carrier().wavelength() * 1e3 / 2.0;
            return tr("Baseline %1 mm is longer than lambda/2 = %2 mm: its phase difference wraps inside the "
                      "field of view, so the bearing solve never uses this pair.")
                .arg(fixed(length * 1e3, 2), fixed(halfLambdaMm, 2));
        }
        return tr("Usable by the bearing solve when its phase difference is within the threshold.");
    default:
        break;
    }
    return {};
}

QVariant ArrayPairsModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation == Qt::Vertical) {
        if (role == Qt::DisplayRole && section >= 0 && section < rowCount())
            return section + 1;
        return {};
    }
    if (role == Qt::DisplayRole) {
        switch (section) {
        case PairColumn:
            return tr("Pair");
        case BaselineColumn:
            return tr("Baseline (mm)");
        case RowXColumn:
            return tr("a_no x");
        case RowYColumn:
            return tr("a_no y");
        case RowZColumn:
            return tr("a_no z");
        case AmbiguousColumn:
            return tr("Ambiguous");
        default:
            break;
        }
    } else if (role == Qt::ToolTipRole) {
        switch (section) {
        case PairColumn:
            return tr("Antenna pair (n,o), one-based, in the paper's order");
        case BaselineColumn:
            return tr("|b_no| = |p_n - p_o|");
        case RowXColumn:
        case RowYColumn:
        case RowZColumn:
            return tr("Unit row a_no = b_no / |b_no| in the board frame (x forward, y left, z up)");
        case AmbiguousColumn:
            return tr("Longer than lambda/2: the phase difference wraps and the pair is masked");
        default:
            break;
        }
    }
    return {};
}

Qt::ItemFlags ArrayPairsModel::flags(const QModelIndex &index) const
{
    if (!index.isValid())
        return Qt::NoItemFlags;
    return Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemNeverHasChildren;
}

} // namespace reloki
