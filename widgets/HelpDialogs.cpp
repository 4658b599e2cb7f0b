#include "HelpDialogs.h"

#include <QAction>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QHeaderView>
#include <QTableWidget>
#include <QTextBrowser>
#include <QUrl>
#include <QVBoxLayout>

#include <map>

namespace reloki {

namespace {

/// A dialog of `parent`'s with a Close button; its content goes above it.
QDialog *helpDialog(QWidget *parent, const QString &title, const QString &objectName)
{
    auto *dialog = new QDialog(parent);
    dialog->setObjectName(objectName);
    dialog->setWindowTitle(title);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    auto *layout = new QVBoxLayout(dialog);
    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
    QObject::connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::reject);
    layout->addWidget(buttons);
    return dialog;
}

} // namespace

void showDocumentationDialog(QWidget *parent, const QString &folder, const QString &firstPage)
{
    QDialog *dialog =
        helpDialog(parent, QDialog::tr("ReLoki Station documentation"), QStringLiteral("documentationDialog"));
    auto *browser = new QTextBrowser(dialog);
    browser->setObjectName(QStringLiteral("documentationBrowser"));
    browser->setOpenExternalLinks(true);
    // Links between the pages and their pictures are relative to docs/.
    browser->setSearchPaths({folder});
    browser->setSource(QUrl::fromLocalFile(QDir(folder).filePath(firstPage)), QTextDocument::MarkdownResource);
    static_cast<QVBoxLayout *>(dialog->layout())->insertWidget(0, browser, 1);
    dialog->resize(QSize(900, 700).boundedTo(parent->size()));
    dialog->show();
}

void showShortcutsDialog(QWidget *window)
{
    std::map<QString, QString> rows;
    for (const QAction *action : window->findChildren<QAction *>()) {
        if (action->shortcut().isEmpty())
            continue;
        QString name = action->text();
        name.remove(QLatin1Char('&'));
        rows[action->shortcut().toString(QKeySequence::NativeText)] = name;
    }
    QDialog *dialog = helpDialog(window, QDialog::tr("Keyboard shortcuts"), QStringLiteral("shortcutsDialog"));
    auto *table = new QTableWidget(int(rows.size()), 2, dialog);
    table->setObjectName(QStringLiteral("shortcutsTable"));
    table->setHorizontalHeaderLabels({QDialog::tr("Shortcut"), QDialog::tr("Action")});
    table->verticalHeader()->hide();
    table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    int row = 0;
    for (const auto &[keys, name] : rows) {
        table->setItem(row, 0, new QTableWidgetItem(keys));
        table->setItem(row, 1, new QTableWidgetItem(name));
        ++row;
    }
    table->resizeColumnsToContents();
    table->horizontalHeader()->setStretchLastSection(true);
    static_cast<QVBoxLayout *>(dialog->layout())->insertWidget(0, table, 1);
    dialog->resize(480, 520);
    dialog->show();
}

} // namespace reloki
