#include "ColourChipDelegate.h"

#include <QColor>
#include <QPixmap>

namespace reloki {

void ColourChipDelegate::initStyleOption(QStyleOptionViewItem *option, const QModelIndex &index) const
{
    QStyledItemDelegate::initStyleOption(option, index);
    const QVariant decoration = index.data(Qt::DecorationRole);
    if (decoration.typeId() != QMetaType::QColor)
        return;
    const QColor colour = decoration.value<QColor>();
    const QSize size = option->decorationSize;
    auto [chip, made] = m_chips.try_emplace({colour.rgba(), size.width(), size.height()});
    if (made) {
        QPixmap pixmap(size);
        pixmap.fill(colour);
        chip->second = QIcon(pixmap);
    }
    option->icon = chip->second;
}

} // namespace reloki
