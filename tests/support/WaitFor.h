#pragma once

// GoogleTest's counterpart of QTRY_VERIFY: QTest's macros report to QTest,
// which a GoogleTest case never hears from, so a QTRY_* in a GoogleTest
// test cannot fail it. Use ASSERT_TRUE(waitFor(...)) instead.

#include <QCoreApplication>
#include <QDeadlineTimer>
#include <QThread>

namespace reloki::test {

/// Processes events until `condition()` holds or `timeoutMs` passes;
/// returns whether it held.
template <typename Condition>
bool waitFor(Condition condition, int timeoutMs)
{
    const QDeadlineTimer deadline(timeoutMs);
    while (!condition()) {
        if (deadline.hasExpired())
            return condition();
        QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
        QThread::msleep(1);
    }
    return true;
}

} // namespace reloki::test
