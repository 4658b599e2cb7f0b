#pragma once

// A session recording opened the way any reader opens it: a plain QSQLITE
// connection, for tests to look at what the recorder wrote.

#include "FrameDecoder.h"

#include <QFileInfo>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QString>
#include <QVariant>

#include <atomic>
#include <cstdint>
#include <span>

namespace reloki::test {

class RecordedFile {
public:
    explicit RecordedFile(const QString &path)
        : m_name(QStringLiteral("recorded-file-%1").arg(s_connections.fetch_add(1)))
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), m_name);
        db.setDatabaseName(path);
        // A missing file is not created by looking at it.
        m_opened = QFileInfo::exists(path) && db.open();
    }
    ~RecordedFile() { QSqlDatabase::removeDatabase(m_name); }
    RecordedFile(const RecordedFile &) = delete;
    RecordedFile &operator=(const RecordedFile &) = delete;

    bool opened() const { return m_opened; }
    /// The first column of the first row; invalid when there is none.
    QVariant value(const QString &sql) const
    {
        QSqlQuery q = query(sql);
        return q.next() ? q.value(0) : QVariant();
    }
    /// COUNT(*) FROM `what` ("frames WHERE type = 2").
    qint64 count(const QString &what) const
    {
        return value(QStringLiteral("SELECT COUNT(*) FROM ") + what).toLongLong();
    }
    QString meta(const char *key) const
    {
        return value(QStringLiteral("SELECT value FROM meta WHERE key = '%1'").arg(QLatin1String(key))).toString();
    }
    bool hasMeta(const char *key) const
    {
        return count(QStringLiteral("meta WHERE key = '%1'").arg(QLatin1String(key))) == 1;
    }
    QString integrity() const { return value(QStringLiteral("PRAGMA integrity_check")).toString(); }
    QSqlQuery query(const QString &sql) const
    {
        QSqlQuery q(QSqlDatabase::database(m_name));
        q.setForwardOnly(true);
        q.exec(sql);
        return q;
    }
    /// Frames whose bytes do not decode to exactly one frame of their row's type.
    qint64 undecodableFrames() const
    {
        qint64 bad = 0;
        for (QSqlQuery q = query(QStringLiteral("SELECT bytes, type FROM frames")); q.next();) {
            const QByteArray bytes = q.value(0).toByteArray();
            proto::FrameDecoder decoder;
            int frames = 0;
            int type = -1;
            decoder.feed(std::span(reinterpret_cast<const std::uint8_t *>(bytes.constData()),
                                   static_cast<std::size_t>(bytes.size())),
                         [&](proto::DecodedFrame &&frame) {
                             ++frames;
                             type = frame.type;
                         });
            bad += frames != 1 || type != q.value(1).toInt();
        }
        return bad;
    }

private:
    static inline std::atomic<int> s_connections{0};
    QString m_name;
    bool m_opened = false;
};

} // namespace reloki::test
