#include "SceneView.h"

#include "ArrayGeometry.h"
#include "ArrayLayer.h"
#include "BoardFrameLayer.h"

#include <QColor>
#include <QCoreApplication>
#include <QGuiApplication>
#include <QLoggingCategory>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QSurfaceFormat>
#include <QWheelEvent>

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>
#include <numbers>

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

QColor toColor(const double (&rgb)[3])
{
    return QColor::fromRgbF(float(rgb[0]), float(rgb[1]), float(rgb[2]));
}

double degToRad(double deg)
{
    return deg * std::numbers::pi / 180.0;
}

} // namespace

struct SceneView::Private {
    explicit Private(SceneView *owner);

    // VTK asks through these events for the context Qt owns.
    void onMakeCurrent(vtkObject *, unsigned long, void *);
    void onIsCurrent(vtkObject *, unsigned long, void *callData);
    void onRenderRequested(vtkObject *, unsigned long, void *);

    void applyCamera(const CameraState &state);
    double aspect() const;

    SceneView *view;
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkGenericRenderWindowInteractor> interactor;
    vtkNew<vtkInteractorStyleTrackballCamera> style;
    BoardFrameLayer frame;
    ArrayLayer array;
    bool glReady = false;
    double pixelScale = 0.0;
};

SceneView::Private::Private(SceneView *owner) : view(owner)
{
    renderer->GradientBackgroundOn();
    renderer->SetBackground(kBackgroundBottom[0], kBackgroundBottom[1], kBackgroundBottom[2]);
    renderer->SetBackground2(kBackgroundTop[0], kBackgroundTop[1], kBackgroundTop[2]);
    // Opaque, or Qt composites (and grabFramebuffer returns) a see-through view.
    renderer->SetBackgroundAlpha(1.0);
    frame.addTo(renderer);
    array.addTo(renderer);

    // Qt owns the context and the widget's framebuffer object; VTK renders
    // into its own buffers and blits into whatever framebuffer is bound
    // when it finishes a frame, which inside paintGL is the widget's FBO.
    window->SetOwnContext(false);
    window->SetFrameBlitModeToBlitToCurrent();
    window->SetReadyForRendering(false);
    window->SetMultiSamples(4);
    window->AddRenderer(renderer);
    window->AddObserver(vtkCommand::WindowMakeCurrentEvent, this, &Private::onMakeCurrent);
    window->AddObserver(vtkCommand::WindowIsCurrentEvent, this, &Private::onIsCurrent);

    interactor->SetRenderWindow(window);
    interactor->SetInteractorStyle(style);
    // Styles ask the interactor to render after every camera move; only
    // paintGL may render, so such requests become a scheduled update.
    interactor->EnableRenderOff();
    interactor->AddObserver(vtkCommand::RenderEvent, this, &Private::onRenderRequested);
}

void SceneView::Private::onMakeCurrent(vtkObject *, unsigned long, void *)
{
    if (view->context() && QOpenGLContext::currentContext() != view->context())
        view->makeCurrent();
}

void SceneView::Private::onIsCurrent(vtkObject *, unsigned long, void *callData)
{
    *static_cast<bool *>(callData) = view->context() && QOpenGLContext::currentContext() == view->context();
}

void SceneView::Private::onRenderRequested(vtkObject *, unsigned long, void *)
{
    view->update();
}

void SceneView::Private::applyCamera(const CameraState &state)
{
    vtkCamera *camera = renderer->GetActiveCamera();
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

void SceneView::prepareApplication()
{
    if (QCoreApplication::instance())
        qCWarning(lcScene3d) << "SceneView::prepareApplication() called after QApplication was created";
    QSurfaceFormat format;
    format.setRenderableType(QSurfaceFormat::OpenGL);
    format.setVersion(3, 2);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
    format.setRedBufferSize(8);
    format.setGreenBufferSize(8);
    format.setBlueBufferSize(8);
    format.setAlphaBufferSize(8);
    format.setDepthBufferSize(24);
    format.setStencilBufferSize(0);
    // VTK multisamples its own framebuffers; the widget's needs none.
    format.setSamples(0);
    QSurfaceFormat::setDefaultFormat(format);
    QCoreApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
}

bool SceneView::isSupported(QString *reason)
{
    const QString platform = QGuiApplication::platformName();
    if (platform == QLatin1String("offscreen") || platform == QLatin1String("minimal")) {
        if (reason)
            *reason = QStringLiteral("the \"%1\" platform cannot host an OpenGL view").arg(platform);
        return false;
    }
    QOffscreenSurface surface;
    surface.setFormat(QSurfaceFormat::defaultFormat());
    surface.create();
    QOpenGLContext context;
    context.setFormat(QSurfaceFormat::defaultFormat());
    if (!context.create() || !surface.isValid() || !context.makeCurrent(&surface)) {
        if (reason)
            *reason = QStringLiteral("no OpenGL context could be created");
        return false;
    }
    const QSurfaceFormat actual = context.format();
    context.doneCurrent();
    if (actual.version() < qMakePair(3, 2)) {
        if (reason)
            *reason = QStringLiteral("OpenGL %1.%2 is too old; the 3D view needs 3.2")
                          .arg(actual.majorVersion())
                          .arg(actual.minorVersion());
        return false;
    }
    return true;
}

SceneView::SceneView(QWidget *parent) : QOpenGLWidget(parent), m_d(std::make_unique<Private>(this))
{
    setMinimumSize(240, 180);
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    resetView();
}

SceneView::~SceneView()
{
    disconnect(m_contextConnection);
    // Our GL resources must go while the context still exists; the base
    // class destroys it after this body has run.
    releaseGraphics();
    m_d->window->RemoveAllObservers();
    m_d->interactor->RemoveAllObservers();
    makeCurrent();
    m_d.reset();
    doneCurrent();
}

void SceneView::setArray(const ArrayGeometry &array)
{
    m_d->array.setArray(array);
    m_d->renderer->ResetCameraClippingRange();
    update();
}

double SceneView::arrayDisplayScale() const
{
    return m_d->array.displayScale();
}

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
    update();
    return true;
}

QColor SceneView::backgroundBottomColor()
{
    return toColor(kBackgroundBottom);
}

QColor SceneView::backgroundTopColor()
{
    return toColor(kBackgroundTop);
}

void SceneView::initializeGL()
{
    disconnect(m_contextConnection);
    m_contextConnection =
        connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &SceneView::releaseGraphics);

    vtkGenericOpenGLRenderWindow *window = m_d->window;
    window->SetOwnContext(false);
    window->SetIsDirect(true);
    window->SetSupportsOpenGL(true);
    window->SetIsCurrent(true);
    window->SetMapped(true);
    syncSize();
    window->OpenGLInitContext();
    window->SetReadyForRendering(true);
    m_d->interactor->Initialize();
    m_d->glReady = true;
}

void SceneView::resizeGL(int, int)
{
    // Qt passes logical pixels; VTK works in device pixels.
    syncSize();
}

void SceneView::paintGL()
{
    if (!m_d->glReady)
        return;
    syncSize();
    m_d->renderer->ResetCameraClippingRange();
    // VTK caches GL state and Qt changes it behind VTK's back (not least
    // the bound framebuffer, which VTK blits into), so re-read it, and put
    // back whatever Qt had once VTK is done.
    vtkOpenGLState *state = m_d->window->GetState();
    state->Reset();
    state->Push();
    m_d->window->Render();
    state->Pop();
}

void SceneView::syncSize()
{
    const double dpr = devicePixelRatioF();
    const int w = std::max(1, static_cast<int>(std::lround(width() * dpr)));
    const int h = std::max(1, static_cast<int>(std::lround(height() * dpr)));
    int *current = m_d->window->GetSize();
    if (current[0] != w || current[1] != h) {
        m_d->window->SetSize(w, h);
        m_d->interactor->UpdateSize(w, h);
    }
    if (dpr != m_d->pixelScale) {
        m_d->pixelScale = dpr;
        m_d->frame.setPixelScale(dpr);
        m_d->array.setPixelScale(dpr);
    }
}

void SceneView::releaseGraphics()
{
    if (!m_d || !m_d->glReady)
        return;
    makeCurrent();
    m_d->window->Finalize();
    m_d->window->SetReadyForRendering(false);
    m_d->glReady = false;
    doneCurrent();
}

namespace {

void setEventInformation(vtkGenericRenderWindowInteractor *interactor, const QPointF &position,
                         Qt::KeyboardModifiers modifiers, double dpr, int repeat = 0)
{
    interactor->SetEventInformationFlipY(static_cast<int>(std::lround(position.x() * dpr)),
                                         static_cast<int>(std::lround(position.y() * dpr)),
                                         modifiers.testFlag(Qt::ControlModifier) ? 1 : 0,
                                         modifiers.testFlag(Qt::ShiftModifier) ? 1 : 0, 0, repeat);
    interactor->SetAltKey(modifiers.testFlag(Qt::AltModifier) ? 1 : 0);
}

} // namespace

void SceneView::mousePressEvent(QMouseEvent *event)
{
    vtkGenericRenderWindowInteractor *interactor = m_d->interactor;
    setEventInformation(interactor, event->position(), event->modifiers(), devicePixelRatioF(),
                        event->type() == QEvent::MouseButtonDblClick ? 1 : 0);
    switch (event->button()) {
    case Qt::LeftButton:
        interactor->LeftButtonPressEvent();
        break;
    case Qt::MiddleButton:
        interactor->MiddleButtonPressEvent();
        break;
    case Qt::RightButton:
        interactor->RightButtonPressEvent();
        break;
    default:
        QOpenGLWidget::mousePressEvent(event);
        return;
    }
    event->accept();
}

void SceneView::mouseReleaseEvent(QMouseEvent *event)
{
    vtkGenericRenderWindowInteractor *interactor = m_d->interactor;
    setEventInformation(interactor, event->position(), event->modifiers(), devicePixelRatioF());
    switch (event->button()) {
    case Qt::LeftButton:
        interactor->LeftButtonReleaseEvent();
        break;
    case Qt::MiddleButton:
        interactor->MiddleButtonReleaseEvent();
        break;
    case Qt::RightButton:
        interactor->RightButtonReleaseEvent();
        break;
    default:
        QOpenGLWidget::mouseReleaseEvent(event);
        return;
    }
    event->accept();
}

void SceneView::mouseMoveEvent(QMouseEvent *event)
{
    setEventInformation(m_d->interactor, event->position(), event->modifiers(), devicePixelRatioF());
    m_d->interactor->MouseMoveEvent();
    event->accept();
}

void SceneView::wheelEvent(QWheelEvent *event)
{
    setEventInformation(m_d->interactor, event->position(), event->modifiers(), devicePixelRatioF());
    const int delta = event->angleDelta().y();
    if (delta > 0)
        m_d->interactor->MouseWheelForwardEvent();
    else if (delta < 0)
        m_d->interactor->MouseWheelBackwardEvent();
    event->accept();
}

void SceneView::enterEvent(QEnterEvent *event)
{
    m_d->interactor->EnterEvent();
    QOpenGLWidget::enterEvent(event);
}

void SceneView::leaveEvent(QEvent *event)
{
    m_d->interactor->LeaveEvent();
    QOpenGLWidget::leaveEvent(event);
}

} // namespace reloki
