#include "ViewExport.h"

#include "Background.h"
#include "SaveWholeFile.h"

#include <QBuffer>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QImageWriter>
#include <QMainWindow>
#include <QMessageBox>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QWidget>

namespace reloki {

namespace {

const QString kFolderKey = QStringLiteral("viewExport/folder");
constexpr int kStatusMs = 5000;

} // namespace

QString ViewExport::savePng(const QImage &image, const QString &path)
{
    if (image.isNull())
        return tr("Cannot save %1: there is no picture (the view has not been drawn)").arg(path);
    if (path.isEmpty())
        return tr("Cannot save the picture: no file name given");
    QBuffer encoded;
    encoded.open(QIODevice::WriteOnly);
    QImageWriter writer(&encoded, "png");
    if (!writer.write(image))
        return tr("Cannot save %1: %2").arg(path, writer.errorString());
    if (const QString error = saveWholeFile(path, encoded.data()); !error.isEmpty())
        return tr("Cannot save %1: %2").arg(path, error);
    return {};
}

QString ViewExport::saveViewPng(QWidget *view, const QString &path)
{
    if (!view)
        return tr("Cannot save %1: there is no view").arg(path);
    return savePng(view->grab().toImage(), path);
}

void ViewExport::savePngInBackground(const QImage &image, const QString &path, QObject *context,
                                     std::function<void(const QString &error)> done)
{
    runInBackground(
        context, [image, path] { return savePng(image, path); },
        [done = std::move(done)](const QString &error) {
            if (done)
                done(error);
        });
}

QString ViewExport::suggestedFileName(const QString &name, const QDateTime &when)
{
    return QStringLiteral("%1-%2.png").arg(name, when.toString(QStringLiteral("yyyyMMdd-HHmmss")));
}

void ViewExport::promptSavePng(QWidget *parent, const QString &name, const QImage &image)
{
    QSettings settings;
    QString folder = settings.value(kFolderKey).toString();
    if (folder.isEmpty() || !QFileInfo(folder).isDir())
        folder = QStandardPaths::writableLocation(QStandardPaths::PicturesLocation);
    const QString suggested = QDir(folder).filePath(suggestedFileName(name, QDateTime::currentDateTime()));
    QString path = QFileDialog::getSaveFileName(parent, tr("Save as PNG"), suggested, tr("PNG images (*.png)"));
    if (path.isEmpty())
        return;
    if (QFileInfo(path).suffix().isEmpty())
        path += QStringLiteral(".png");
    settings.setValue(kFolderKey, QFileInfo(path).absolutePath());
    savePngInBackground(image, path, parent, [parent, path](const QString &error) {
        if (!error.isEmpty()) {
            QMessageBox::warning(parent, tr("Save as PNG"), error);
            return;
        }
        if (auto *window = qobject_cast<QMainWindow *>(parent->window()))
            window->statusBar()->showMessage(tr("Saved %1").arg(path), kStatusMs);
    });
}

} // namespace reloki
