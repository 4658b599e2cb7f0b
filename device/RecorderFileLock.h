#pragma once

#include <QString>

#include <memory>
#include <optional>
#include <variant>

#include <sys/types.h>

namespace reloki {

/// The lock a recorder holds on its file for the whole recording: one
/// recorder per file, in this process or any other. An flock(2) lock on a
/// descriptor of its own, apart from SQLite's POSIX locks (which the
/// readers beside a recording take too). The descriptor stays open until
/// the lock is destroyed: destroy it only once SQLite has closed the file,
/// since closing any descriptor of a file drops the process's POSIX locks
/// on it.
class RecorderFileLock {
public:
    RecorderFileLock(const RecorderFileLock &) = delete;
    RecorderFileLock &operator=(const RecorderFileLock &) = delete;
    ~RecorderFileLock();

    /// Locks the existing regular file at `path` (a symlink's target);
    /// else why not, naming the file and, when another recorder has it,
    /// the process ("FILE is being recorded by process 1234 (reloki)").
    static std::variant<std::unique_ptr<RecorderFileLock>, QString> lockExisting(const QString &path);
    /// Creates the file at `path` (it must not exist) and locks it; else
    /// why not, in the system's words ("Permission denied").
    static std::variant<std::unique_ptr<RecorderFileLock>, QString> createNew(const QString &path);

    /// Nullopt while `path` still names the locked file; else what became
    /// of it: removed (or its folder gone), or replaced by another file.
    std::optional<QString> lostFile(const QString &path) const;

private:
    RecorderFileLock(int fd, dev_t device, ino_t inode) : m_fd(fd), m_device(device), m_inode(inode) {}
    static std::variant<std::unique_ptr<RecorderFileLock>, QString> lock(int fd, const QString &path);

    int m_fd = -1;
    dev_t m_device = 0;
    ino_t m_inode = 0;
};

/// The process other than this one that holds a lock of `kind` ("FLOCK"
/// for a recorder's, "POSIX" for SQLite's) on the file at `path`, as
/// "process 1234 (reloki)"; nullopt when /proc/locks names none (another
/// PID namespace, or no such lock).
std::optional<QString> fileLockHolder(const QString &path, const char *kind);

} // namespace reloki
