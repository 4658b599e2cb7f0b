#pragma once

// What the station's tables share: how a number reads in a cell, how a pair
// row's state reads and is coloured (masked rows, what-if), and how a
// table's column layout is kept in the view settings.

#include "BearingEstimator.h"

#include <QColor>
#include <QCoreApplication>
#include <QHeaderView>
#include <QString>
#include <QTableWidget>
#include <QVariantMap>

#include <cmath>

namespace reloki {

/// A number as tables and their panels show it: `decimals` fixed decimals,
/// a dash, not "nan", for a missing value (users should see that it is
/// missing), and never "-0.0".
inline QString numberText(double value, int decimals)
{
    if (!std::isfinite(value))
        return QStringLiteral("\u2014");
    if (std::abs(value) < 0.5 * std::pow(10.0, -decimals))
        value = 0.0;
    return QString::number(value, 'f', decimals);
}

inline const QColor kRowUsedColour(30, 130, 50);
inline const QColor kRowMaskedColour(200, 110, 0);

inline QString rowStateText(RowState state)
{
    switch (state) {
    case RowState::Used:
        return QCoreApplication::translate("RowState", "used");
    case RowState::MaskedThreshold:
        return QCoreApplication::translate("RowState", "masked (threshold)");
    case RowState::MaskedAmbiguous:
        break;
    }
    return QCoreApplication::translate("RowState", "masked (ambiguous pair)");
}

inline QColor rowStateColour(RowState state) { return state == RowState::Used ? kRowUsedColour : kRowMaskedColour; }

/// A read-only table of the six pair rows: no editing, selection or
/// focus, rows one line high, the last column filling the width.
inline void setUpPairRowsTable(QTableWidget *table)
{
    table->verticalHeader()->hide();
    table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table->setSelectionMode(QAbstractItemView::NoSelection);
    table->setFocusPolicy(Qt::NoFocus);
    table->horizontalHeader()->setStretchLastSection(true);
    table->verticalHeader()->setDefaultSectionSize(table->fontMetrics().height() + 6);
}

/// A table's column widths and order, as its view settings hold them.
inline QVariantMap headerSettings(const QHeaderView *header)
{
    return {{QStringLiteral("header"), header->saveState()}};
}

inline void restoreHeaderSettings(QHeaderView *header, const QVariantMap &settings)
{
    const QByteArray state = settings.value(QStringLiteral("header")).toByteArray();
    if (!state.isEmpty())
        header->restoreState(state);
}

} // namespace reloki
