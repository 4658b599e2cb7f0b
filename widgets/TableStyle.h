#pragma once

// What the station's tables share: how a number reads in a cell, how a pair
// row's state reads and is coloured (masked rows, what-if), and how a
// table's column layout is kept in the view settings.

#include "BearingEstimator.h"

#include <QColor>
#include <QCoreApplication>
#include <QHeaderView>
#include <QString>
#include <QStyle>
#include <QTableWidget>
#include <QVariantMap>

#include <algorithm>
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
    return QCoreApplication::translate("RowState", "masked (ambiguous)");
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

/// The width a column of `view` needs for the widest line of `texts` (its
/// header and the longest values it shows): the text and the room the
/// style keeps around a cell's or a header's text.
inline int columnWidthFor(const QAbstractItemView &view, const QStringList &texts)
{
    const QFontMetrics metrics(view.font());
    int widest = 0;
    for (const QString &text : texts)
        for (const QString &line : text.split(QLatin1Char('\n')))
            widest = std::max(widest, metrics.horizontalAdvance(line));
    const QStyle *style = view.style();
    const int cellMargin = style->pixelMetric(QStyle::PM_FocusFrameHMargin, nullptr, &view) + 1;
    const int headerMargin = style->pixelMetric(QStyle::PM_HeaderMargin, nullptr, &view);
    return widest + 2 * std::max(cellMargin, headerMargin) + 2;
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
