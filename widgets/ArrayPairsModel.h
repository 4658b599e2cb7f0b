#pragma once

#include "ArrayGeometry.h"

#include <QAbstractTableModel>

#include <optional>

namespace reloki {

/// Read-only table of an array's six antenna pairs in the paper's order:
/// label, baseline length, the row a_no = b_no / |b_no| (board frame) and
/// whether the pair is ambiguous. Empty until setArray().
class ArrayPairsModel : public QAbstractTableModel {
    Q_OBJECT
public:
    enum Column { PairColumn, BaselineColumn, RowXColumn, RowYColumn, RowZColumn, AmbiguousColumn, ColumnCount };

    /// Role giving the raw value: QString label, double metres, double row
    /// component or bool ambiguity.
    static constexpr int RawValueRole = Qt::UserRole + 1;

    explicit ArrayPairsModel(QObject *parent = nullptr);

    void setArray(const ArrayGeometry &array);
    void clear();
    const std::optional<ArrayGeometry> &array() const { return m_array; }

    int rowCount(const QModelIndex &parent = {}) const override;
    int columnCount(const QModelIndex &parent = {}) const override;
    QVariant data(const QModelIndex &index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;
    Qt::ItemFlags flags(const QModelIndex &index) const override;

private:
    std::optional<ArrayGeometry> m_array;
};

} // namespace reloki
