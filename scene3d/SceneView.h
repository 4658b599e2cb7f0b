#pragma once

#include "CameraState.h"
#include "CoverageCell.h"
#include "NeighbourMarker.h"
#include "SwarmBoardMarker.h"

#include <QImage>
#include <QList>
#include <QString>
#include <QWidget>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

class QAction;
class QPainter;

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
/// and the board's antenna array. VTK renders through a
/// vtkGenericOpenGLRenderWindow into a framebuffer object of the view's own
/// offscreen context, and the view paints the frame read back from it as
/// an image; this header stays VTK-free.
///
/// Why not a QOpenGLWidget: one of those in a window makes every repaint
/// of any widget in it compose the whole window through OpenGL. On a
/// software rasteriser (Mesa's llvmpipe, the only OpenGL of a machine with
/// no GPU driver) that cost 25-35 ms a repaint at 1600x1000 and most of a
/// busy window's frame (docs/performance.md). Read back, the rest of the
/// window stays a plain raster window, and only this view pays for GL.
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
class SceneView : public QWidget {
    Q_OBJECT
public:
    /// Call before constructing QApplication: VTK needs a 3.2 core-profile
    /// default surface format.
    static void prepareApplication();

    /// Whether this platform can host the view: not Qt's offscreen or
    /// minimal platform, and an OpenGL 3.2 core context can be created.
    /// When not, `reason` says why.
    static bool isSupported(QString *reason = nullptr);

    explicit SceneView(QWidget *parent = nullptr);
    ~SceneView() override;

    /// Draws this array (antennas, the six pair baselines, ambiguous
    /// pairs dashed) in place of the previous one.
    void setArray(const ArrayGeometry &array);
    /// The enlargement the current array is drawn with (1 before setArray).
    double arrayDisplayScale() const;
    /// Moves the camera along its line of sight so the drawn array fills
    /// the view with a margin (a preview of the array alone).
    void fitArray();
    /// Fits every array set, and again when the view is resized.
    void setFitsArray(bool fits);

    /// Replaces the drawn neighbours (the frame board's, in its frame).
    void setNeighbours(const std::vector<NeighbourMarker> &markers);
    /// The swarm frame: every board drawn as its array at its pose, with its
    /// label, uncertainty and trail; the frame board's own array (and its
    /// caption) is hidden while any board is given. Empty: back to the one
    /// board's frame.
    void setSwarmBoards(const std::vector<SwarmBoardMarker> &boards);
    const std::vector<SwarmBoardMarker> &swarmBoards() const;
    /// Where board `boardId` of the swarm is drawn, in widget coordinates;
    /// nullopt when it is not drawn or behind the camera.
    std::optional<QPointF> swarmBoardPosition(std::uint16_t boardId) const;
    /// The map: an orthographic camera looking down z, x up the screen,
    /// framing the rings and every swarm board; off: the default view.
    void setTopDownMap(bool on);
    bool isTopDownMap() const;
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
    /// Where the captions shown (the frame convention, setCaption's, the
    /// array's, the coverage's) are drawn, in widget coordinates.
    std::vector<QRect> captionRects() const;
    /// Where the ids of the neighbours (and of the swarm's boards) are
    /// painted, in widget coordinates: beside their markers, moved off any
    /// caption they would cover.
    std::vector<QRectF> labelRects() const;
    /// Whether neighbour (slot, id) is drawn highlighted as the selection.
    bool isNeighbourHighlighted(int slot, int neighbourId) const;
    /// The hover text shown now, empty when no neighbour is under the cursor.
    QString hoverText() const;
    /// The samples per pixel the view draws with: 4, or none on a software
    /// rasteriser, where each sample costs CPU time.
    int multiSamples() const;
    /// What the view did, for tests and benchmarks to count.
    struct DrawStats {
        std::uint64_t renders = 0;          ///< frames VTK rendered
        std::size_t trailPointsDrawn = 0;   ///< after decimation to the pixels
        std::size_t trailPointCapacity = 0; ///< what the trail arrays hold allocated
        const void *frameBits = nullptr;    ///< the pixels the frames are read back into
    };
    DrawStats drawStats() const;
    /// The OpenGL renderer the view draws with (GL_RENDERER, e.g.
    /// "llvmpipe (LLVM 15.0.6, 256 bits)"); empty before the first frame or
    /// when no context could be made.
    QString rendererName() const;

    /// The frame as shown (rendered now if anything changed since the
    /// last one), in device pixels; a null image when OpenGL failed.
    QImage grabFramebuffer();
    /// Renders a changed scene now instead of at the next paint, which then
    /// only reads the frame back: a software rasteriser draws it on its own
    /// threads while the caller refreshes the rest of the window. Does
    /// nothing when nothing changed or the view is hidden.
    void renderAhead();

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
    void paintEvent(QPaintEvent *event) override;
    void resizeEvent(QResizeEvent *event) override;

    void mousePressEvent(QMouseEvent *event) override;
    void mouseReleaseEvent(QMouseEvent *event) override;
    void mouseMoveEvent(QMouseEvent *event) override;
    void wheelEvent(QWheelEvent *event) override;
    void enterEvent(QEnterEvent *event) override;
    void leaveEvent(QEvent *event) override;
    void contextMenuEvent(QContextMenuEvent *event) override;

private:
    struct Private;

    bool ensureGraphics();
    bool makeCurrent();
    void releaseGraphics();
    /// Asks for a new frame: the next paint renders before it paints.
    void redraw();
    /// The image the view paints made current: a changed scene rendered and
    /// read back, or a frame rendered ahead read back.
    void bringFrameUpToDate();
    /// Renders into the framebuffer object (false when OpenGL failed).
    bool submitFrame();
    /// Reads a frame rendered and not yet read back into the painted image.
    void readBackFrame();
    void syncSize();
    void updateHover();
    QPoint toDevicePixels(const QPointF &position) const;
    /// Where a point of the board frame is drawn, in widget coordinates;
    /// nullopt behind the camera.
    std::optional<QPointF> toWidgetPosition(const Eigen::Vector3d &world) const;
    void showContextMenu(const QPoint &globalPosition);

    std::unique_ptr<Private> m_d;
    QList<QAction *> m_contextActions;
};

} // namespace reloki
