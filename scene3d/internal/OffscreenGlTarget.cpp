#include "OffscreenGlTarget.h"

#include "SoftwareRenderer.h"

#include <QCoreApplication>
#include <QGuiApplication>
#include <QLoggingCategory>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions>
#include <QSurfaceFormat>

#include <cstring>

Q_DECLARE_LOGGING_CATEGORY(lcScene3d)

namespace reloki {

namespace {

/// Whether `context` draws on the CPU, by the renderer string it reports.
bool contextDrawsOnCpu(QOpenGLContext *context)
{
    if (!context || !context->functions())
        return false;
    const auto *renderer = reinterpret_cast<const char *>(context->functions()->glGetString(GL_RENDERER));
    return renderer && isSoftwareRendererName(renderer);
}

} // namespace

OffscreenGlTarget::OffscreenGlTarget() = default;

OffscreenGlTarget::~OffscreenGlTarget() = default;

void OffscreenGlTarget::prepareApplication()
{
    if (QCoreApplication::instance())
        qCWarning(lcScene3d) << "SceneView::prepareApplication() called after QApplication was created";
    QSurfaceFormat format;
    format.setRenderableType(QSurfaceFormat::OpenGL);
    format.setVersion(3, 2);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setRedBufferSize(8);
    format.setGreenBufferSize(8);
    format.setBlueBufferSize(8);
    format.setAlphaBufferSize(8);
    format.setDepthBufferSize(24);
    format.setStencilBufferSize(0);
    // VTK multisamples its own framebuffers; the view's needs none.
    format.setSamples(0);
    QSurfaceFormat::setDefaultFormat(format);
    // Qt Charts' OpenGL series on a GPU live in widgets that are re-parented
    // with their docks; shared contexts keep them working.
    QCoreApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
}

bool OffscreenGlTarget::isSupported(QString *reason)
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

bool OffscreenGlTarget::create()
{
    m_context = std::make_unique<QOpenGLContext>();
    m_context->setFormat(QSurfaceFormat::defaultFormat());
    m_surface = std::make_unique<QOffscreenSurface>();
    m_surface->setFormat(QSurfaceFormat::defaultFormat());
    m_surface->create();
    if (!m_context->create() || !m_surface->isValid() || !makeCurrent()) {
        m_surface.reset();
        m_context.reset();
        return false;
    }
    if (const auto *name = reinterpret_cast<const char *>(m_context->functions()->glGetString(GL_RENDERER)))
        m_rendererName = QString::fromLatin1(name);
    return true;
}

bool OffscreenGlTarget::makeCurrent()
{
    if (!m_context || !m_surface)
        return false;
    if (QOpenGLContext::currentContext() == m_context.get())
        return true;
    return m_context->makeCurrent(m_surface.get());
}

bool OffscreenGlTarget::isCurrent() const { return m_context && QOpenGLContext::currentContext() == m_context.get(); }

void OffscreenGlTarget::doneCurrent() { m_context->doneCurrent(); }

bool OffscreenGlTarget::isSoftwareRenderer() const { return contextDrawsOnCpu(m_context.get()); }

void OffscreenGlTarget::bindFramebuffer(const QSize &pixels)
{
    if (!m_framebuffer || m_framebuffer->size() != pixels)
        m_framebuffer = std::make_unique<QOpenGLFramebufferObject>(pixels, QOpenGLFramebufferObject::Depth);
    m_framebuffer->bind();
}

void OffscreenGlTarget::flush() { m_context->functions()->glFlush(); }

void OffscreenGlTarget::readFrame(QImage &frame, double devicePixelRatio)
{
    const QSize size = m_framebuffer->size();
    // Opaque (the background is), so painting it is a copy, not a blend.
    if (frame.size() != size || frame.format() != QImage::Format_RGB32)
        frame = QImage(size, QImage::Format_RGB32);
    frame.setDevicePixelRatio(devicePixelRatio);
    QOpenGLFunctions *gl = m_context->functions();
    gl->glPixelStorei(GL_PACK_ALIGNMENT, 4);
    // BGRA as 32-bit words is RGB32's 0xAARRGGBB on any byte order.
    gl->glReadPixels(0, 0, size.width(), size.height(), GL_BGRA, GL_UNSIGNED_INT_8_8_8_8_REV, frame.bits());
    m_framebuffer->release();
    // GL counts rows from the bottom: swapped in place into Qt's order.
    const auto rowBytes = static_cast<std::size_t>(frame.bytesPerLine());
    m_row.resize(rowBytes);
    for (int top = 0, bottom = size.height() - 1; top < bottom; ++top, --bottom) {
        uchar *upper = frame.scanLine(top);
        uchar *lower = frame.scanLine(bottom);
        std::memcpy(m_row.data(), upper, rowBytes);
        std::memcpy(upper, lower, rowBytes);
        std::memcpy(lower, m_row.data(), rowBytes);
    }
}

void OffscreenGlTarget::releaseFramebuffer() { m_framebuffer.reset(); }

} // namespace reloki
