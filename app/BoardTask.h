#pragma once

#include "BoardParameterSession.h"

#include <QObject>
#include <QString>

#include <functional>
#include <string>
#include <vector>

namespace reloki::cli {

/// A board command's run on its BoardParameterSession: connects to the
/// board on a serial port, runs one task once the handshake is done,
/// prints each outcome and exits the event loop with the task's exit
/// code. What the board-facing commands (config, calibrate) share.
class BoardTask : public QObject {
public:
    BoardTask(const QString &port, QString command);

    /// Runs the event loop until finish(); `onConnected` starts the task.
    int exec(std::function<void()> onConnected);
    /// exec() of a task that starts from the board's parameters: they are
    /// read once connected; a failed read is reported and finishes with 1,
    /// else `onValues` has what the board holds.
    int execWithValues(std::function<void(const ParameterValues &values)> onValues);
    void finish(int exitCode);

    /// Writes each value in order (each verified by read-back), prints each
    /// outcome ("NAME = VALUE: verified"), then calls `done` with the names
    /// that failed.
    void writeAll(std::vector<ParameterWrite> writes, std::function<void(const std::vector<std::string> &failed)> done);
    /// Sends param_save and waits for its ack; prints "saved to flash" or
    /// why not, then calls `done` with whether it was saved.
    void saveToFlash(std::function<void(bool saved)> done);
    /// The end of a write: with every value verified and `save` asked,
    /// saves to flash; finishes with 0 when all went well, else 1. A save
    /// is skipped (and said so) when a value failed.
    void finishAfterWrites(const std::vector<std::string> &failed, bool save);

    BoardSession &session() { return m_board.session(); }
    ParameterClient &client() { return m_board.client(); }
    const QString &command() const { return m_command; }

private:
    BoardParameterSession m_board;
    QString m_command;
    QString m_port;
    std::function<void()> m_onConnected;
    bool m_finished = false;
};

/// Prints one line on stdout.
void printLine(const QString &line);
/// "reloki <command>: warning: <message>" on stderr.
void printWarning(const QString &command, const QString &message);

} // namespace reloki::cli
