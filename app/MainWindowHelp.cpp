// The station window's Help menu: the project's documentation read in the
// window (the Markdown of docs/, from the installation or the checkout, so
// no network is needed) and the list of every keyboard shortcut, taken from
// the window's own actions so it cannot drift from them.

#include "MainWindow.h"

#include <QAction>
#include <QCoreApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileInfo>
#include <QHeaderView>
#include <QMenu>
#include <QMessageBox>
#include <QTableWidget>
#include <QTextBrowser>
#include <QVBoxLayout>

#include <map>

namespace reloki {

namespace {

const QString kFirstPage = QStringLiteral("station.md");

/// docs/ as installed beside the program, else the checkout it was built from.
QString documentationFolder()
{
    const QStringList candidates{
        QDir(QCoreApplication::applicationDirPath())
            .absoluteFilePath(QStringLiteral("../") + QStringLiteral(RELOKI_INSTALLED_DOCS)),
        QStringLiteral(RELOKI_SOURCE_DOCS),
    };
    for (const QString &folder : candidates)
        if (QFileInfo::exists(QDir(folder).filePath(kFirstPage)))
            return QDir(folder).canonicalPath();
    return {};
}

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

void MainWindow::createHelpActions(QMenu *helpMenu)
{
    QAction *documentation = helpMenu->addAction(tr("&Documentation"), this, &MainWindow::showDocumentation);
    documentation->setObjectName(QStringLiteral("documentationAction"));
    documentation->setShortcut(QKeySequence::HelpContents);
    documentation->setStatusTip(tr("Read the station's documentation (docs/station.md and the pages it links)"));
    QAction *shortcuts = helpMenu->addAction(tr("&Keyboard shortcuts"), this, &MainWindow::showShortcuts);
    shortcuts->setObjectName(QStringLiteral("shortcutsAction"));
    shortcuts->setStatusTip(tr("List every keyboard shortcut of the window"));
    helpMenu->addSeparator();
}

void MainWindow::showDocumentation()
{
    const QString folder = documentationFolder();
    if (folder.isEmpty()) {
        QMessageBox::information(this, tr("Documentation"),
                                 tr("The documentation is not installed with this program: read docs/station.md "
                                    "in the ReLoki Station sources."));
        return;
    }
    QDialog *dialog = helpDialog(this, tr("ReLoki Station documentation"), QStringLiteral("documentationDialog"));
    auto *browser = new QTextBrowser(dialog);
    browser->setObjectName(QStringLiteral("documentationBrowser"));
    browser->setOpenExternalLinks(true);
    // Links between the pages and their pictures are relative to docs/.
    browser->setSearchPaths({folder});
    browser->setSource(QUrl::fromLocalFile(QDir(folder).filePath(kFirstPage)), QTextDocument::MarkdownResource);
    static_cast<QVBoxLayout *>(dialog->layout())->insertWidget(0, browser, 1);
    dialog->resize(QSize(900, 700).boundedTo(size()));
    dialog->show();
}

void MainWindow::showShortcuts()
{
    // Every action of the window with a shortcut, menus and bars alike.
    std::map<QString, QString> rows;
    for (const QAction *action : findChildren<QAction *>()) {
        if (action->shortcut().isEmpty())
            continue;
        QString name = action->text();
        name.remove(QLatin1Char('&'));
        rows[action->shortcut().toString(QKeySequence::NativeText)] = name;
    }
    QDialog *dialog = helpDialog(this, tr("Keyboard shortcuts"), QStringLiteral("shortcutsDialog"));
    auto *table = new QTableWidget(int(rows.size()), 2, dialog);
    table->setObjectName(QStringLiteral("shortcutsTable"));
    table->setHorizontalHeaderLabels({tr("Shortcut"), tr("Action")});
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
