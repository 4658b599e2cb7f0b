#pragma once

#include "StationOptions.h"

#include <QByteArray>
#include <QMainWindow>

class QAction;
class QDockWidget;
class QLabel;
class QSettings;

namespace reloki {

class ArrayGeometry;
class ArrayPairsTable;
class SceneView;

/// What the central 3D area is built from.
enum class SceneBackend {
    OpenGl,      ///< the VTK SceneView
    Placeholder, ///< a plain widget, for platforms without usable OpenGL
                 ///< (Qt's offscreen platform crashes on QOpenGLWidget)
};

/// The station window: the 3D view in the middle, panels in docks, and the
/// File and View menus. Layouts (geometry, dock state, camera) go to and
/// come from QSettings, either the remembered session or a layout file.
class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    /// Version of the saveState() blob; bump when docks change incompatibly.
    static constexpr int kStateVersion = 1;
    /// Version of the layout format as a whole.
    static constexpr int kLayoutFormat = 1;

    /// `placeholderReason` is shown in the 3D area with the Placeholder
    /// backend and ignored otherwise.
    MainWindow(const StationOptions &options, SceneBackend backend, const QString &placeholderReason = {},
               QWidget *parent = nullptr);
    ~MainWindow() override;

    /// Shows `array` in the 3D view and the pairs panel; `source` says where
    /// it comes from (e.g. "simulated boards").
    void setBoardArray(const ArrayGeometry &array, const QString &source);

    /// Writes window geometry, dock state and camera under "layout/",
    /// "window/" and "scene/" keys.
    void saveLayout(QSettings &settings) const;
    /// Applies a layout written by saveLayout(). On failure leaves the
    /// window as it was and says why in `error`.
    bool restoreLayout(const QSettings &settings, QString *error = nullptr);
    bool saveLayoutFile(const QString &path, QString *error = nullptr) const;
    bool loadLayoutFile(const QString &path, QString *error = nullptr);

    /// The 3D view, or nullptr with the Placeholder backend.
    SceneView *sceneView() const { return m_sceneView; }
    ArrayPairsTable *pairsTable() const { return m_pairsTable; }
    QDockWidget *pairsDock() const { return m_pairsDock; }
    QString connectionStatusText() const;

    /// The whole window as shown, GL content included (QWidget::grab alone
    /// may miss what OpenGL drew).
    QImage grabWindowImage();
    /// Only the 3D view's framebuffer; a null image with the placeholder.
    QImage grabSceneImage();

private:
    void createMenus();
    void promptSaveLayout();
    void promptLoadLayout();
    void showAbout();

    StationOptions m_options;
    SceneView *m_sceneView = nullptr;
    ArrayPairsTable *m_pairsTable = nullptr;
    QDockWidget *m_pairsDock = nullptr;
    QLabel *m_connectionStatus = nullptr;
    // A camera read from a layout while there is no 3D view, kept so that
    // saving the layout again does not lose it.
    QByteArray m_keptCamera;
};

} // namespace reloki
