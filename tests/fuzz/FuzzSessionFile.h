#pragma once

// The fuzzer's bytes as a session recording on disk, for the targets that
// open one (fuzz_session_reader, fuzz_replay_pacing).

#include <QCoreApplication>
#include <QFile>
#include <QString>
#include <QTemporaryDir>

#include <cstddef>
#include <cstdint>
#include <cstdlib>

namespace reloki::fuzz {

/// The file every input is written to; set by initializeSessionFile().
inline QString &sessionFilePath()
{
    static QString path;
    return path;
}

/// From LLVMFuzzerInitialize: the application the SQL driver plugin needs,
/// and a temporary folder for the file.
inline void initializeSessionFile(int *argc, char ***argv)
{
    static QCoreApplication app(*argc, *argv);
    static QTemporaryDir dir;
    if (!dir.isValid())
        std::abort();
    sessionFilePath() = dir.filePath(QStringLiteral("fuzz.db"));
}

/// A fresh file holding the bytes, without the write-ahead log an earlier
/// input's database may have left beside it.
inline void writeSessionFile(const std::uint8_t *data, std::size_t size)
{
    const QString &path = sessionFilePath();
    for (const QString &suffix :
         {QString(), QStringLiteral("-wal"), QStringLiteral("-shm"), QStringLiteral("-journal")})
        QFile::remove(path + suffix);
    QFile file(path);
    if (!file.open(QIODevice::WriteOnly) ||
        file.write(reinterpret_cast<const char *>(data), static_cast<qint64>(size)) != static_cast<qint64>(size))
        std::abort();
}

} // namespace reloki::fuzz
