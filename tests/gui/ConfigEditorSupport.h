#pragma once

// Helpers for the configuration editor tests: a board's values as the
// simulated board reports them, answering the editor's message boxes, and
// waiting for its file reads and writes.

#include "ConfigDocument.h"
#include "ConfigEditor.h"
#include "ParameterSchema.h"

#include <QAbstractButton>
#include <QApplication>
#include <QDeadlineTimer>
#include <QMessageBox>
#include <QSignalSpy>
#include <QTimer>

namespace reloki::test {

/// The schema defaults with board id `boardId`: what a fresh board reports.
inline ParameterValues boardDefaults(std::int32_t boardId = 3)
{
    ParameterValues values;
    for (const ParameterSpec &spec : ParameterSchema::board().parameters())
        values[spec.name] = spec.defaultValue;
    values["board.node_id"] = boardId;
    return values;
}

/// Presses `button` on the next message box named `objectName` that opens
/// (within `timeoutMs`), from a timer: the box's exec() blocks the test.
inline void answerMessageBox(const QString &objectName, QMessageBox::StandardButton button, int timeoutMs = 10000)
{
    auto *timer = new QTimer(qApp);
    const QDeadlineTimer deadline(timeoutMs);
    QObject::connect(timer, &QTimer::timeout, timer, [timer, deadline, objectName, button] {
        for (QWidget *widget : QApplication::topLevelWidgets()) {
            auto *box = qobject_cast<QMessageBox *>(widget);
            if (box && box->objectName() == objectName && box->isVisible()) {
                box->button(button)->click();
                timer->deleteLater();
                return;
            }
        }
        if (deadline.hasExpired())
            timer->deleteLater();
    });
    timer->start(20);
}

/// The outcome of an editor's file operation, once its pool thread is done:
/// 1 done, 0 refused (the reason in the banner), -1 no outcome in time.
enum class FileOutcome { NoOutcome = -1, Refused = 0, Done = 1 };

template <typename Signal, typename Start>
FileOutcome waitForFileOutcome(ConfigEditor &editor, Signal signal, Start start)
{
    QSignalSpy spy(&editor, signal);
    start();
    if (spy.isEmpty() && !spy.wait(10000))
        return FileOutcome::NoOutcome;
    return spy.first().at(1).toBool() ? FileOutcome::Done : FileOutcome::Refused;
}

inline FileOutcome openFileAndWait(ConfigEditor &editor, const QString &path)
{
    return waitForFileOutcome(editor, &ConfigEditor::fileOpened, [&] { editor.openFile(path); });
}

inline FileOutcome saveFileAndWait(ConfigEditor &editor, const QString &path)
{
    return waitForFileOutcome(editor, &ConfigEditor::fileSaved, [&] { editor.saveFile(path); });
}

} // namespace reloki::test
