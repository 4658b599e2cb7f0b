#pragma once

#include <QCoreApplication>
#include <QDateTime>
#include <QImage>
#include <QString>

#include <functional>

class QObject;
class QWidget;

namespace reloki {

/// PNG export of a view, one way for every chart and the 3D view. The
/// picture is taken on the GUI thread (widgets can only be drawn there);
/// encoding and writing run on a pool thread and the outcome comes back to
/// the GUI thread. The save functions need no dialog, so tests call them.
class ViewExport {
    Q_DECLARE_TR_FUNCTIONS(ViewExport)
public:
    /// Writes `image` to `path` as a PNG through saveWholeFile, so a failed
    /// write leaves what was there. Empty on success, else what went wrong,
    /// naming the file. Touches no widget: callable from any thread.
    static QString savePng(const QImage &image, const QString &path);
    /// savePng of what `view` shows now (QWidget::grab).
    static QString saveViewPng(QWidget *view, const QString &path);
    /// savePng on a pool thread; `done` gets the outcome on `context`'s
    /// thread, unless `context` is gone by then.
    static void savePngInBackground(const QImage &image, const QString &path, QObject *context,
                                    std::function<void(const QString &error)> done);
    /// "<name>-yyyyMMdd-HHmmss.png": a picture of `name` taken at `when`.
    static QString suggestedFileName(const QString &name, const QDateTime &when);
    /// The dialog around savePngInBackground: asks where to save `image`
    /// (a picture of `name`), starting in the folder used last; then says
    /// where it went in the window's status bar, or why not in a warning.
    static void promptSavePng(QWidget *parent, const QString &name, const QImage &image);
};

} // namespace reloki
