#pragma once

#include "CameraState.h"
#include "CoverageCell.h"
#include "NeighbourMarker.h"

#include <QList>
#include <QMetaObject>
#include <QOpenGLWidget>
#include <QString>

#include <memory>
#include <optional>
#include <vector>

class QAction;

namespace reloki {

class ArrayGeometry;

/// The camera presets of the View menu.
enum class ViewPreset {
    Top,   ///< looking down the z axis, x (forward) pointing up the screen
    Front, ///< from in front of the board (+x) looking back at it, z up
    Side,  ///< from the board's right (-y), x (forward) pointing right, z up
};

/// The 3D view of the receiving board's frame (x forward, y left, z up):
/// labelled axes, a ground grid in the z = 0 plane, range rings every metre
/// and the board's antenna array. VTK renders into this QOpenGLWidget
/// through a vtkGenericOpenGLRenderWindow; this header stays VTK-free.
///
/// The array is millimetres across, so it is drawn enlarged about the
/// board origin by arrayDisplayScale() (a caption in the view says so);
/// everything else is drawn at true scale.
///
/// Neighbours (setNeighbours) are drawn at true scale as labelled markers
/// with fading trails; hovering one shows its numbers beside the cursor and
/// clicking one emits neighbourClicked().
///
/// Mouse: left drag orbits, middle drag (or shift + left) pans, right drag
/// or the wheel zooms; a left click without a drag selects, and a right
/// click without a drag (or the menu key) opens the context menu.
class SceneView : public QOpenGLWidget {
    Q_OBJECT
public:
    /// Call before constructing QApplication: VTK needs a 3.2 core-profile
    /// default surface format, and shared contexts keep a re-parented view
    /// (e.g. an undocked one) working.
    static void prepareApplication();

    /// Whether this platform can host the view: not Qt's offscreen platform
    /// (its QOpenGLWidget support crashes in Qt 6.4) and an OpenGL 3.2
    /// core context can be created. When not, `reason` says why.
    static bool isSupported(QString *reason = nullptr);

    explicit SceneView(QWidget *parent = nullptr);
    ~SceneView() override;

    /// Draws this array (antennas, the six pair baselines, ambiguous
    /// pairs dashed) in place of the previous one.
    void setArray(const ArrayGeometry &array);
    /// The enlargement the current array is drawn with (1 before setArray).
    double arrayDisplayScale() const;

    /// Replaces the drawn neighbours (the frame board's, in its frame).
    void setNeighbours(const std::vector<NeighbourMarker> &markers);
    /// A covariance map on a translucent sphere of `radiusM` around the
    /// board, with a caption saying what it shows; no cells hide it.
    void setCoverage(const std::vector<CoverageCell> &cells, double radiusM, const QString &caption);
    /// The cells the sphere draws now (0: hidden).
    std::size_t coverageCellCount() const;
    /// A title in the top left corner, e.g. which board's frame this is.
    void setCaption(const QString &text);
    /// Where neighbour (slot, id) is drawn, in widget coordinates; nullopt
    /// when it is not drawn or behind the camera.
    std::optional<QPointF> neighbourPosition(int slot, int neighbourId) const;
    /// Whether neighbour (slot, id) is drawn highlighted as the selection.
    bool isNeighbourHighlighted(int slot, int neighbourId) const;
    /// The hover text shown now, empty when no neighbour is under the cursor.
    QString hoverText() const;
    /// The samples per pixel the view draws with: 4, or none on a software
    /// rasteriser, where each sample costs CPU time.
    int multiSamples() const;

    /// Back to the default perspective view of the whole ring set.
    void resetView();
    void setViewPreset(ViewPreset preset);

    CameraState cameraState() const;
    /// Ignored (returns false) for an invalid state.
    bool setCameraState(const CameraState &state);

    /// What the context menu offers (the window's: save as PNG, the camera
    /// presets); the view does not own them.
    void setContextActions(const QList<QAction *> &actions) { m_contextActions = actions; }
    const QList<QAction *> &contextActions() const { return m_contextActions; }

    /// The colours of the background gradient, bottom and top.
    static QColor backgroundBottomColor();
    static QColor backgroundTopColor();

signals:
    /// The user clicked (pressed and released without dragging) a neighbour.
    void neighbourClicked(int slot, int neighbourId);

protected:
    void initializeGL() override;
    void resizeGL(int w, int h) override;
    void paintGL() override;

    void mousePressEvent(QMouseEvent *event) override;
    void mouseReleaseEvent(QMouseEvent *event) override;
    void mouseMoveEvent(QMouseEvent *event) override;
    void wheelEvent(QWheelEvent *event) override;
    void enterEvent(QEnterEvent *event) override;
    void leaveEvent(QEvent *event) override;
    void contextMenuEvent(QContextMenuEvent *event) override;

private:
    struct Private;

    void releaseGraphics();
    void syncSize();
    void updateHover();
    QPoint toDevicePixels(const QPointF &position) const;
    void showContextMenu(const QPoint &globalPosition);

    std::unique_ptr<Private> m_d;
    QList<QAction *> m_contextActions;
    QMetaObject::Connection m_contextConnection;
};

} // namespace reloki
