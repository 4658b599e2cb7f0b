#pragma once

#include <QImage>
#include <QSize>
#include <QString>

#include <memory>
#include <vector>

class QOffscreenSurface;
class QOpenGLContext;
class QOpenGLFramebufferObject;

namespace reloki {

/// The OpenGL side of SceneView, without VTK: a context of the view's own
/// on an offscreen surface, and the framebuffer object a frame is rendered
/// into and read back from (see SceneView.h for why not a QOpenGLWidget).
class OffscreenGlTarget {
public:
    OffscreenGlTarget();
    ~OffscreenGlTarget();
    OffscreenGlTarget(const OffscreenGlTarget &) = delete;
    OffscreenGlTarget &operator=(const OffscreenGlTarget &) = delete;

    /// Sets the default surface format VTK needs: call before constructing
    /// QApplication.
    static void prepareApplication();
    /// Whether this platform can make the context: not Qt's offscreen or
    /// minimal platform, and OpenGL 3.2 core. When not, `reason` says why.
    static bool isSupported(QString *reason);

    /// Makes the context and its surface and makes them current; false
    /// (and nothing kept) when either cannot be made.
    bool create();
    bool makeCurrent();
    bool isCurrent() const;
    void doneCurrent();
    /// Whether the context draws on the CPU, by the renderer it reports.
    bool isSoftwareRenderer() const;
    /// GL_RENDERER, empty before create().
    QString rendererName() const { return m_rendererName; }

    /// Binds a framebuffer object of `pixels` (made anew when the size
    /// changed) for the frame about to be rendered.
    void bindFramebuffer(const QSize &pixels);
    /// Hands the commands so far to the renderer without waiting for them.
    void flush();
    /// Reads the frame rendered into the bound framebuffer into `frame`, in
    /// Qt's row order (opaque RGB32, made anew only when the size changed);
    /// releases the framebuffer.
    void readFrame(QImage &frame, double devicePixelRatio);
    void releaseFramebuffer();

private:
    // The context and its surface go after the framebuffer that uses them.
    std::unique_ptr<QOpenGLContext> m_context;
    std::unique_ptr<QOffscreenSurface> m_surface;
    std::unique_ptr<QOpenGLFramebufferObject> m_framebuffer;
    QString m_rendererName;
    std::vector<uchar> m_row; ///< one row, for turning the frame upright
};

} // namespace reloki
