#include "WindowLayout.h"

#include "ArrayFile.h"
#include "SaveWholeFile.h"

#include <QFile>
#include <QFileInfo>
#include <QMainWindow>
#include <QScreen>
#include <QScrollArea>
#include <QStyle>
#include <QSettings>
#include <QTemporaryDir>

#include <algorithm>

namespace reloki {

namespace {

const QString kFormatKey = QStringLiteral("layout/format");
const QString kGeometryKey = QStringLiteral("window/geometry");
const QString kStateKey = QStringLiteral("window/state");
const QString kViewsGroup = QStringLiteral("views/");

/// The frame around the window: its own once shown, else what a window
/// manager's title bar and borders usually take (they are not known before
/// the window is mapped).
QMargins frameMargins(const QWidget &window)
{
    const QRect frame = window.frameGeometry();
    const QRect client = window.geometry();
    if (window.isVisible() && frame != client)
        return {client.left() - frame.left(), client.top() - frame.top(), frame.right() - client.right(),
                frame.bottom() - client.bottom()};
    const int border = window.style()->pixelMetric(QStyle::PM_MdiSubWindowFrameWidth, nullptr, &window);
    const int title = window.style()->pixelMetric(QStyle::PM_TitleBarHeight, nullptr, &window);
    return {border, title + border, border, border};
}

QRect availableGeometry(const QWidget &window)
{
    return window.screen() ? window.screen()->availableGeometry() : QRect();
}

} // namespace

WindowLayout::WindowLayout(QMainWindow &window, int format, int stateVersion)
    : m_window(window), m_format(format), m_stateVersion(stateVersion)
{}

void WindowLayout::addView(View view) { m_views.push_back(std::move(view)); }

void WindowLayout::saveWindow(QSettings &settings) const
{
    settings.setValue(kFormatKey, m_format);
    settings.setValue(kGeometryKey, m_window.saveGeometry());
    settings.setValue(kStateKey, m_window.saveState(m_stateVersion));
}

void WindowLayout::saveViews(QSettings &settings) const
{
    for (const View &view : m_views)
        settings.setValue(kViewsGroup + view.key, view.save());
}

bool WindowLayout::checkFormat(const QSettings &settings, QString *error) const
{
    const auto fail = [error](const QString &message) {
        if (error)
            *error = message;
        return false;
    };
    if (settings.status() != QSettings::NoError)
        return fail(tr("the layout could not be read"));
    if (!settings.contains(kFormatKey))
        return fail(tr("it holds no station layout"));
    bool ok = false;
    const int format = settings.value(kFormatKey).toInt(&ok);
    if (!ok || format != m_format)
        return fail(tr("its layout format %1 is not the supported %2")
                        .arg(settings.value(kFormatKey).toString())
                        .arg(m_format));
    return true;
}

QString WindowLayout::switchProblem(const QSettings &settings, const QString &key)
{
    if (!settings.contains(key))
        return {};
    const QVariant value = settings.value(key);
    if (value.typeId() == QMetaType::Bool)
        return {};
    const QString text = value.toString().trimmed().toLower();
    if (text == QLatin1String("true") || text == QLatin1String("false") || text == QLatin1String("1") ||
        text == QLatin1String("0"))
        return {};
    return tr("its %1 is \"%2\", not true or false").arg(key, value.toString());
}

bool WindowLayout::restoreWindow(const QSettings &settings, QString *error)
{
    const auto fail = [error](const QString &message) {
        if (error)
            *error = message;
        return false;
    };
    const QByteArray geometry = settings.value(kGeometryKey).toByteArray();
    const QByteArray state = settings.value(kStateKey).toByteArray();
    // Both Qt calls check their blob before changing anything; only a good
    // panel state followed by bad geometry needs rolling back.
    const QByteArray previousState = m_window.saveState(m_stateVersion);
    if (!state.isEmpty() && !m_window.restoreState(state, m_stateVersion))
        return fail(tr("its panel layout is not valid for this version"));
    if (!geometry.isEmpty() && !restoreGeometryWithinScreen(m_window, geometry)) {
        m_window.restoreState(previousState, m_stateVersion);
        return fail(tr("its window geometry is not valid"));
    }
    return true;
}

void WindowLayout::restoreViews(const QSettings &settings) const
{
    for (const View &view : m_views) {
        const QVariant value = settings.value(kViewsGroup + view.key);
        if (value.isValid())
            view.restore(value.toMap());
    }
}

bool WindowLayout::restoreGeometryWithinScreen(QWidget &window, const QByteArray &geometry)
{
    // Qt restores a window of any size, and one at 2^31 x 2^31 took every
    // byte of memory before it showed; so the blob is tried on a bare
    // hidden widget first and a geometry beyond the screen clamped to it.
    QWidget probe;
    if (!probe.restoreGeometry(geometry))
        return false;
    const QRect room = availableGeometry(window).marginsRemoved(frameMargins(window));
    if (room.isEmpty() || (room.contains(probe.geometry()) && room.contains(probe.normalGeometry())))
        return window.restoreGeometry(geometry);
    window.setWindowState(probe.windowState() & ~(Qt::WindowMinimized | Qt::WindowActive));
    setGeometryWithinScreen(window, probe.normalGeometry().isValid() ? probe.normalGeometry() : probe.geometry());
    return true;
}

void WindowLayout::setGeometryWithinScreen(QWidget &window, const QRect &asked)
{
    const QRect room = availableGeometry(window).marginsRemoved(frameMargins(window));
    if (room.isEmpty()) {
        window.setGeometry(asked);
        return;
    }
    const QSize size = asked.size().boundedTo(room.size());
    const QPoint topLeft(std::clamp(asked.x(), room.left(), room.right() - size.width() + 1),
                         std::clamp(asked.y(), room.top(), room.bottom() - size.height() + 1));
    window.setGeometry(QRect(topLeft, size));
}

QRect WindowLayout::centredOnScreen(const QWidget &window, const QSize &size)
{
    QRect rect(QPoint(0, 0), size);
    rect.moveCenter(availableGeometry(window).center());
    return rect;
}

QWidget *WindowLayout::scrollable(QWidget *contents)
{
    auto *area = new QScrollArea;
    area->setObjectName(contents->objectName() + QStringLiteral("Scroll"));
    area->setWidget(contents);
    area->setWidgetResizable(true);
    area->setFrameShape(QFrame::NoFrame);
    return area;
}

bool WindowLayout::saveFile(const QString &path, const std::function<void(QSettings &)> &save, QString *error)
{
    // QSettings writes its INI text to a scratch file; the layout file
    // itself is written whole or not at all, never over a device.
    const auto fail = [&](const QString &cause) {
        if (error)
            *error = tr("Cannot write layout file %1: %2").arg(path, cause);
        return false;
    };
    const QTemporaryDir scratch;
    if (!scratch.isValid())
        return fail(scratch.errorString());
    const QString scratchPath = scratch.filePath(QStringLiteral("layout.ini"));
    {
        QSettings settings(scratchPath, QSettings::IniFormat);
        save(settings);
        settings.sync();
        if (settings.status() != QSettings::NoError)
            return fail(tr("the layout could not be formatted"));
    }
    QFile formatted(scratchPath);
    if (!formatted.open(QIODevice::ReadOnly))
        return fail(formatted.errorString());
    if (const QString cause = saveWholeFile(path, formatted.readAll()); !cause.isEmpty())
        return fail(cause);
    return true;
}

bool WindowLayout::loadFile(const QString &path, const std::function<bool(const QSettings &, QString *)> &restore,
                            QString *error)
{
    const QFileInfo file(path);
    if (!file.exists()) {
        if (error)
            *error = tr("Layout file %1 does not exist").arg(path);
        return false;
    }
    // The bound the config files have, checked before QSettings reads it
    // whole (a layout is a few kilobytes).
    if (file.size() > static_cast<qint64>(kMaxConfigFileBytes)) {
        if (error)
            *error = tr("Layout file %1 is %2 bytes, larger than the %3 bytes a layout may have")
                         .arg(path)
                         .arg(file.size())
                         .arg(kMaxConfigFileBytes);
        return false;
    }
    const QSettings settings(path, QSettings::IniFormat);
    QString reason;
    if (!restore(settings, &reason)) {
        if (error)
            *error = tr("Cannot use layout file %1: %2").arg(path, reason);
        return false;
    }
    return true;
}

} // namespace reloki
