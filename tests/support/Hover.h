#pragma once

// Hovering a widget in a GUI test. QTest::mouseMove on a widget with no
// button held warps the display's pointer, and the display then tells
// whichever window lies under it. The GUI tests share one virtual X server
// and run side by side, so another test's window placed over this one takes
// that motion and the widget never hears of it. The move is delivered
// through the widget's own top-level window instead, as the platform would
// deliver it, whatever lies above that window on the display.

#include <QElapsedTimer>
#include <QPoint>
#include <QPointF>
#include <QTest>
#include <QWidget>
#include <QWindow>

#include <optional>

namespace reloki::test {

/// Moves the pointer, no button held, to `position` in `widget`'s
/// coordinates.
inline void hoverMove(QWidget *widget, QPoint position)
{
    QWidget *top = widget->window();
    QTest::mouseMove(top->windowHandle(), widget->mapTo(top, position));
}

struct HoverOutcome {
    bool answered = false;
    /// False when `target()` had no point to move to.
    bool targetFound = true;
    /// The last point moved to, in the widget's coordinates.
    QPoint point;
};

/// Moves onto `target()` again and again until `answered()` holds or
/// `timeoutMs` passes: on a loaded machine one move can land before the view
/// has settled. Moves alternate by a pixel so each one is a real move.
template <typename Target, typename Answered>
HoverOutcome hoverUntil(QWidget *widget, Target target, Answered answered, int timeoutMs)
{
    HoverOutcome outcome;
    QElapsedTimer clock;
    clock.start();
    for (int attempt = 0; !outcome.answered && clock.elapsed() < timeoutMs; ++attempt) {
        const std::optional<QPointF> at = target();
        if (!at) {
            outcome.targetFound = false;
            return outcome;
        }
        outcome.point = at->toPoint() + QPoint(attempt % 2, 0);
        hoverMove(widget, outcome.point);
        for (int i = 0; i < 10 && !outcome.answered; ++i) {
            QTest::qWait(50);
            outcome.answered = answered();
        }
    }
    return outcome;
}

} // namespace reloki::test
