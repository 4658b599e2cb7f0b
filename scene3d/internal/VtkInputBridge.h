#pragma once

#include <QPointF>

#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>

#include <functional>

class QMouseEvent;
class QWheelEvent;
class vtkObject;
class vtkRenderWindow;

namespace reloki {

/// The mouse of SceneView handed to VTK: Qt's events become the events of
/// a vtkGenericRenderWindowInteractor whose trackball style moves the
/// camera (left drag orbits, middle or shift + left pans, right drag or the
/// wheel zooms), and a press and release without a drag is told apart from
/// one, as a click.
class VtkInputBridge {
public:
    /// What a button's release was, beside what the interactor made of it.
    enum class Release {
        Unhandled,  ///< a button the interactor does not use
        Drag,       ///< the end of a drag, or the middle button
        LeftClick,  ///< the left button, released where it was pressed
        RightClick, ///< the right button, released where it was pressed
    };

    VtkInputBridge();
    ~VtkInputBridge();
    VtkInputBridge(const VtkInputBridge &) = delete;
    VtkInputBridge &operator=(const VtkInputBridge &) = delete;

    /// Drives `window`'s camera. The style asks the interactor to render
    /// after every camera move; `renderRequested` is called instead, since
    /// only the view decides when to render.
    void attach(vtkRenderWindow *window, std::function<void()> renderRequested);
    void initialize();
    void updateSize(int width, int height);
    void removeObservers();

    /// False for a button the interactor does not use.
    bool press(const QMouseEvent &event, double devicePixelRatio);
    Release release(const QMouseEvent &event, double devicePixelRatio);
    void move(const QMouseEvent &event, double devicePixelRatio);
    void wheel(const QWheelEvent &event, double devicePixelRatio);
    void enter();
    void leave();

private:
    void onRenderRequested(vtkObject *, unsigned long, void *);

    vtkNew<vtkGenericRenderWindowInteractor> m_interactor;
    vtkNew<vtkInteractorStyleTrackballCamera> m_style;
    std::function<void()> m_renderRequested;
    QPointF m_pressPosition;
    QPointF m_rightPressPosition;
};

} // namespace reloki
