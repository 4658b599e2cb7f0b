#include "ConfigValueDelegate.h"

#include "ConfigTreeModel.h"
#include "ParameterSchema.h"

#include <QAbstractProxyModel>
#include <QComboBox>
#include <QLineEdit>

namespace reloki {

namespace {

/// The spec behind `index`, whatever proxies sit between.
const ParameterSpec *specOf(const QModelIndex &index)
{
    QModelIndex source = index;
    while (const auto *proxy = qobject_cast<const QAbstractProxyModel *>(source.model()))
        source = proxy->mapToSource(source);
    const auto *model = qobject_cast<const ConfigTreeModel *>(source.model());
    return model ? model->specAt(source) : nullptr;
}

} // namespace

QWidget *ConfigValueDelegate::createEditor(QWidget *parent, const QStyleOptionViewItem &option,
                                           const QModelIndex &index) const
{
    const ParameterSpec *spec = specOf(index);
    if (!spec)
        return QStyledItemDelegate::createEditor(parent, option, index);
    if (spec->type == ParameterType::Enum || spec->type == ParameterType::Bool) {
        auto *combo = new QComboBox(parent);
        combo->setObjectName(QStringLiteral("configValueCombo"));
        if (spec->type == ParameterType::Bool) {
            combo->addItems({QStringLiteral("false"), QStringLiteral("true")});
        } else {
            for (const std::string &name : spec->enumValues)
                combo->addItem(QString::fromStdString(name));
        }
        return combo;
    }
    auto *edit = new QLineEdit(parent);
    edit->setObjectName(QStringLiteral("configValueEdit"));
    if (!spec->displayUnit.empty())
        edit->setPlaceholderText(QString::fromStdString(spec->displayUnit));
    return edit;
}

void ConfigValueDelegate::setEditorData(QWidget *editor, const QModelIndex &index) const
{
    const QString text = index.data(Qt::EditRole).toString();
    if (auto *combo = qobject_cast<QComboBox *>(editor))
        combo->setCurrentIndex(combo->findText(text));
    else if (auto *edit = qobject_cast<QLineEdit *>(editor))
        edit->setText(text);
    else
        QStyledItemDelegate::setEditorData(editor, index);
}

void ConfigValueDelegate::setModelData(QWidget *editor, QAbstractItemModel *model, const QModelIndex &index) const
{
    if (auto *combo = qobject_cast<QComboBox *>(editor))
        model->setData(index, combo->currentText(), Qt::EditRole);
    else if (auto *edit = qobject_cast<QLineEdit *>(editor))
        model->setData(index, edit->text(), Qt::EditRole);
    else
        QStyledItemDelegate::setModelData(editor, model, index);
}

} // namespace reloki
