#pragma once

#include <QByteArray>
#include <QCoreApplication>
#include <QString>
#include <QVariantMap>

#include <functional>
#include <vector>

class QMainWindow;
class QRect;
class QSize;
class QSettings;
class QWidget;

namespace reloki {

/// How a main window's layout goes to and comes from QSettings (the
/// remembered session, or a layout file): the layout format, the window's
/// geometry and dock state, and every view's settings under "views/<key>".
/// The window adds entries of its own between the window and the views.
class WindowLayout {
    Q_DECLARE_TR_FUNCTIONS(WindowLayout)
public:
    /// A view whose settings are part of the layout.
    struct View {
        QString key;
        std::function<QVariantMap()> save;
        std::function<void(const QVariantMap &)> restore;
    };

    /// `format` is the layout's as a whole, `stateVersion` the dock state's
    /// (QMainWindow::saveState).
    WindowLayout(QMainWindow &window, int format, int stateVersion);

    void addView(View view);

    /// "layout/format", "window/geometry" and "window/state".
    void saveWindow(QSettings &settings) const;
    /// Every view's "views/<key>".
    void saveViews(QSettings &settings) const;

    /// Whether `settings` could be read and hold a layout of this format.
    bool checkFormat(const QSettings &settings, QString *error) const;
    /// Why `key` is not a switch as a layout writes one (true or false, 1
    /// or 0): anything else is a mistake, not "on". Empty when it is one or
    /// is absent.
    static QString switchProblem(const QSettings &settings, const QString &key);
    /// The dock state, then the geometry (kept within the screen); on
    /// failure the window is as it was.
    bool restoreWindow(const QSettings &settings, QString *error);
    /// Views check their own settings and keep their defaults for what
    /// they do not understand.
    void restoreViews(const QSettings &settings) const;

    /// Writes what `save` puts in a QSettings to `path` as INI text, the
    /// file whole or not at all (never over a device).
    static bool saveFile(const QString &path, const std::function<void(QSettings &)> &save, QString *error);
    /// Reads the INI layout at `path` (a bounded size) and hands it to
    /// `restore`, whose reason a failure names.
    static bool loadFile(const QString &path, const std::function<bool(const QSettings &, QString *)> &restore,
                         QString *error);

    /// restoreGeometry, with a window larger than the available screen
    /// geometry (or beyond it) clamped to it, frame included; false for a
    /// blob Qt refuses.
    static bool restoreGeometryWithinScreen(QWidget &window, const QByteArray &geometry);
    /// Gives the window the client rectangle `asked`, made smaller and moved
    /// as needed for the window and its frame to fit the screen's available
    /// geometry (a taskbar and panels left free).
    static void setGeometryWithinScreen(QWidget &window, const QRect &asked);
    /// A client rectangle of `size` centred on the window's screen.
    static QRect centredOnScreen(const QWidget &window, const QSize &size);
    /// `contents` in a scroll area for a dock: on a small screen the dock
    /// keeps a small minimum and its contents scroll instead of forcing the
    /// window beyond the screen.
    static QWidget *scrollable(QWidget *contents);

private:
    QMainWindow &m_window;
    int m_format;
    int m_stateVersion;
    std::vector<View> m_views;
};

} // namespace reloki
