#include "SqliteErrors.h"

#include <QSqlDatabase>
#include <QSqlDriver>
#include <QSqlError>
#include <QVariant>

#include <sqlite3.h>

namespace reloki {

namespace {

// SQLite's primary result codes (the low byte of an extended code).
constexpr int kSqliteReadOnly = 8;
constexpr int kSqliteIoError = 10;
constexpr int kSqliteCorrupt = 11;
constexpr int kSqliteFull = 13;
constexpr int kSqliteCantOpen = 14;
constexpr int kSqliteNotADatabase = 26;

// SQLite's own words for its result codes (sqlite3_errstr), for errors Qt
// reports without the code (a failed commit).
int sqliteCodeFromText(const QString &text)
{
    struct Known {
        const char *words;
        int code;
    };
    for (const Known &known : {Known{"database or disk is full", kSqliteFull}, Known{"disk I/O error", kSqliteIoError},
                               Known{"attempt to write a readonly database", kSqliteReadOnly},
                               Known{"unable to open database file", kSqliteCantOpen},
                               Known{"database disk image is malformed", kSqliteCorrupt},
                               Known{"file is not a database", kSqliteNotADatabase}}) {
        if (text.contains(QLatin1String(known.words)))
            return known.code;
    }
    return 0;
}

} // namespace

QString describeSqlError(const QString &nativeCode, const QString &text)
{
    bool ok = false;
    int code = nativeCode.toInt(&ok) & 0xff;
    if (!ok)
        code = sqliteCodeFromText(text);
    switch (code) {
    case kSqliteFull:
        return QStringLiteral("the disk is full (%1)").arg(text);
    case kSqliteIoError:
        return QStringLiteral("a disk write failed; the disk may be full or gone (%1)").arg(text);
    case kSqliteReadOnly:
        return QStringLiteral("the file became read-only (%1)").arg(text);
    case kSqliteCantOpen:
        return QStringLiteral("the file can no longer be opened (%1)").arg(text);
    case kSqliteCorrupt:
    case kSqliteNotADatabase:
        return QStringLiteral("the file was damaged by someone else (%1)").arg(text);
    default:
        break;
    }
    return text;
}

QString describeSqlError(const QSqlError &error)
{
    const QString text = error.databaseText().isEmpty() ? error.text() : error.databaseText();
    return describeSqlError(error.nativeErrorCode(), text);
}

// The last error of a connection written through SQLite's own API.
QString describeSqliteError(sqlite3 *db)
{
    return describeSqlError(QString::number(sqlite3_extended_errcode(db)), QString::fromUtf8(sqlite3_errmsg(db)));
}

// The QSQLITE driver's connection, for the statements written through
// SQLite's own API (Qt's documented way to reach it: QSqlDriver::handle).
sqlite3 *sqliteHandle(const QSqlDatabase &db)
{
    const QVariant handle = db.driver() ? db.driver()->handle() : QVariant();
    if (!handle.isValid() || qstrcmp(handle.typeName(), "sqlite3*") != 0)
        return nullptr;
    return *static_cast<sqlite3 *const *>(handle.constData());
}

} // namespace reloki
