#include "VtkInputBridge.h"

#include <QMouseEvent>
#include <QWheelEvent>

#include <vtkCommand.h>
#include <vtkRenderWindow.h>

#include <cmath>
#include <utility>

namespace reloki {

namespace {

// A press and release closer than this is a click, not an orbit.
constexpr int kClickSlopPx = 4;

void setEventInformation(vtkGenericRenderWindowInteractor *interactor, const QPointF &position,
                         Qt::KeyboardModifiers modifiers, double dpr, int repeat = 0)
{
    interactor->SetEventInformationFlipY(
        static_cast<int>(std::lround(position.x() * dpr)), static_cast<int>(std::lround(position.y() * dpr)),
        modifiers.testFlag(Qt::ControlModifier) ? 1 : 0, modifiers.testFlag(Qt::ShiftModifier) ? 1 : 0, 0, repeat);
    interactor->SetAltKey(modifiers.testFlag(Qt::AltModifier) ? 1 : 0);
}

bool isClick(const QPointF &moved)
{
    return std::abs(moved.x()) <= kClickSlopPx && std::abs(moved.y()) <= kClickSlopPx;
}

} // namespace

VtkInputBridge::VtkInputBridge() = default;

VtkInputBridge::~VtkInputBridge() = default;

void VtkInputBridge::attach(vtkRenderWindow *window, std::function<void()> renderRequested)
{
    m_renderRequested = std::move(renderRequested);
    m_interactor->SetRenderWindow(window);
    m_interactor->SetInteractorStyle(m_style);
    // Styles ask the interactor to render after every camera move; only
    // the view renders, so such requests become a scheduled update.
    m_interactor->EnableRenderOff();
    m_interactor->AddObserver(vtkCommand::RenderEvent, this, &VtkInputBridge::onRenderRequested);
}

void VtkInputBridge::onRenderRequested(vtkObject *, unsigned long, void *)
{
    if (m_renderRequested)
        m_renderRequested();
}

void VtkInputBridge::initialize() { m_interactor->Initialize(); }

void VtkInputBridge::updateSize(int width, int height) { m_interactor->UpdateSize(width, height); }

void VtkInputBridge::removeObservers() { m_interactor->RemoveAllObservers(); }

bool VtkInputBridge::press(const QMouseEvent &event, double devicePixelRatio)
{
    setEventInformation(m_interactor, event.position(), event.modifiers(), devicePixelRatio,
                        event.type() == QEvent::MouseButtonDblClick ? 1 : 0);
    if (event.button() == Qt::LeftButton)
        m_pressPosition = event.position();
    if (event.button() == Qt::RightButton)
        m_rightPressPosition = event.position();
    switch (event.button()) {
    case Qt::LeftButton:
        m_interactor->LeftButtonPressEvent();
        return true;
    case Qt::MiddleButton:
        m_interactor->MiddleButtonPressEvent();
        return true;
    case Qt::RightButton:
        m_interactor->RightButtonPressEvent();
        return true;
    default:
        return false;
    }
}

VtkInputBridge::Release VtkInputBridge::release(const QMouseEvent &event, double devicePixelRatio)
{
    setEventInformation(m_interactor, event.position(), event.modifiers(), devicePixelRatio);
    switch (event.button()) {
    case Qt::LeftButton:
        m_interactor->LeftButtonReleaseEvent();
        return isClick(event.position() - m_pressPosition) ? Release::LeftClick : Release::Drag;
    case Qt::MiddleButton:
        m_interactor->MiddleButtonReleaseEvent();
        return Release::Drag;
    case Qt::RightButton:
        m_interactor->RightButtonReleaseEvent();
        // Right drag zooms; a right click without one is the context menu.
        return isClick(event.position() - m_rightPressPosition) ? Release::RightClick : Release::Drag;
    default:
        return Release::Unhandled;
    }
}

void VtkInputBridge::move(const QMouseEvent &event, double devicePixelRatio)
{
    setEventInformation(m_interactor, event.position(), event.modifiers(), devicePixelRatio);
    m_interactor->MouseMoveEvent();
}

void VtkInputBridge::wheel(const QWheelEvent &event, double devicePixelRatio)
{
    setEventInformation(m_interactor, event.position(), event.modifiers(), devicePixelRatio);
    const int delta = event.angleDelta().y();
    if (delta > 0)
        m_interactor->MouseWheelForwardEvent();
    else if (delta < 0)
        m_interactor->MouseWheelBackwardEvent();
}

void VtkInputBridge::enter() { m_interactor->EnterEvent(); }

void VtkInputBridge::leave() { m_interactor->LeaveEvent(); }

} // namespace reloki
