#include "SessionReader.h"

#include "Angles.h"
#include "BoardInfo.h"
#include "Direction.h"
#include "Messages.h"
#include "RecorderFileLock.h"
#include "SessionSchema.h"

#include <QFile>
#include <QFileInfo>
#include <QSqlError>
#include <QStringList>
#include <QVariant>

#include <atomic>
#include <cmath>
#include <tuple>
#include <set>

namespace reloki {

namespace {

constexpr qint64 kSqliteHeaderBytes = 100;
constexpr char kSqliteMagic[] = "SQLite format 3"; // then a NUL: 16 bytes

std::optional<double> optionalReal(const QVariant &value)
{
    if (value.isNull())
        return std::nullopt;
    return value.toDouble();
}

std::optional<int> optionalInt(const QVariant &value)
{
    if (value.isNull())
        return std::nullopt;
    return value.toInt();
}

std::string text(const QVariant &value) { return value.toString().toStdString(); }

std::uint32_t bigEndian32(const QByteArray &bytes, qsizetype at)
{
    return static_cast<std::uint32_t>(static_cast<std::uint8_t>(bytes[at])) << 24 |
           static_cast<std::uint32_t>(static_cast<std::uint8_t>(bytes[at + 1])) << 16 |
           static_cast<std::uint32_t>(static_cast<std::uint8_t>(bytes[at + 2])) << 8 |
           static_cast<std::uint32_t>(static_cast<std::uint8_t>(bytes[at + 3]));
}

struct ExpectedTable {
    QString name;
    QStringList columns;
};

// The tables and columns a file of this schema version holds, read from an
// in-memory database built from the very statements its writer ran, so there
// is one definition.
template <std::size_t N>
std::vector<ExpectedTable> tablesCreatedBy(const std::array<const char *, N> &statements, const QString &connection)
{
    std::vector<ExpectedTable> result;
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection);
        db.setDatabaseName(QStringLiteral(":memory:"));
        if (db.open()) {
            QSqlQuery query(db);
            for (const char *statement : statements)
                query.exec(QString::fromLatin1(statement));
            query.exec(QStringLiteral("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY rowid"));
            while (query.next())
                result.push_back({query.value(0).toString(), {}});
            for (ExpectedTable &table : result) {
                query.exec(QStringLiteral("PRAGMA table_info(%1)").arg(table.name));
                while (query.next())
                    table.columns.append(query.value(1).toString());
            }
        }
        db.close();
    }
    QSqlDatabase::removeDatabase(connection);
    return result;
}

const std::vector<ExpectedTable> &expectedTables(int schemaVersion)
{
    static const std::vector<ExpectedTable> version1 =
        tablesCreatedBy(session::kCreateStatementsV1, QStringLiteral("reloki.session-schema-1"));
    static const std::vector<ExpectedTable> version2 =
        tablesCreatedBy(session::kCreateStatementsV2, QStringLiteral("reloki.session-schema-2"));
    static const std::vector<ExpectedTable> current =
        tablesCreatedBy(session::kCreateStatements, QStringLiteral("reloki.session-schema"));
    return schemaVersion == 1 ? version1 : schemaVersion == 2 ? version2 : current;
}

std::string typeName(int type)
{
    const auto code = static_cast<std::uint8_t>(type);
    if (type >= 0 && type <= 0xff && proto::isKnownMessageType(code))
        return std::string(proto::messageTypeName(code));
    return QStringLiteral("0x%1").arg(type, 2, 16, QLatin1Char('0')).toStdString();
}

// The board's own status in the station estimator's words where they meet.
std::string boardStatusName(proto::BoardBearingStatus status)
{
    static constexpr std::array<const char *, 4> kNames{"ok", "too_few_rows", "rank_deficient", "no_measurement"};
    const auto index = static_cast<std::size_t>(status);
    return index < kNames.size() ? kNames[index] : kNames.back();
}

const QString kFrameColumns = QStringLiteral("id, host_us, device_us, slot, type, seq, bytes");

SessionFrame frameOf(const QSqlQuery &query)
{
    return {query.value(0).toLongLong(),
            query.value(1).toLongLong(),
            query.value(2).toLongLong(),
            query.value(3).toInt(),
            static_cast<std::uint8_t>(query.value(4).toInt()),
            static_cast<std::uint16_t>(query.value(5).toInt()),
            query.value(6).toByteArray()};
}

SessionEstimate estimateOf(const NeighbourSample &sample, int fallbackBoardId, const char *source)
{
    SessionEstimate row;
    row.source = source;
    row.hostUs = sample.hostTimeUs;
    row.deviceUs = static_cast<qint64>(sample.deviceTimeUs);
    row.slot = sample.slot;
    row.boardId = sample.boardId != 0 ? sample.boardId : fallbackBoardId;
    row.neighbourId = sample.neighbourId;
    if (sample.twrOk)
        row.rangeM = sample.rangeM;
    return row;
}

void setBearing(SessionEstimate &row, bool twrOk, double azimuthRad, double elevationRad,
                const Eigen::Vector3d &position)
{
    row.azDeg = radToDeg(azimuthRad);
    row.elDeg = radToDeg(elevationRad);
    if (twrOk) {
        row.xM = position.x();
        row.yM = position.y();
        row.zM = position.z();
    }
}

} // namespace

std::string recordedBoardName(std::optional<int> boardId, int slot)
{
    if (boardId)
        return "board " + std::to_string(*boardId);
    return "the board in slot " + std::to_string(slot) + ", whose board_info was not recorded";
}

SessionEstimate stationEstimateOf(const NeighbourSample &sample, int boardId)
{
    SessionEstimate row = estimateOf(sample, boardId, "station");
    const BearingEstimate &station = sample.station;
    if (station.hasBearing())
        setBearing(row, sample.twrOk, station.azEl.azimuth, station.azEl.elevation, sample.position);
    row.mask = station.mask;
    row.status = std::string(bearingStatusName(station.status));
    return row;
}

SessionEstimate boardEstimateOf(const NeighbourSample &sample, int boardId)
{
    SessionEstimate row = estimateOf(sample, boardId, "board");
    if (sample.boardStatus == proto::BoardBearingStatus::Ok)
        setBearing(row, sample.twrOk, sample.boardAzimuthRad, sample.boardElevationRad,
                   sample.rangeM * directionFromAzEl(sample.boardAzimuthRad, sample.boardElevationRad));
    row.mask = sample.boardMask;
    row.status = boardStatusName(sample.boardStatus);
    return row;
}

SessionReader::SessionReader(QString path, QString connectionName, QSqlDatabase db)
    : m_path(std::move(path)), m_connectionName(std::move(connectionName)), m_db(db)
{}

SessionReader::~SessionReader()
{
    m_frameQuery.reset();
    m_slotFrameQuery.reset();
    m_db.close();
    m_db = QSqlDatabase();
    QSqlDatabase::removeDatabase(m_connectionName);
}

std::optional<Error> SessionReader::checkPath(const QString &path)
{
    const std::string name = path.toStdString();
    const QFileInfo info(path);
    if (!info.exists())
        return Error{name + ": no such file"};
    if (info.isDir())
        return Error{name + ": is a folder, not a session recording"};
    if (!info.isReadable())
        return Error{name + ": cannot be read (permission denied)"};
    return std::nullopt;
}

Result<std::unique_ptr<SessionReader>> SessionReader::open(const QString &path)
{
    if (std::optional<Error> problem = checkPath(path))
        return *problem;
    const std::string name = path.toStdString();
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly))
        return Error{name + ": cannot be read: " + file.errorString().toStdString()};
    const qint64 size = file.size();
    if (size == 0)
        return Error{name + ": the file is empty (0 bytes), not a session recording"};
    const QByteArray header = file.read(kSqliteHeaderBytes);
    file.close();
    if (header.size() < 16 || !header.startsWith(QByteArray(kSqliteMagic, sizeof kSqliteMagic)))
        return Error{name + ": not a session recording: the file is not an SQLite database"};
    if (header.size() < kSqliteHeaderBytes)
        return Error{name + ": truncated: " + std::to_string(size) + " bytes, less than an SQLite header"};
    // The header's page count is valid when its "version valid for" matches
    // the change counter. A write-ahead log beside the file may hold pages
    // a checkpoint had not yet copied, so only judge a file without one.
    const std::uint32_t pageSizeField =
        static_cast<std::uint32_t>(static_cast<std::uint8_t>(header[16])) << 8 | static_cast<std::uint8_t>(header[17]);
    const qint64 pageSize = pageSizeField == 1 ? 65536 : pageSizeField;
    const qint64 pageCount = bigEndian32(header, 28);
    const bool pageCountValid = bigEndian32(header, 24) == bigEndian32(header, 92);
    const QFileInfo wal(path + QStringLiteral("-wal"));
    if (pageCountValid && pageSize >= 512 && (!wal.exists() || wal.size() == 0) && pageCount * pageSize > size)
        return Error{name + ": truncated: the database has " + std::to_string(pageCount) + " pages of " +
                     std::to_string(pageSize) + " bytes (" + std::to_string(pageCount * pageSize) +
                     " bytes) but the file holds " + std::to_string(size)};

    static std::atomic<int> connections{0};
    const QString connectionName = QStringLiteral("reloki.session-reader.%1").arg(connections.fetch_add(1));
    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connectionName);
    db.setDatabaseName(path);
    db.setConnectOptions(QStringLiteral("QSQLITE_OPEN_READONLY;QSQLITE_BUSY_TIMEOUT=2000"));
    std::unique_ptr<SessionReader> reader(new SessionReader(path, connectionName, db));
    db = QSqlDatabase();
    if (!reader->m_db.open())
        return Error{name + ": cannot open: " + reader->m_db.lastError().text().toStdString()};
    if (std::optional<Error> problem = reader->validate())
        return *problem;
    return reader;
}

Error SessionReader::fileError(const std::string &problem) const
{
    return Error{m_path.toStdString() + ": " + problem};
}

std::optional<std::string> SessionReader::lockedBy(const QSqlError &error) const
{
    // SQLITE_BUSY and SQLITE_LOCKED: another connection holds a lock the
    // read waited for in vain (a writer in rollback-journal mode, or one
    // that took the file exclusively).
    constexpr int kSqliteBusy = 5;
    constexpr int kSqliteLocked = 6;
    const int code = error.nativeErrorCode().toInt() & 0xff;
    if (code != kSqliteBusy && code != kSqliteLocked &&
        !error.databaseText().contains(QLatin1String("database is locked")))
        return std::nullopt;
    return "the file is locked by " +
           fileLockHolder(m_path, "POSIX").value_or(QStringLiteral("another program")).toStdString() + " (" +
           error.databaseText().toStdString() + ")";
}

Error SessionReader::queryError(const QString &what, const QSqlQuery &query) const
{
    const QSqlError error = query.lastError();
    if (const std::optional<std::string> locked = lockedBy(error))
        return fileError("cannot read " + what.toStdString() + ": " + *locked);
    const QString cause = error.databaseText().isEmpty() ? error.text() : error.databaseText();
    return fileError("cannot read " + what.toStdString() + ": " + cause.toStdString() +
                     " (the file is damaged or truncated)");
}

std::optional<Error> SessionReader::validate()
{
    QSqlQuery query(m_db);
    if (!query.exec(QStringLiteral("SELECT name FROM sqlite_master WHERE type = 'table'"))) {
        const QSqlError error = query.lastError();
        if (const std::optional<std::string> locked = lockedBy(error))
            return fileError("cannot be read now: " + *locked);
        return fileError("not a readable SQLite database: " +
                         (error.databaseText().isEmpty() ? error.text() : error.databaseText()).toStdString());
    }
    std::set<QString> present;
    while (query.next())
        present.insert(query.value(0).toString());
    if (query.lastError().isValid())
        return queryError(QStringLiteral("its table list"), query);

    // The version first: a newer schema may have other tables.
    if (present.contains(QStringLiteral("meta"))) {
        QSqlQuery version(m_db);
        version.prepare(QStringLiteral("SELECT value FROM meta WHERE key = ?"));
        version.addBindValue(QString::fromLatin1(session::kMetaSchemaVersion));
        // A meta table without key/value columns is a foreign one: the
        // column check below names what it lacks.
        if (version.exec() && version.next()) {
            bool ok = false;
            const QString value = version.value(0).toString();
            m_schemaVersion = value.toInt(&ok);
            if (!ok)
                return fileError("its schema_version '" + value.toStdString() + "' is not a number");
            if (m_schemaVersion < session::kOldestReadableSchemaVersion || m_schemaVersion > session::kSchemaVersion)
                return fileError("session schema version " + std::to_string(m_schemaVersion) +
                                 "; this station reads versions " +
                                 std::to_string(session::kOldestReadableSchemaVersion) + " to " +
                                 std::to_string(session::kSchemaVersion));
        }
    }

    QStringList missingTables;
    QStringList missingColumns;
    for (const ExpectedTable &table : expectedTables(m_schemaVersion)) {
        if (!present.contains(table.name)) {
            missingTables.append(table.name);
            continue;
        }
        if (!query.exec(QStringLiteral("PRAGMA table_info(%1)").arg(table.name)))
            return queryError(QStringLiteral("the columns of ") + table.name, query);
        QStringList columns;
        while (query.next())
            columns.append(query.value(1).toString());
        for (const QString &column : table.columns)
            if (!columns.contains(column))
                missingColumns.append(table.name + QLatin1Char('.') + column);
    }
    if (!missingTables.isEmpty()) {
        QStringList found(present.begin(), present.end());
        return fileError("not a ReLoki session recording: it lacks the table" +
                         std::string(missingTables.size() > 1 ? "s " : " ") +
                         missingTables.join(QStringLiteral(", ")).toStdString() +
                         (found.isEmpty() ? std::string(" (it has no tables)")
                                          : " (it has " + found.join(QStringLiteral(", ")).toStdString() + ")"));
    }
    if (!missingColumns.isEmpty())
        return fileError(
            "not a schema-" + std::to_string(m_schemaVersion == 0 ? session::kSchemaVersion : m_schemaVersion) +
            " session recording: it lacks the column" + std::string(missingColumns.size() > 1 ? "s " : " ") +
            missingColumns.join(QStringLiteral(", ")).toStdString());
    if (m_schemaVersion == 0)
        return fileError("its meta table has no schema_version: not a finished session recording header");

    // Bounded before anything is read per board (a replay opens a board
    // session for each).
    if (!query.exec(QStringLiteral("SELECT COUNT(*), MAX(slot) FROM boards")) || !query.next())
        return queryError(QStringLiteral("boards"), query);
    const qint64 boards = query.value(0).toLongLong();
    const qint64 lastSlot = query.value(1).toLongLong();
    if (boards > session::kMaxBoards || lastSlot >= session::kMaxBoards)
        return fileError("it has " + std::to_string(boards) + " boards (slots up to " + std::to_string(lastSlot) +
                         "); a recording holds at most " + std::to_string(session::kMaxBoards) + " (slots 0 to " +
                         std::to_string(session::kMaxBoards - 1) + ")");
    return std::nullopt;
}

std::optional<Error> SessionReader::streamRows(const QString &sql, const QVariantList &values, const QString &what,
                                               const std::function<bool(const QSqlQuery &)> &row)
{
    QSqlQuery query(m_db);
    query.setForwardOnly(true);
    if (!query.prepare(sql))
        return queryError(what, query);
    for (const QVariant &value : values)
        query.addBindValue(value);
    if (!query.exec())
        return queryError(what, query);
    while (query.next())
        if (!row(query))
            return std::nullopt;
    if (query.lastError().isValid())
        return queryError(what, query);
    return std::nullopt;
}

Result<std::vector<SessionBoard>> SessionReader::boards()
{
    std::vector<SessionBoard> boards;
    if (std::optional<Error> error = streamRows(
            QStringLiteral("SELECT slot, board_id, usb_serial, link, first_host_us FROM boards ORDER BY slot"), {},
            QStringLiteral("boards"), [&](const QSqlQuery &query) {
                boards.push_back({query.value(0).toInt(), optionalInt(query.value(1)), query.value(2).toString(),
                                  query.value(3).toString(), query.value(4).toLongLong()});
                return true;
            }))
        return *error;
    return boards;
}

Result<std::optional<std::pair<qint64, qint64>>> SessionReader::frameTimeRange()
{
    QSqlQuery query(m_db);
    if (!query.exec(QStringLiteral("SELECT MIN(host_us), MAX(host_us) FROM frames")) || !query.next())
        return queryError(QStringLiteral("frames"), query);
    const QVariant first = query.value(0);
    const QVariant last = query.value(1);
    if (first.isNull() && last.isNull())
        return std::optional<std::pair<qint64, qint64>>{};
    // A damaged time index can answer a last time before the first, or none.
    const auto isTime = [](const QVariant &value) { return !value.isNull() && value.typeId() == QMetaType::LongLong; };
    if (!isTime(first) || !isTime(last) || last.toLongLong() < first.toLongLong())
        return fileError("the frames' host times are damaged (first " + first.toString().left(40).toStdString() +
                         ", last " + last.toString().left(40).toStdString() + ")");
    return std::optional(std::pair(first.toLongLong(), last.toLongLong()));
}

Result<SessionSummary> SessionReader::summary()
{
    SessionSummary summary;
    summary.schemaVersion = m_schemaVersion;
    if (std::optional<Error> error = streamRows(QStringLiteral("SELECT key, value FROM meta"), {},
                                                QStringLiteral("meta"), [&](const QSqlQuery &query) {
                                                    const QString key = query.value(0).toString();
                                                    const QString value = query.value(1).toString();
                                                    if (key == QLatin1String(session::kMetaApplication))
                                                        summary.application = value;
                                                    else if (key == QLatin1String(session::kMetaCreatedUtc))
                                                        summary.createdUtc = value;
                                                    else if (key == QLatin1String(session::kMetaClosedUtc))
                                                        summary.closedUtc = value;
                                                    else if (key == QLatin1String(session::kMetaStopReason))
                                                        summary.stopReason = value;
                                                    return true;
                                                }))
        return *error;

    Result<std::vector<SessionBoard>> boards = this->boards();
    if (!boards)
        return Error{boards.error()};
    summary.boards = std::move(boards).value();

    // Row counts grouped by a key, or in total (a query of one row).
    auto count = [&](const QString &table, const QString &key, std::map<std::string, qint64> *byKey,
                     qint64 &total) -> std::optional<Error> {
        const QString sql = key.isEmpty() ? QStringLiteral("SELECT '', COUNT(*) FROM %1").arg(table)
                                          : QStringLiteral("SELECT %2, COUNT(*) FROM %1 GROUP BY %2").arg(table, key);
        return streamRows(sql, {}, table, [&](const QSqlQuery &query) {
            const qint64 rows = query.value(1).toLongLong();
            total += rows;
            if (byKey)
                (*byKey)[key == QLatin1String("type") ? typeName(query.value(0).toInt()) : text(query.value(0))] +=
                    rows;
            return true;
        });
    };
    const QString none;
    for (auto [table, key, byKey, total] :
         {std::tuple{QStringLiteral("frames"), QStringLiteral("type"), &summary.framesByType, &summary.frames},
          std::tuple{QStringLiteral("estimates"), QStringLiteral("source"), &summary.estimatesBySource,
                     &summary.estimates},
          std::tuple{QStringLiteral("markers"), QStringLiteral("kind"), &summary.markersByKind, &summary.markers},
          std::tuple{QStringLiteral("measurements"), none, static_cast<std::map<std::string, qint64> *>(nullptr),
                     &summary.measurements},
          std::tuple{QStringLiteral("board_info"), none, static_cast<std::map<std::string, qint64> *>(nullptr),
                     &summary.boardInfoSnapshots},
          std::tuple{QStringLiteral("parameters"), none, static_cast<std::map<std::string, qint64> *>(nullptr),
                     &summary.parameterSnapshots}})
        if (std::optional<Error> error = count(table, key, byKey, *total))
            return *error;

    Result<std::optional<std::pair<qint64, qint64>>> range = frameTimeRange();
    if (!range)
        return Error{range.error()};
    if (*range) {
        summary.firstHostUs = (*range)->first;
        summary.lastHostUs = (*range)->second;
        // In doubles: a damaged file's times may be any 64-bit values, and
        // their difference would overflow.
        summary.durationS = (static_cast<double>(summary.lastHostUs) - static_cast<double>(summary.firstHostUs)) / 1e6;
    }
    return summary;
}

Result<std::vector<SessionFrame>> SessionReader::readFrames(FramePosition after, int maxFrames, std::optional<int> slot)
{
    // Prepared once: a replay reads a chunk every few milliseconds.
    std::optional<QSqlQuery> &query = slot ? m_slotFrameQuery : m_frameQuery;
    if (!query) {
        query.emplace(m_db);
        query->setForwardOnly(true);
        const QString select =
            QStringLiteral("SELECT %1 FROM frames WHERE (host_us, id) > (?, ?)%2 ORDER BY host_us, id LIMIT ?")
                .arg(kFrameColumns, slot ? QStringLiteral(" AND slot = ?") : QString());
        if (!query->prepare(select)) {
            const Error error = queryError(QStringLiteral("frames"), *query);
            query.reset();
            return error;
        }
    }
    int column = 0;
    query->bindValue(column++, after.hostUs);
    query->bindValue(column++, after.id);
    if (slot)
        query->bindValue(column++, *slot);
    query->bindValue(column, maxFrames);
    if (!query->exec())
        return queryError(QStringLiteral("frames"), *query);
    std::vector<SessionFrame> frames;
    frames.reserve(static_cast<std::size_t>(std::max(0, maxFrames)));
    while (query->next()) {
        // SQLite orders values by type before value: a host time stored as
        // text or a real sorts apart from the integers, and reading on from
        // it would go back in time and read the same frames again.
        if (const QVariant hostUs = query->value(1); hostUs.isNull() || hostUs.typeId() != QMetaType::LongLong) {
            const qint64 id = query->value(0).toLongLong();
            query->finish();
            return fileError("frame " + std::to_string(id) + " has a host time that is not an integer (" +
                             hostUs.toString().left(40).toStdString() + "): the file is damaged");
        }
        frames.push_back(frameOf(*query));
    }
    const bool failed = query->lastError().isValid();
    const Error error = failed ? queryError(QStringLiteral("frames"), *query) : Error{};
    query->finish();
    if (failed)
        return error;
    return frames;
}

Result<std::vector<SessionFrame>> SessionReader::framesOfTypes(const std::vector<std::uint8_t> &types)
{
    QStringList codes;
    for (const std::uint8_t type : types)
        codes.append(QString::number(type));
    std::vector<SessionFrame> frames;
    if (std::optional<Error> error =
            streamRows(QStringLiteral("SELECT %1 FROM frames WHERE type IN (%2) ORDER BY host_us, id")
                           .arg(kFrameColumns, codes.join(QLatin1Char(','))),
                       {}, QStringLiteral("frames"), [&](const QSqlQuery &query) {
                           frames.push_back(frameOf(query));
                           return true;
                       }))
        return *error;
    return frames;
}

std::optional<Error> SessionReader::forEachEstimate(const std::function<bool(const SessionEstimate &)> &visit,
                                                    std::optional<std::string> source)
{
    // Driven by the frames' time index: rows come in the order a replay
    // delivers their frames, with no sort of the whole table.
    const QString sql =
        QStringLiteral("SELECT e.frame_id, e.source, e.host_us, e.device_us, e.slot, e.board_id,"
                       " e.neighbour_id, e.range_m, e.x_m, e.y_m, e.z_m, e.az_deg, e.el_deg, e.mask, e.status"
                       " FROM frames f JOIN estimates e ON e.frame_id = f.id%1"
                       " ORDER BY f.host_us, f.id, e.source")
            .arg(source ? QStringLiteral(" AND e.source = ?") : QString());
    QVariantList values;
    if (source)
        values.append(QString::fromStdString(*source));
    SessionEstimate row;
    return streamRows(sql, values, QStringLiteral("estimates"), [&](const QSqlQuery &query) {
        row.frameId = query.value(0).toLongLong();
        row.source = text(query.value(1));
        row.hostUs = query.value(2).toLongLong();
        row.deviceUs = query.value(3).toLongLong();
        row.slot = query.value(4).toInt();
        row.boardId = query.value(5).toInt();
        row.neighbourId = query.value(6).toInt();
        row.rangeM = optionalReal(query.value(7));
        row.xM = optionalReal(query.value(8));
        row.yM = optionalReal(query.value(9));
        row.zM = optionalReal(query.value(10));
        row.azDeg = optionalReal(query.value(11));
        row.elDeg = optionalReal(query.value(12));
        row.mask = query.value(13).toInt();
        row.status = text(query.value(14));
        return visit(row);
    });
}

std::optional<Error> SessionReader::forEachMeasurement(const std::function<bool(const SessionMeasurement &)> &visit)
{
    // Version 1 has a row per antenna, and one RPP is complete when the frame
    // changes; version 2 has a row per RPP with antenna n in the a<n>_ columns.
    constexpr int kFirstAntennaColumn = 7;
    constexpr int kAntennaColumns = static_cast<int>(session::kAntennaColumns.size());
    const bool rowPerAntenna = m_schemaVersion == 1;
    QString antennaColumns;
    for (int n = 0; n < (rowPerAntenna ? 1 : 4); ++n) {
        const QString prefix = rowPerAntenna ? QStringLiteral("m.") : QStringLiteral("m.a%1_").arg(n);
        for (const char *name : session::kAntennaColumns)
            antennaColumns += QStringLiteral(", ") + prefix + QLatin1String(name);
    }
    const QString sql =
        QStringLiteral("SELECT m.frame_id, f.host_us, f.device_us, f.slot, e.board_id, e.neighbour_id, e.range_m%1"
                       " FROM frames f JOIN %2 m ON m.frame_id = f.id"
                       " LEFT JOIN estimates e ON e.frame_id = f.id AND e.source = 'board'"
                       " ORDER BY f.host_us, f.id%3")
            .arg(antennaColumns, rowPerAntenna ? QStringLiteral("measurements") : QStringLiteral("rpp_measurements"),
                 rowPerAntenna ? QStringLiteral(", m.antenna") : QString());
    std::optional<SessionMeasurement> current;
    bool stopped = false;
    std::optional<Error> error = streamRows(sql, {}, QStringLiteral("measurements"), [&](const QSqlQuery &query) {
        const qint64 frameId = query.value(0).toLongLong();
        if (current && current->frameId != frameId) {
            stopped = !visit(*current);
            current.reset();
            if (stopped)
                return false;
        }
        if (!current) {
            current.emplace();
            current->frameId = frameId;
            current->hostUs = query.value(1).toLongLong();
            current->deviceUs = query.value(2).toLongLong();
            current->slot = query.value(3).toInt();
            current->boardId = optionalInt(query.value(4));
            current->neighbourId = optionalInt(query.value(5));
            current->rangeM = optionalReal(query.value(6));
        }
        for (int n = 0; n < (rowPerAntenna ? 1 : 4); ++n) {
            const int at = kFirstAntennaColumn + n * kAntennaColumns;
            current->antennas.push_back({query.value(at).toInt(), query.value(at + 1).toInt(),
                                         optionalReal(query.value(at + 2)), optionalReal(query.value(at + 3)),
                                         query.value(at + 4).toInt(), optionalReal(query.value(at + 5)),
                                         optionalReal(query.value(at + 6))});
        }
        return true;
    });
    if (error)
        return error;
    if (current && !stopped)
        visit(*current);
    return std::nullopt;
}

std::optional<Error> SessionReader::forEachMarker(const std::function<bool(const SessionMarker &)> &visit,
                                                  std::optional<std::string> kind)
{
    QVariantList values;
    if (kind)
        values.append(QString::fromStdString(*kind));
    return streamRows(QStringLiteral("SELECT m.id, m.host_us, m.slot, b.board_id, m.kind, m.note, m.cell_index,"
                                     " m.true_range_m, m.pan_deg, m.tilt_deg"
                                     " FROM markers m LEFT JOIN boards b ON b.slot = m.slot%1 ORDER BY m.host_us, m.id")
                          .arg(kind ? QStringLiteral(" WHERE m.kind = ?") : QString()),
                      values, QStringLiteral("markers"), [&](const QSqlQuery &query) {
                          SessionMarker marker;
                          marker.id = query.value(0).toLongLong();
                          marker.hostUs = query.value(1).toLongLong();
                          marker.slot = optionalInt(query.value(2));
                          marker.boardId = optionalInt(query.value(3));
                          marker.kind = text(query.value(4));
                          marker.note = text(query.value(5));
                          if (!query.value(6).isNull())
                              marker.cellIndex = query.value(6).toLongLong();
                          marker.trueRangeM = optionalReal(query.value(7));
                          marker.panDeg = optionalReal(query.value(8));
                          marker.tiltDeg = optionalReal(query.value(9));
                          return visit(marker);
                      });
}

std::optional<Error> SessionReader::forEachSwarmPose(const std::function<bool(const SessionSwarmPose &)> &visit)
{
    if (m_schemaVersion < 3)
        return std::nullopt; // swarm poses came with version 3
    std::optional<Error> badRow;
    const auto real = [](const QVariant &value) { return optionalReal(value).value_or(std::nan("")); };
    std::optional<Error> error = streamRows(
        QStringLiteral("SELECT id, host_us, reference_board_id, board_id, x_m, y_m, z_m, qw, qx, qy, qz, sigma_pos_m,"
                       " status FROM swarm_poses ORDER BY host_us, id"),
        {}, QStringLiteral("swarm_poses"), [&](const QSqlQuery &query) {
            SessionSwarmPose row;
            row.id = query.value(0).toLongLong();
            row.hostUs = query.value(1).toLongLong();
            SwarmPose &pose = row.pose;
            pose.hostTimeS = static_cast<double>(row.hostUs) / 1e6;
            pose.referenceBoardId = static_cast<std::uint16_t>(query.value(2).toInt());
            pose.boardId = static_cast<std::uint16_t>(query.value(3).toInt());
            pose.positionM = Eigen::Vector3d(real(query.value(4)), real(query.value(5)), real(query.value(6)));
            pose.orientation = Eigen::Quaterniond(real(query.value(7)), real(query.value(8)), real(query.value(9)),
                                                  real(query.value(10)));
            pose.sigmaPositionM = real(query.value(11));
            const std::string status = text(query.value(12));
            const std::optional<SwarmStatus> known = swarmStatusFromName(status);
            if (!known) {
                badRow = fileError("swarm_poses row " + std::to_string(row.id) + " has an unknown status '" +
                                   status.substr(0, 40) + "'");
                return false;
            }
            pose.status = *known;
            return visit(row);
        });
    return error ? error : badRow;
}

Result<std::vector<SessionBoardInfo>> SessionReader::boardInfos()
{
    std::vector<SessionBoardInfo> rows;
    std::optional<Error> error =
        streamRows(QStringLiteral("SELECT host_us, slot, json FROM board_info ORDER BY host_us, id"), {},
                   QStringLiteral("board_info"), [&](const QSqlQuery &query) {
                       Result<proto::BoardInfo> info = boardInfoFromRecordingJson(text(query.value(2)));
                       rows.push_back({query.value(0).toLongLong(), query.value(1).toInt(),
                                       info ? std::optional(*info) : std::nullopt});
                       return true;
                   });
    if (error)
        return *error;
    return rows;
}

Result<std::vector<SessionLinkGap>> SessionReader::linkGaps()
{
    std::vector<SessionLinkGap> gaps;
    std::map<int, std::size_t> openGapOfSlot;
    std::optional<Error> error = forEachMarker([&](const SessionMarker &marker) {
        const bool lost = marker.kind == session::kMarkerLinkLost;
        if ((!lost && marker.kind != session::kMarkerLinkBack) || !marker.slot)
            return true;
        const auto open = openGapOfSlot.find(*marker.slot);
        if (lost) {
            // A second loss without a return in between still starts a gap of its own.
            openGapOfSlot[*marker.slot] = gaps.size();
            gaps.push_back({*marker.slot, marker.boardId, marker.hostUs, std::nullopt});
        } else if (open != openGapOfSlot.end()) {
            gaps[open->second].backUs = marker.hostUs;
            openGapOfSlot.erase(open);
        } else {
            gaps.push_back({*marker.slot, marker.boardId, std::nullopt, marker.hostUs});
        }
        return true;
    });
    if (error)
        return *error;
    return gaps;
}

std::optional<Error> SessionReader::checkIntegrity(std::vector<std::string> *details)
{
    // quick_check's rows may hold several problems each, one a line, under
    // a "*** in database main ***" heading that says nothing to a user.
    constexpr qsizetype kMaxProblems = 100;
    QStringList problems;
    if (std::optional<Error> error = streamRows(QStringLiteral("PRAGMA quick_check(%1)").arg(kMaxProblems), {},
                                                QStringLiteral("the whole file"), [&](const QSqlQuery &query) {
                                                    const QString row = query.value(0).toString();
                                                    if (row == QLatin1String("ok"))
                                                        return true;
                                                    for (const QString &line :
                                                         row.split(QLatin1Char('\n'), Qt::SkipEmptyParts))
                                                        if (!line.startsWith(QLatin1String("*** ")))
                                                            problems.append(line.trimmed());
                                                    return problems.size() < kMaxProblems;
                                                }))
        return error;
    if (problems.isEmpty())
        return std::nullopt;
    if (details) {
        details->clear();
        for (const QString &problem : problems)
            details->push_back(problem.toStdString());
    }
    const qsizetype more = problems.size() - 1;
    const std::string andMore = more == 0 ? std::string()
                                          : " (and " + std::string(problems.size() >= kMaxProblems ? "at least " : "") +
                                                std::to_string(more) + " more problem" + (more > 1 ? "s" : "") + ")";
    return fileError("damaged: " + problems.first().toStdString() + andMore);
}

} // namespace reloki
