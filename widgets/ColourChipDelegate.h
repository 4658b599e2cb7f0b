#pragma once

#include <QIcon>
#include <QRgb>
#include <QStyledItemDelegate>

#include <map>
#include <tuple>

namespace reloki {

/// Draws a cell whose decoration is a QColor (a neighbour's colour chip) as
/// Qt's delegate does, from one icon per colour and size. Qt's own makes a
/// new pixmap at every paint, and each new pixmap drawn takes an entry of
/// Qt's pixmap cache: a table repainted at the refresh rate filled that
/// cache (10 MB) over the first minutes of a session.
class ColourChipDelegate : public QStyledItemDelegate {
    Q_OBJECT
public:
    using QStyledItemDelegate::QStyledItemDelegate;

protected:
    void initStyleOption(QStyleOptionViewItem *option, const QModelIndex &index) const override;

private:
    mutable std::map<std::tuple<QRgb, int, int>, QIcon> m_chips; ///< by colour, width, height
};

} // namespace reloki
