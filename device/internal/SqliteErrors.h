#pragma once

// SQLite's errors in words a user can act on (a full disk, a file gone
// read-only or damaged), whether Qt Sql or SQLite's own API reported them.

#include <QString>

class QSqlDatabase;
class QSqlError;
struct sqlite3;

namespace reloki {

/// The error's text, led by what it means for the file when its code (the
/// native code, else SQLite's own words in `text`) says so.
QString describeSqlError(const QString &nativeCode, const QString &text);
QString describeSqlError(const QSqlError &error);
/// The last error of a connection written through SQLite's own API.
QString describeSqliteError(sqlite3 *db);
/// The QSQLITE driver's connection, for the statements written through
/// SQLite's own API (Qt's documented way to reach it: QSqlDriver::handle);
/// null for another driver.
sqlite3 *sqliteHandle(const QSqlDatabase &db);

} // namespace reloki
