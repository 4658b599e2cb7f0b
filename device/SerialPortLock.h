#pragma once

#include <QString>

#include <optional>

namespace reloki {

/// Who the lock file of a serial port names. QSerialPort takes a UUCP-style
/// lock (LCK..<name> in the first writable lock folder) when it opens a
/// port and fails with "Permission error while locking the device" while
/// the file names a live process of the same program name. That is another
/// program that has the port open, or a lock left by a program that was
/// killed whose process id a live process of that name now has: then
/// nobody can open the port until the file is removed.
struct SerialPortLock {
    QString lockFile;       ///< e.g. /var/lock/LCK..ttyACM0
    qint64 pid = 0;         ///< as the file names it; 0 when unreadable
    QString program;        ///< as the file names it
    bool running = false;   ///< a process with that id runs now
    bool holdsPort = false; ///< that process has the port open

    /// One sentence for the user: who holds the port, or which file to
    /// remove.
    QString describe() const;
};

/// The lock file of the port at `systemPath` (/dev/ttyACM0), when there
/// is one; where QSerialPort looks for it.
std::optional<SerialPortLock> serialPortLock(const QString &systemPath);

} // namespace reloki
