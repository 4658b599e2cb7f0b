#pragma once

#include <QMetaObject>
#include <QString>

#include <functional>

class QObject;
class QWidget;

namespace reloki {

struct StationSnapshot;

/// What the window benches need of the station window (MainWindow
/// implements it): the refresh probe, the widget whose repaints they time,
/// the snapshot the views show, and the settings a bench run sets up.
class BenchWindow {
public:
    virtual ~BenchWindow() = default;

    /// Calls `onRefreshed` (in `receiver`'s thread, until it is deleted)
    /// after every refresh of the views: when its snapshot was taken and
    /// the host time of the newest sample in it (0: none yet).
    virtual QMetaObject::Connection
    connectRefreshed(QObject *receiver,
                     std::function<void(qint64 takenHostUs, qint64 newestSampleHostUs)> onRefreshed) = 0;
    /// The top-level widget: its UpdateRequest events paint every dirty
    /// widget and flush the window to screen.
    virtual QWidget &benchWidget() = 0;
    /// The snapshot the views were last refreshed from.
    virtual const StationSnapshot &lastSnapshot() const = 0;
    /// How often the views refresh (their timer's interval).
    virtual int refreshIntervalMs() const = 0;
    /// The OpenGL 3D view is shown (not the placeholder).
    virtual bool showsScene3d() const = 0;
    virtual void setTrailSeconds(double seconds) = 0;
    /// What the window shows data from (the bench's load), for the title
    /// and status bars.
    virtual void setSourceDescription(const QString &description) = 0;
};

} // namespace reloki
