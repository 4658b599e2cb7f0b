// The station window's Help menu: the project's documentation read in the
// window (the Markdown of docs/, from the installation or the checkout, so
// no network is needed) and the list of every keyboard shortcut, taken from
// the window's own actions so it cannot drift from them.

#include "MainWindow.h"

#include "HelpDialogs.h"

#include <QAction>
#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>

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
    showDocumentationDialog(this, folder, kFirstPage);
}

void MainWindow::showShortcuts() { showShortcutsDialog(this); }

} // namespace reloki
