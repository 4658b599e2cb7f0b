#pragma once

#include <QCoreApplication>
#include <QMetaObject>
#include <QObject>
#include <QPointer>
#include <QThreadPool>

#include <utility>

namespace reloki {

/// Runs `work` on a pool thread (disk I/O stays off the GUI thread) and
/// hands its result to `done` on the GUI thread, unless `context` is gone
/// by then. The application outlives the pool's work: it waits on exit.
template <typename Work, typename Done>
void runInBackground(QObject *context, Work work, Done done)
{
    // The pointer is only read back on the GUI thread, where `context` lives.
    QPointer<QObject> guard(context);
    QThreadPool::globalInstance()->start([guard, work = std::move(work), done = std::move(done)]() mutable {
        auto result = work();
        QMetaObject::invokeMethod(
            QCoreApplication::instance(),
            [guard, done = std::move(done), result = std::move(result)]() mutable {
                if (guard)
                    done(std::move(result));
            },
            Qt::QueuedConnection);
    });
}

} // namespace reloki
