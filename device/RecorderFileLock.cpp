#include "RecorderFileLock.h"

#include <QFile>
#include <QRegularExpression>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

namespace reloki {

namespace {

QString systemError(int error) { return QString::fromLocal8Bit(std::strerror(error)); }

// "process 1234 (reloki)": its name from /proc/PID/comm when readable.
QString describeProcess(qint64 pid)
{
    QFile comm(QStringLiteral("/proc/%1/comm").arg(pid));
    const QString name = comm.open(QIODevice::ReadOnly) ? QString::fromUtf8(comm.readAll()).trimmed() : QString();
    return name.isEmpty() ? QStringLiteral("process %1").arg(pid)
                          : QStringLiteral("process %1 (%2)").arg(pid).arg(name);
}

} // namespace

RecorderFileLock::~RecorderFileLock()
{
    if (m_fd >= 0)
        ::close(m_fd);
}

std::variant<std::unique_ptr<RecorderFileLock>, QString> RecorderFileLock::lockExisting(const QString &path)
{
    const int fd = ::open(QFile::encodeName(path).constData(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0)
        return QStringLiteral("%1 cannot be opened (%2)").arg(path, systemError(errno));
    return lock(fd, path);
}

std::variant<std::unique_ptr<RecorderFileLock>, QString> RecorderFileLock::createNew(const QString &path)
{
    // O_EXCL claims the name atomically; the error is the user's words.
    const int fd = ::open(QFile::encodeName(path).constData(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0)
        return systemError(errno);
    return lock(fd, path);
}

std::variant<std::unique_ptr<RecorderFileLock>, QString> RecorderFileLock::lock(int fd, const QString &path)
{
    struct stat held {};
    if (::fstat(fd, &held) != 0 || !S_ISREG(held.st_mode)) {
        ::close(fd);
        return QStringLiteral("%1 is not a regular file").arg(path);
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        const int error = errno;
        ::close(fd);
        if (error != EWOULDBLOCK)
            return QStringLiteral("%1 cannot be locked (%2)").arg(path, systemError(error));
        return QStringLiteral("%1 is being recorded by %2")
            .arg(path, fileLockHolder(path, "FLOCK").value_or(QStringLiteral("another process")));
    }
    return std::unique_ptr<RecorderFileLock>(new RecorderFileLock(fd, held.st_dev, held.st_ino));
}

std::optional<QString> RecorderFileLock::lostFile(const QString &path) const
{
    // SQLite goes on writing to a file that was deleted or whose folder went
    // away (the inode lives on), or to the old file when another took its name.
    struct stat held {};
    struct stat named {};
    if ((::fstat(m_fd, &held) == 0 && held.st_nlink == 0) || ::stat(QFile::encodeName(path).constData(), &named) != 0)
        return QStringLiteral("the file was removed or its folder vanished");
    if (named.st_dev != m_device || named.st_ino != m_inode)
        return QStringLiteral("the file was replaced: %1 now names another file").arg(path);
    return std::nullopt;
}

std::optional<QString> fileLockHolder(const QString &path, const char *kind)
{
    struct stat file {};
    if (::stat(QFile::encodeName(path).constData(), &file) != 0)
        return std::nullopt;
    QFile locks(QStringLiteral("/proc/locks"));
    if (!locks.open(QIODevice::ReadOnly))
        return std::nullopt;
    // "1: FLOCK  ADVISORY  WRITE 1234 08:01:5678 0 EOF" (device numbers in
    // hex); a waiter's line has "->" after the number and holds nothing.
    const QString identity = QStringLiteral("%1:%2:%3")
                                 .arg(major(file.st_dev), 2, 16, QLatin1Char('0'))
                                 .arg(minor(file.st_dev), 2, 16, QLatin1Char('0'))
                                 .arg(static_cast<qulonglong>(file.st_ino));
    const QLatin1String wanted(kind);
    const QRegularExpression whitespace(QStringLiteral("\\s+"));
    for (const QByteArray &line : locks.readAll().split('\n')) {
        const QStringList fields = QString::fromLatin1(line).split(whitespace, Qt::SkipEmptyParts);
        if (fields.size() < 6 || fields[1] != wanted || fields[3] != QLatin1String("WRITE") ||
            fields[5].compare(identity, Qt::CaseInsensitive) != 0)
            continue;
        const qint64 pid = fields[4].toLongLong();
        // This process's own POSIX locks include those of its readers.
        if (pid > 0 && (wanted != QLatin1String("POSIX") || pid != ::getpid()))
            return describeProcess(pid);
    }
    return std::nullopt;
}

} // namespace reloki
