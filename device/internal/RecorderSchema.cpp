#include "RecorderSchema.h"

#include "SessionSchema.h"
#include "SqliteErrors.h"

#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

namespace reloki {

std::optional<QString> startWriteAheadLog(QSqlDatabase &db, int maxPageCount)
{
    QSqlQuery pragma(db);
    // WAL: a commit appends to the log and never rewrites committed pages,
    // so a crash mid-batch loses only that batch. NORMAL syncs at
    // checkpoints, not at every commit: a killed process loses nothing
    // committed, a power cut at most the batches since the last checkpoint.
    if (!pragma.exec(QStringLiteral("PRAGMA journal_mode=WAL")) || !pragma.next())
        return describeSqlError(pragma.lastError());
    const QString journalMode = pragma.value(0).toString();
    if (journalMode.compare(QLatin1String("wal"), Qt::CaseInsensitive) != 0)
        return QStringLiteral("the file system does not allow a write-ahead log (journal mode %1)").arg(journalMode);
    pragma.finish();
    if (!pragma.exec(QStringLiteral("PRAGMA synchronous=NORMAL")))
        return describeSqlError(pragma.lastError());
    if (maxPageCount > 0 && !pragma.exec(QStringLiteral("PRAGMA max_page_count=%1").arg(maxPageCount)))
        return describeSqlError(pragma.lastError());
    return std::nullopt;
}

std::optional<QString> createSchema(QSqlDatabase &db)
{
    for (const char *statement : session::kCreateStatements) {
        QSqlQuery create(db);
        if (!create.exec(QString::fromLatin1(statement)))
            return describeSqlError(create.lastError());
    }
    return std::nullopt;
}

std::optional<QString> continueSchema(QSqlDatabase &db, std::int64_t &nextFrameId, int &slotOffset)
{
    QSqlQuery query(db);
    if (!query.exec(
            QStringLiteral("SELECT value FROM meta WHERE key = '%1'").arg(QLatin1String(session::kMetaSchemaVersion))))
        return QStringLiteral("it is not a session recording (%1)").arg(describeSqlError(query.lastError()));
    if (!query.next())
        return QStringLiteral("it is not a session recording (no schema_version)");
    const QString version = query.value(0).toString();
    query.finish();
    if (version == QLatin1String("2")) {
        // Version 3 only adds swarm_poses: a version-2 file continues as one.
        if (!query.exec(QString::fromLatin1(session::kCreateSwarmPoses)) ||
            !query.exec(QStringLiteral("UPDATE meta SET value = '%1' WHERE key = '%2'")
                            .arg(session::kSchemaVersion)
                            .arg(QLatin1String(session::kMetaSchemaVersion))))
            return describeSqlError(query.lastError());
    } else if (version != QString::number(session::kSchemaVersion)) {
        return QStringLiteral("it has schema version %1 and this station writes version %2")
            .arg(version)
            .arg(session::kSchemaVersion);
    }
    if (!query.exec(QStringLiteral("SELECT (SELECT COALESCE(MAX(id), 0) FROM frames), "
                                   "MAX((SELECT COALESCE(MAX(slot), -1) FROM boards), "
                                   "(SELECT COALESCE(MAX(slot), -1) FROM frames), "
                                   "(SELECT COALESCE(MAX(slot), -1) FROM markers))")) ||
        !query.next())
        return describeSqlError(query.lastError());
    nextFrameId = query.value(0).toLongLong() + 1;
    slotOffset = query.value(1).toInt() + 1;
    query.finish();
    // Recording again: complete only once this run closes it.
    if (!query.exec(QStringLiteral("DELETE FROM meta WHERE key IN ('%1', '%2')")
                        .arg(QLatin1String(session::kMetaClosedUtc), QLatin1String(session::kMetaStopReason))))
        return describeSqlError(query.lastError());
    return std::nullopt;
}

// rpp_measurements' columns: frame_id, then a<n>_i ... a<n>_rx_power_dbm
// for each antenna.
std::vector<std::string> rppMeasurementColumns()
{
    std::vector<std::string> columns{"frame_id"};
    for (int n = 0; n < 4; ++n)
        for (const char *name : session::kAntennaColumns)
            columns.push_back("a" + std::to_string(n) + "_" + name);
    return columns;
}

} // namespace reloki
