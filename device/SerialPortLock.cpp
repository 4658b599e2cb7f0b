#include "SerialPortLock.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>

namespace reloki {

namespace {

/// QSerialPort's lock folders on Linux, in its order: the first that is
/// readable and writable is the one used.
constexpr const char *kLockFolders[] = {"/var/lock", "/etc/locks", "/var/spool/locks",  "/var/spool/uucp",
                                        "/tmp",      "/var/tmp",   "/var/lock/lockdev", "/run/lock"};

QString lockFolder()
{
    for (const char *folder : kLockFolders) {
        const QFileInfo info(QString::fromLatin1(folder));
        if (info.isDir() && info.isReadable() && info.isWritable())
            return info.filePath();
    }
    return {};
}

/// Whether process `pid` has `devicePath` open (through /proc/PID/fd).
bool processHoldsDevice(qint64 pid, const QString &devicePath)
{
    const QString target = QFileInfo(devicePath).canonicalFilePath();
    const QDir fds(QStringLiteral("/proc/%1/fd").arg(pid));
    const QStringList entries = fds.entryList(QDir::AllEntries | QDir::System | QDir::NoDotAndDotDot);
    for (const QString &fd : entries) {
        const QString link = QFileInfo(fds.filePath(fd)).symLinkTarget();
        if (!link.isEmpty() && (link == devicePath || link == target))
            return true;
    }
    return false;
}

} // namespace

QString SerialPortLock::describe() const
{
    if (pid <= 0)
        return QStringLiteral("the lock file %1 cannot be read; remove it if no program uses the port").arg(lockFile);
    const QString who = program.isEmpty() ? QStringLiteral("process %1").arg(pid)
                                          : QStringLiteral("process %1 (%2)").arg(pid).arg(program);
    if (holdsPort)
        return QStringLiteral("%1 has the port open (lock file %2)").arg(who, lockFile);
    if (running)
        return QStringLiteral("the lock file %1 names %2, which does not have the port open: most likely the file "
                              "of a program that was killed, its process id since given to another; remove the file")
            .arg(lockFile, who);
    return QStringLiteral("the lock file %1 names %2, which is not running; remove the file").arg(lockFile, who);
}

std::optional<SerialPortLock> serialPortLock(const QString &systemPath)
{
    const QString folder = lockFolder();
    if (folder.isEmpty())
        return std::nullopt;
    QString name = systemPath;
    if (name.startsWith(QLatin1String("/dev/")))
        name = name.mid(5);
    name.replace(QLatin1Char('/'), QLatin1Char('_'));
    SerialPortLock lock;
    lock.lockFile = folder + QStringLiteral("/LCK..") + name;
    QFile file(lock.lockFile);
    if (!file.exists())
        return std::nullopt;
    if (file.open(QIODevice::ReadOnly)) {
        // QLockFile's format: the process id, the program name, the host name.
        const QList<QByteArray> lines = file.read(4096).split('\n');
        bool ok = false;
        const qint64 pid = lines.value(0).trimmed().toLongLong(&ok);
        if (ok && pid > 0) {
            lock.pid = pid;
            lock.program = QString::fromUtf8(lines.value(1).trimmed());
            lock.running = QFileInfo::exists(QStringLiteral("/proc/%1").arg(pid));
            lock.holdsPort = lock.running && processHoldsDevice(pid, systemPath);
        }
    }
    return lock;
}

} // namespace reloki
