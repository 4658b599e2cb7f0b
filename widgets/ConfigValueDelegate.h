#pragma once

#include <QStyledItemDelegate>

namespace reloki {

/// Edits a value cell of a ConfigTreeModel (through any proxy): a combo
/// box of the names for enums and booleans, a line edit for numbers so
/// that any text can be typed and an out-of-range value is refused with
/// its reason instead of being clamped silently.
class ConfigValueDelegate : public QStyledItemDelegate {
    Q_OBJECT
public:
    using QStyledItemDelegate::QStyledItemDelegate;

    QWidget *createEditor(QWidget *parent, const QStyleOptionViewItem &option, const QModelIndex &index) const override;
    void setEditorData(QWidget *editor, const QModelIndex &index) const override;
    void setModelData(QWidget *editor, QAbstractItemModel *model, const QModelIndex &index) const override;
};

} // namespace reloki
