#include "SceneView.h"

#include "Angles.h"
#include "ArrayGeometry.h"
#include "ArrayLayer.h"
#include "CoverageLayer.h"
#include "BoardFrameLayer.h"
#include "CaptionLayout.h"
#include "IdLabels.h"
#include "NeighbourLayer.h"
#include "OffscreenGlTarget.h"
#include "SwarmLayer.h"
#include "VtkInputBridge.h"

#include <QColor>
#include <QContextMenuEvent>
#include <QLoggingCategory>
#include <QMenu>
#include <QMouseEvent>
#include <QPaintEvent>
#include <QFontMetricsF>
#include <QPainter>
#include <QTimer>
#include <QWheelEvent>

#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>

Q_LOGGING_CATEGORY(lcScene3d, "reloki.scene3d")

namespace reloki {

namespace {

// Dark grey, never black: a black 3D area is what a failed GL context looks
// like, and the screenshot check tells the two apart by this.
constexpr double kBackgroundBottom[3]{0.105, 0.110, 0.125};
constexpr double kBackgroundTop[3]{0.300, 0.315, 0.345};

constexpr double kViewAngleDeg = 30.0;
// The top view frames the outermost range ring with a little margin. Seen
// edge-on the ground is a line, so front and side frame a narrower width
// and the array and anything above the ground stay legible.
constexpr double kFramedRadiusM = BoardFrameLayer::kRingCount * BoardFrameLayer::kRingStepM + 0.6;
constexpr double kEdgeOnHalfWidthM = 5.0;

// Picking is a ray cast per marker; a few times a second is plenty for a
// hover and keeps a fast mouse from costing a pick per event.
constexpr int kHoverPickIntervalMs = 60;
constexpr int kCaptionFontPx = 15;
constexpr int kHoverFontPx = 13;
// Smooth lines and sphere edges on a GPU; none on a software rasteriser.
constexpr int kMultiSamples = 4;

QColor toColor(const double (&rgb)[3]) { return QColor::fromRgbF(float(rgb[0]), float(rgb[1]), float(rgb[2])); }

} // namespace

struct SceneView::Private {
    explicit Private(SceneView *owner);

    // VTK asks through these events for the view's context.
    void onMakeCurrent(vtkObject *, unsigned long, void *);
    void onIsCurrent(vtkObject *, unsigned long, void *callData);

    void applyCamera(const CameraState &state);
    double aspect() const;
    /// The ids painted over the frame, where they go.
    std::vector<IdLabel> placedIds() const;

    SceneView *view;
    // Declared first so they go last, after every VTK object that may
    // still hold GL resources.
    OffscreenGlTarget gl;
    QImage frameImage;
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    vtkNew<vtkRenderer> renderer;
    VtkInputBridge input;
    BoardFrameLayer frame;
    ArrayLayer array;
    CoverageLayer coverage;
    NeighbourLayer neighbours;
    SwarmLayer swarm;
    bool topDown = false;
    vtkNew<vtkTextActor> caption;
    vtkNew<vtkTextActor> hover;
    CaptionLayout captions;
    bool fitsArray = false;
    std::optional<NeighbourLayer::Key> hovered;
    QPointF hoverPosition;
    QTimer hoverTimer;
    bool glReady = false;
    // Set when no context could be made: the view paints its background.
    bool glFailed = false;
    bool frameDirty = true;
    /// captionRects() as of the last change of the captions: the ids keep
    /// off them.
    std::vector<QRect> captionBoxes;
    /// Rendered (renderAhead) and not yet read back into frameImage.
    bool frameSubmitted = false;
    std::uint64_t renders = 0;
    double pixelScale = 0.0;
};

SceneView::Private::Private(SceneView *owner) : view(owner)
{
    renderer->GradientBackgroundOn();
    renderer->SetBackground(kBackgroundBottom[0], kBackgroundBottom[1], kBackgroundBottom[2]);
    renderer->SetBackground2(kBackgroundTop[0], kBackgroundTop[1], kBackgroundTop[2]);
    // Opaque, or the frame read back (and grabFramebuffer) is see-through.
    renderer->SetBackgroundAlpha(1.0);
    frame.addTo(renderer);
    array.addTo(renderer);
    coverage.addTo(renderer);
    neighbours.addTo(renderer);
    swarm.addTo(renderer);

    caption->SetTextScaleModeToNone();
    caption->GetTextProperty()->SetColor(0.93, 0.94, 0.96);
    caption->GetTextProperty()->BoldOn();
    caption->GetTextProperty()->SetFontSize(kCaptionFontPx);
    caption->SetVisibility(false);
    caption->PickableOff();
    renderer->AddActor2D(caption);
    // Top right, beside or below the frame convention; the array's caption
    // bottom left with the coverage's above it.
    captions.add(frame.caption(), CaptionLayout::Corner::TopLeft);
    captions.add(caption, CaptionLayout::Corner::TopRight);
    captions.add(array.caption(), CaptionLayout::Corner::BottomLeft);
    captions.add(coverage.caption(), CaptionLayout::Corner::BottomLeft);

    hover->SetTextScaleModeToNone();
    hover->GetPositionCoordinate()->SetCoordinateSystemToDisplay();
    vtkTextProperty *hoverText = hover->GetTextProperty();
    hoverText->SetColor(0.97, 0.97, 0.98);
    hoverText->SetFontSize(kHoverFontPx);
    hoverText->SetBackgroundColor(0.05, 0.06, 0.08);
    hoverText->SetBackgroundOpacity(0.82);
    hoverText->SetVerticalJustificationToBottom();
    hover->SetVisibility(false);
    hover->PickableOff();
    renderer->AddActor2D(hover);

    hoverTimer.setSingleShot(true);
    hoverTimer.setInterval(kHoverPickIntervalMs);

    // The view owns the context and the framebuffer object; VTK renders
    // into its own buffers and blits into whatever framebuffer is bound
    // when it finishes a frame, which in submitFrame is the view's.
    window->SetOwnContext(false);
    window->SetFrameBlitModeToBlitToCurrent();
    window->SetReadyForRendering(false);
    window->SetMultiSamples(kMultiSamples);
    window->AddRenderer(renderer);
    window->AddObserver(vtkCommand::WindowMakeCurrentEvent, this, &Private::onMakeCurrent);
    window->AddObserver(vtkCommand::WindowIsCurrentEvent, this, &Private::onIsCurrent);

    input.attach(window, [this] { view->redraw(); });
}

void SceneView::Private::onMakeCurrent(vtkObject *, unsigned long, void *) { view->makeCurrent(); }

void SceneView::Private::onIsCurrent(vtkObject *, unsigned long, void *callData)
{
    *static_cast<bool *>(callData) = gl.isCurrent();
}

void SceneView::Private::applyCamera(const CameraState &state)
{
    vtkCamera *camera = renderer->GetActiveCamera();
    // A camera state is a perspective one: it ends the top-down map.
    camera->ParallelProjectionOff();
    topDown = false;
    camera->SetPosition(state.position.data());
    camera->SetFocalPoint(state.focalPoint.data());
    camera->SetViewUp(state.viewUp.data());
    camera->SetViewAngle(state.viewAngleDeg);
    camera->OrthogonalizeViewUp();
    renderer->ResetCameraClippingRange();
}

double SceneView::Private::aspect() const
{
    const int w = view->width();
    const int h = view->height();
    return w > 0 && h > 0 ? double(w) / double(h) : 1.5;
}

void SceneView::prepareApplication() { OffscreenGlTarget::prepareApplication(); }

bool SceneView::isSupported(QString *reason) { return OffscreenGlTarget::isSupported(reason); }

SceneView::SceneView(QWidget *parent) : QWidget(parent), m_d(std::make_unique<Private>(this))
{
    setMinimumSize(240, 180);
    // Every pixel is the frame's: nothing to clear underneath.
    setAttribute(Qt::WA_OpaquePaintEvent);
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    connect(&m_d->hoverTimer, &QTimer::timeout, this, &SceneView::updateHover);
    resetView();
}

SceneView::~SceneView()
{
    // VTK's GL resources go while the context is current; the context and
    // its surface go last (Private declares them first).
    releaseGraphics();
    m_d->window->RemoveAllObservers();
    m_d->input.removeObservers();
    m_d.reset();
}

void SceneView::setArray(const ArrayGeometry &array)
{
    m_d->array.setArray(array);
    if (m_d->fitsArray)
        fitArray();
    m_d->renderer->ResetCameraClippingRange();
    redraw();
}

void SceneView::fitArray()
{
    const double radius = m_d->array.drawnRadius();
    if (!(radius > 0.0))
        return;
    CameraState state = cameraState();
    const Eigen::Vector3d centre(m_d->array.drawnCentre().data());
    Eigen::Vector3d back = Eigen::Vector3d(state.position.data()) - Eigen::Vector3d(state.focalPoint.data());
    back = back.norm() > 0.0 ? back.normalized() : Eigen::Vector3d(0.6, -0.5, 0.6).normalized();
    const double halfVertical = degToRad(state.viewAngleDeg / 2.0);
    const double halfHorizontal = std::atan(std::tan(halfVertical) * m_d->aspect());
    const double distance = radius / std::sin(std::min(halfVertical, halfHorizontal));
    const Eigen::Vector3d position = centre + back * distance;
    state.focalPoint = {centre.x(), centre.y(), centre.z()};
    state.position = {position.x(), position.y(), position.z()};
    setCameraState(state);
}

void SceneView::setFitsArray(bool fits)
{
    m_d->fitsArray = fits;
    if (fits)
        fitArray();
}

void SceneView::setCoverage(const std::vector<CoverageCell> &cells, double radiusM, const QString &caption)
{
    m_d->coverage.setCells(cells, radiusM, caption.toStdString());
    m_d->renderer->ResetCameraClippingRange();
    redraw();
}

std::size_t SceneView::coverageCellCount() const { return m_d->coverage.cellCount(); }

void SceneView::setNeighbours(const std::vector<NeighbourMarker> &markers)
{
    bool changed = m_d->neighbours.setMarkers(markers);
    if (m_d->hovered && !m_d->neighbours.marker(*m_d->hovered))
        m_d->hovered.reset();
    // The numbers under the cursor follow the data, not only the mouse.
    const std::string hover =
        m_d->hovered ? NeighbourLayer::hoverText(*m_d->neighbours.marker(*m_d->hovered)) : std::string();
    const char *shown = m_d->hover->GetInput();
    if (bool(m_d->hover->GetVisibility()) != m_d->hovered.has_value() ||
        (m_d->hovered && hover != (shown ? shown : ""))) {
        m_d->hover->SetInput(hover.c_str());
        m_d->hover->SetVisibility(m_d->hovered.has_value());
        changed = true;
    }
    // An unchanged scene is not rendered again: the last frame is painted.
    if (changed)
        redraw();
}

void SceneView::setSwarmBoards(const std::vector<SwarmBoardMarker> &boards)
{
    if (!m_d->swarm.setBoards(boards))
        return;
    // Every board, the reference one included, is drawn by the swarm layer.
    m_d->array.setShown(boards.empty());
    redraw();
}

const std::vector<SwarmBoardMarker> &SceneView::swarmBoards() const { return m_d->swarm.boards(); }

std::optional<QPointF> SceneView::swarmBoardPosition(std::uint16_t boardId) const
{
    for (const SwarmBoardMarker &board : m_d->swarm.boards())
        if (board.boardId == boardId)
            return toWidgetPosition(board.position);
    return std::nullopt;
}

void SceneView::setTopDownMap(bool on)
{
    m_d->topDown = on;
    vtkCamera *camera = m_d->renderer->GetActiveCamera();
    if (!on) {
        camera->ParallelProjectionOff();
        resetView();
        return;
    }
    // Framed on the rings and every board, x (forward) up the screen, y to the left.
    double minX = -kFramedRadiusM, maxX = kFramedRadiusM, minY = -kFramedRadiusM, maxY = kFramedRadiusM;
    for (const SwarmBoardMarker &board : m_d->swarm.boards()) {
        minX = std::min(minX, board.position.x() - 1.0);
        maxX = std::max(maxX, board.position.x() + 1.0);
        minY = std::min(minY, board.position.y() - 1.0);
        maxY = std::max(maxY, board.position.y() + 1.0);
    }
    const double cx = (minX + maxX) / 2.0;
    const double cy = (minY + maxY) / 2.0;
    camera->ParallelProjectionOn();
    camera->SetFocalPoint(cx, cy, 0.0);
    camera->SetPosition(cx, cy, 100.0);
    camera->SetViewUp(1.0, 0.0, 0.0);
    // Half the view's height in metres: the height runs along x, the width along y.
    camera->SetParallelScale(std::max((maxX - minX) / 2.0, (maxY - minY) / 2.0 / m_d->aspect()));
    m_d->renderer->ResetCameraClippingRange();
    redraw();
}

bool SceneView::isTopDownMap() const { return m_d->topDown; }

void SceneView::setCaption(const QString &text)
{
    const std::string caption = text.toStdString();
    const char *shown = m_d->caption->GetInput();
    if (caption == (shown ? shown : "") && bool(m_d->caption->GetVisibility()) == !text.isEmpty())
        return;
    m_d->caption->SetInput(caption.c_str());
    m_d->caption->SetVisibility(!text.isEmpty());
    redraw();
}

std::vector<QRect> SceneView::captionRects() const
{
    std::vector<QRect> rects;
    const double dpr = devicePixelRatioF();
    const double height = m_d->window->GetSize()[1];
    for (vtkTextActor *caption :
         {m_d->frame.caption(), m_d->caption.Get(), m_d->array.caption(), m_d->coverage.caption()}) {
        const char *input = caption->GetInput();
        if (!caption->GetVisibility() || !input || !*input)
            continue;
        // VTK's box is the text's size about its anchor; where the anchor is
        // and how the text hangs from it come from the caption's layout.
        double box[4]; // xmin, xmax, ymin, ymax in device pixels
        caption->GetBoundingBox(m_d->renderer, box);
        const double width = box[1] - box[0];
        const double tall = box[3] - box[2];
        const double *at = caption->GetPosition(); // display pixels from the bottom left
        vtkTextProperty *text = caption->GetTextProperty();
        const double left = text->GetJustification() == VTK_TEXT_RIGHT      ? at[0] - width
                            : text->GetJustification() == VTK_TEXT_CENTERED ? at[0] - width / 2.0
                                                                            : at[0];
        const double bottom = text->GetVerticalJustification() == VTK_TEXT_TOP        ? at[1] - tall
                              : text->GetVerticalJustification() == VTK_TEXT_CENTERED ? at[1] - tall / 2.0
                                                                                      : at[1];
        rects.push_back(QRectF(QPointF(left / dpr, (height - bottom - tall) / dpr), QSizeF(width / dpr, tall / dpr))
                            .toAlignedRect());
    }
    return rects;
}

std::optional<QPointF> SceneView::neighbourPosition(int slot, int neighbourId) const
{
    const NeighbourMarker *marker = m_d->neighbours.marker({slot, static_cast<std::uint16_t>(neighbourId)});
    if (!marker)
        return std::nullopt;
    return toWidgetPosition(marker->position);
}

std::optional<QPointF> SceneView::toWidgetPosition(const Eigen::Vector3d &world) const
{
    vtkRenderer *renderer = m_d->renderer;
    renderer->SetWorldPoint(world.x(), world.y(), world.z(), 1.0);
    renderer->WorldToDisplay();
    double display[3];
    renderer->GetDisplayPoint(display);
    if (display[2] < 0.0 || display[2] > 1.0)
        return std::nullopt;
    const double dpr = devicePixelRatioF();
    return QPointF(display[0] / dpr, height() - display[1] / dpr);
}

bool SceneView::isNeighbourHighlighted(int slot, int neighbourId) const
{
    const NeighbourMarker *marker = m_d->neighbours.marker({slot, static_cast<std::uint16_t>(neighbourId)});
    return marker && marker->selected;
}

QString SceneView::hoverText() const
{
    if (!m_d->hovered || !m_d->neighbours.marker(*m_d->hovered))
        return {};
    return QString::fromStdString(NeighbourLayer::hoverText(*m_d->neighbours.marker(*m_d->hovered)));
}

QPoint SceneView::toDevicePixels(const QPointF &position) const
{
    const double dpr = devicePixelRatioF();
    // VTK counts rows from the bottom.
    return QPoint(static_cast<int>(std::lround(position.x() * dpr)),
                  static_cast<int>(std::lround((height() - position.y()) * dpr)) - 1);
}

void SceneView::updateHover()
{
    syncSize();
    const QPoint at = toDevicePixels(m_d->hoverPosition);
    const std::optional<NeighbourLayer::Key> hit =
        rect().contains(m_d->hoverPosition.toPoint()) ? m_d->neighbours.pick(at.x(), at.y()) : std::nullopt;
    if (hit == m_d->hovered && !hit)
        return;
    m_d->hovered = hit;
    if (hit) {
        m_d->hover->SetInput(NeighbourLayer::hoverText(*m_d->neighbours.marker(*hit)).c_str());
        const double dpr = devicePixelRatioF();
        // Beside the cursor, kept inside the view on the right.
        const double x = std::min(at.x() + 16.0 * dpr, std::max(0.0, width() * dpr - 330.0 * dpr));
        m_d->hover->SetDisplayPosition(static_cast<int>(x), at.y() + static_cast<int>(12 * dpr));
        m_d->hover->SetVisibility(true);
    } else {
        m_d->hover->SetVisibility(false);
    }
    redraw();
}

double SceneView::arrayDisplayScale() const { return m_d->array.displayScale(); }

int SceneView::multiSamples() const { return m_d->window->GetMultiSamples(); }

SceneView::DrawStats SceneView::drawStats() const
{
    DrawStats stats;
    stats.renders = m_d->renders;
    stats.trailPointsDrawn = m_d->neighbours.trailPointsDrawn();
    stats.trailPointCapacity = m_d->neighbours.trailPointCapacity();
    stats.frameBits = m_d->frameImage.constBits();
    return stats;
}

QString SceneView::rendererName() const { return m_d->gl.rendererName(); }

void SceneView::resetView()
{
    // From behind and to the right of the board, looking forward and down,
    // so x runs away from the viewer and the front half of the rings fills
    // most of the view.
    CameraState state;
    state.focalPoint = {1.0, 0.0, 0.0};
    const double distance = 10.0;
    const double elevation = degToRad(28.0);
    const double azimuth = degToRad(-155.0);
    state.position = {state.focalPoint[0] + distance * std::cos(elevation) * std::cos(azimuth),
                      state.focalPoint[1] + distance * std::cos(elevation) * std::sin(azimuth),
                      state.focalPoint[2] + distance * std::sin(elevation)};
    state.viewUp = {0.0, 0.0, 1.0};
    state.viewAngleDeg = kViewAngleDeg;
    setCameraState(state);
}

void SceneView::setViewPreset(ViewPreset preset)
{
    // The top view fits the ring set across the narrower of the two view
    // angles; edge-on (front, side) only the width matters.
    const double halfVertical = degToRad(kViewAngleDeg / 2.0);
    const double halfHorizontal = std::atan(std::tan(halfVertical) * m_d->aspect());
    CameraState state;
    state.viewAngleDeg = kViewAngleDeg;
    state.focalPoint = {0.0, 0.0, 0.0};
    switch (preset) {
    case ViewPreset::Top: {
        const double distance = kFramedRadiusM / std::tan(std::min(halfVertical, halfHorizontal));
        state.position = {0.0, 0.0, distance};
        state.viewUp = {1.0, 0.0, 0.0};
        break;
    }
    case ViewPreset::Front:
        state.position = {kEdgeOnHalfWidthM / std::tan(halfHorizontal), 0.0, 0.0};
        state.viewUp = {0.0, 0.0, 1.0};
        break;
    case ViewPreset::Side:
        state.position = {0.0, -kEdgeOnHalfWidthM / std::tan(halfHorizontal), 0.0};
        state.viewUp = {0.0, 0.0, 1.0};
        break;
    }
    setCameraState(state);
}

CameraState SceneView::cameraState() const
{
    vtkCamera *camera = m_d->renderer->GetActiveCamera();
    CameraState state;
    camera->GetPosition(state.position.data());
    camera->GetFocalPoint(state.focalPoint.data());
    camera->GetViewUp(state.viewUp.data());
    state.viewAngleDeg = camera->GetViewAngle();
    return state;
}

bool SceneView::setCameraState(const CameraState &state)
{
    if (!state.isValid())
        return false;
    m_d->applyCamera(state);
    redraw();
    return true;
}

QColor SceneView::backgroundBottomColor() { return toColor(kBackgroundBottom); }

QColor SceneView::backgroundTopColor() { return toColor(kBackgroundTop); }

bool SceneView::ensureGraphics()
{
    if (m_d->glReady)
        return makeCurrent();
    if (m_d->glFailed)
        return false;
    if (!m_d->gl.create()) {
        qCWarning(lcScene3d) << "the 3D view could not create its OpenGL context; it shows its background only";
        m_d->glFailed = true;
        return false;
    }

    vtkGenericOpenGLRenderWindow *window = m_d->window;
    window->SetOwnContext(false);
    window->SetIsDirect(true);
    window->SetSupportsOpenGL(true);
    window->SetIsCurrent(true);
    window->SetMapped(true);
    // A software rasteriser (Mesa's llvmpipe under Xvfb or on a machine
    // with no GPU driver) pays for every sample in CPU time: 4x samples
    // cost about a third of a busy window's frame there, so it draws
    // without them.
    if (m_d->gl.isSoftwareRenderer())
        window->SetMultiSamples(0);
    syncSize();
    window->OpenGLInitContext();
    window->SetReadyForRendering(true);
    m_d->input.initialize();
    m_d->glReady = true;
    return true;
}

bool SceneView::makeCurrent() { return m_d->gl.makeCurrent(); }

void SceneView::redraw()
{
    m_d->frameDirty = true;
    update();
}

void SceneView::resizeEvent(QResizeEvent *event)
{
    // Picking and neighbourPosition() work in the new size at once.
    syncSize();
    if (m_d->fitsArray)
        fitArray();
    m_d->frameDirty = true;
    QWidget::resizeEvent(event);
}

void SceneView::renderAhead()
{
    // Only a changed frame that a paint will show.
    if (!m_d->frameDirty || !isVisible() || visibleRegion().isEmpty())
        return;
    submitFrame();
}

void SceneView::bringFrameUpToDate()
{
    if (m_d->frameDirty && !submitFrame())
        return;
    readBackFrame();
}

bool SceneView::submitFrame()
{
    if (!ensureGraphics())
        return false;
    syncSize();
    const int *size = m_d->window->GetSize();
    const QSize pixels(size[0], size[1]);
    m_d->gl.bindFramebuffer(pixels);
    m_d->neighbours.prepareFrame();
    m_d->renderer->ResetCameraClippingRange();
    const bool captionsMoved =
        m_d->captions.apply(pixels.width(), pixels.height(), m_d->window->GetDPI(), devicePixelRatioF());
    // VTK caches GL state and Qt changes it behind VTK's back (not least
    // the bound framebuffer, which VTK blits into), so re-read it, and put
    // back whatever was there once VTK is done.
    vtkOpenGLState *state = m_d->window->GetState();
    state->Reset();
    state->Push();
    m_d->window->Render();
    state->Pop();
    if (captionsMoved)
        m_d->captionBoxes = captionRects();
    // The commands go to the rasteriser now, which draws while the caller
    // goes on; reading the frame back waits for it.
    m_d->gl.flush();
    m_d->frameDirty = false;
    m_d->frameSubmitted = true;
    ++m_d->renders;
    return true;
}

void SceneView::readBackFrame()
{
    if (!m_d->frameSubmitted || !makeCurrent())
        return;
    // Into the image the last frame was read into: no allocation per frame.
    m_d->gl.readFrame(m_d->frameImage, devicePixelRatioF());
    m_d->frameSubmitted = false;
}

QImage SceneView::grabFramebuffer()
{
    bringFrameUpToDate();
    if (!m_d->glReady)
        return {};
    QImage composed = m_d->frameImage.copy();
    QPainter painter(&composed);
    paintIdLabels(painter, m_d->placedIds());
    return composed;
}

void SceneView::paintEvent(QPaintEvent *event)
{
    bringFrameUpToDate();
    QPainter painter(this);
    if (m_d->frameImage.isNull()) {
        painter.fillRect(event->rect(), backgroundBottomColor());
        return;
    }
    painter.drawImage(QRectF(rect()), m_d->frameImage);
    paintIdLabels(painter, m_d->placedIds());
}

std::vector<IdLabel> SceneView::Private::placedIds() const
{
    std::vector<NeighbourLayer::Label> labels = swarm.labels();
    for (NeighbourLayer::Label &label : neighbours.labels())
        labels.push_back(std::move(label));
    return placeIdLabels(
        labels, [this](const Eigen::Vector3d &at) { return view->toWidgetPosition(at); }, view->font(), captionBoxes,
        view->height());
}

std::vector<QRectF> SceneView::labelRects() const
{
    std::vector<QRectF> rects;
    for (const IdLabel &label : m_d->placedIds())
        rects.push_back(label.rect);
    return rects;
}

void SceneView::syncSize()
{
    const double dpr = devicePixelRatioF();
    const int w = std::max(1, static_cast<int>(std::lround(width() * dpr)));
    const int h = std::max(1, static_cast<int>(std::lround(height() * dpr)));
    int *current = m_d->window->GetSize();
    if (current[0] != w || current[1] != h) {
        m_d->window->SetSize(w, h);
        m_d->input.updateSize(w, h);
    }
    if (dpr != m_d->pixelScale) {
        m_d->pixelScale = dpr;
        m_d->frame.setPixelScale(dpr);
        m_d->array.setPixelScale(dpr);
        m_d->coverage.setPixelScale(dpr);
        m_d->neighbours.setPixelScale(dpr);
        m_d->swarm.setPixelScale(dpr);
        m_d->caption->GetTextProperty()->SetFontSize(static_cast<int>(std::lround(kCaptionFontPx * dpr)));
        m_d->hover->GetTextProperty()->SetFontSize(static_cast<int>(std::lround(kHoverFontPx * dpr)));
    }
}

void SceneView::releaseGraphics()
{
    if (!m_d || !m_d->glReady)
        return;
    makeCurrent();
    m_d->window->Finalize();
    m_d->window->SetReadyForRendering(false);
    m_d->gl.releaseFramebuffer();
    m_d->frameSubmitted = false;
    m_d->glReady = false;
    m_d->gl.doneCurrent();
}

void SceneView::mousePressEvent(QMouseEvent *event)
{
    if (!m_d->input.press(*event, devicePixelRatioF())) {
        QWidget::mousePressEvent(event);
        return;
    }
    event->accept();
}

void SceneView::mouseReleaseEvent(QMouseEvent *event)
{
    switch (m_d->input.release(*event, devicePixelRatioF())) {
    case VtkInputBridge::Release::Unhandled:
        QWidget::mouseReleaseEvent(event);
        return;
    case VtkInputBridge::Release::Drag:
        break;
    case VtkInputBridge::Release::LeftClick: {
        syncSize();
        const QPoint at = toDevicePixels(event->position());
        if (const auto hit = m_d->neighbours.pick(at.x(), at.y()))
            emit neighbourClicked(hit->first, hit->second);
        break;
    }
    case VtkInputBridge::Release::RightClick:
        showContextMenu(event->globalPosition().toPoint());
        break;
    }
    event->accept();
}

void SceneView::mouseMoveEvent(QMouseEvent *event)
{
    m_d->input.move(*event, devicePixelRatioF());
    m_d->hoverPosition = event->position();
    // Started, not restarted: a moving mouse still gets a pick every interval.
    if (!m_d->hoverTimer.isActive())
        m_d->hoverTimer.start();
    event->accept();
}

void SceneView::wheelEvent(QWheelEvent *event)
{
    m_d->input.wheel(*event, devicePixelRatioF());
    event->accept();
}

void SceneView::enterEvent(QEnterEvent *event)
{
    m_d->input.enter();
    QWidget::enterEvent(event);
}

void SceneView::contextMenuEvent(QContextMenuEvent *event)
{
    // The mouse's menu waits for the release (a press may start a zoom);
    // the menu key opens it at once.
    if (event->reason() == QContextMenuEvent::Keyboard)
        showContextMenu(mapToGlobal(rect().center()));
    event->accept();
}

void SceneView::showContextMenu(const QPoint &globalPosition)
{
    if (m_contextActions.isEmpty())
        return;
    auto *menu = new QMenu(this);
    menu->setAttribute(Qt::WA_DeleteOnClose);
    menu->addActions(m_contextActions);
    menu->popup(globalPosition);
}

void SceneView::leaveEvent(QEvent *event)
{
    m_d->input.leave();
    m_d->hoverTimer.stop();
    if (m_d->hovered) {
        m_d->hovered.reset();
        m_d->hover->SetVisibility(false);
        redraw();
    }
    QWidget::leaveEvent(event);
}

} // namespace reloki
