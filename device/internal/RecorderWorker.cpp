#include "RecorderWorker.h"

#include "Angles.h"
#include "BoardInfo.h"
#include "ConfigFile.h"
#include "Direction.h"
#include "Frame.h"
#include "HostClock.h"
#include "RecorderFileLock.h"
#include "RecorderSchema.h"
#include "SessionSchema.h"
#include "SqliteErrors.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QFileInfo>
#include <QSqlError>
#include <QVariant>

#include <array>
#include <cmath>

namespace reloki {

namespace {

// The board's own status, in the station estimator's words where they meet.
const char *boardStatusWord(proto::BoardBearingStatus status)
{
    switch (status) {
    case proto::BoardBearingStatus::Ok:
        return "ok";
    case proto::BoardBearingStatus::TooFewRows:
        return "too_few_rows";
    case proto::BoardBearingStatus::RankDeficient:
        return "rank_deficient";
    case proto::BoardBearingStatus::NoMeasurement:
        break;
    }
    return "no_measurement";
}

constexpr std::size_t kAntennaColumns = session::kAntennaColumns.size();

// Rows per multi-row INSERT: far below SQLite's limit on bound values.
constexpr int kRowsPerStatement = 32;

} // namespace

RecorderWorker::RecorderWorker(std::shared_ptr<RecorderInbox> inbox, QObject *parent)
    : QObject(parent), m_inbox(std::move(inbox)), m_batchTimer(this)
{
    m_connectionName = QStringLiteral("reloki-recorder-%1").arg(reinterpret_cast<quintptr>(this), 0, 16);
    connect(&m_batchTimer, &QTimer::timeout, this, &RecorderWorker::flush);
}

RecorderWorker::~RecorderWorker() { closeDatabase(); }

bool RecorderWorker::run(QSqlQuery &query)
{
    if (query.exec())
        return true;
    m_lastSqlError = describeSqlError(query.lastError());
    return false;
}

bool RecorderWorker::prepare(QSqlQuery &query, const QString &sql)
{
    query = QSqlQuery(m_db);
    if (query.prepare(sql))
        return true;
    m_lastSqlError = describeSqlError(query.lastError());
    return false;
}

std::optional<QString> RecorderWorker::open(const QString &path, const RecorderOptions &options,
                                            const RecorderFileLock *fileLock)
{
    m_path = path;
    m_options = options;
    m_fileLock = fileLock;
    auto problem = [&](const QString &cause) -> std::optional<QString> {
        closeDatabase();
        return QStringLiteral("cannot record to %1: %2").arg(path, cause);
    };

    m_db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), m_connectionName);
    if (!m_db.isValid())
        return problem(QStringLiteral("the Qt SQLite driver (QSQLITE) is not available"));
    m_db.setDatabaseName(path);
    if (!m_db.open())
        return problem(describeSqlError(m_db.lastError()));

    if (const std::optional<QString> cause = startWriteAheadLog(m_db, options.maxPageCount))
        return problem(*cause);

    if (!m_db.transaction())
        return problem(describeSqlError(m_db.lastError()));
    const std::optional<QString> schemaProblem =
        options.append ? continueSchema(m_db, m_nextFrameId, m_slotOffset) : createSchema(m_db);
    if (schemaProblem) {
        m_db.rollback();
        return problem(*schemaProblem);
    }
    const QString application =
        !options.application.isEmpty() ? options.application
        : QCoreApplication::instance()
            ? (QCoreApplication::applicationName() + QLatin1Char(' ') + QCoreApplication::applicationVersion())
                  .trimmed()
            : QString();
    sqlite3 *handle = sqliteHandle(m_db);
    const bool prepared =
        prepare(m_insertMeta, QStringLiteral("INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)")) &&
        m_frames.prepare(handle, "frames", {"id", "host_us", "device_us", "slot", "type", "seq", "bytes"},
                         kRowsPerStatement, m_lastSqlError) &&
        m_measurements.prepare(handle, "rpp_measurements", rppMeasurementColumns(), kRowsPerStatement,
                               m_lastSqlError) &&
        m_estimates.prepare(handle, "estimates",
                            {"frame_id", "source", "host_us", "device_us", "slot", "board_id", "neighbour_id",
                             "range_m", "x_m", "y_m", "z_m", "az_deg", "el_deg", "mask", "status"},
                            kRowsPerStatement, m_lastSqlError) &&
        prepare(m_insertBoard,
                QStringLiteral("INSERT OR IGNORE INTO boards (slot, board_id, usb_serial, link, first_host_us) "
                               "VALUES (?, ?, ?, ?, ?)")) &&
        prepare(m_updateBoard, QStringLiteral("UPDATE boards SET board_id = ?, usb_serial = ? WHERE slot = ?")) &&
        prepare(m_insertBoardInfo, QStringLiteral("INSERT INTO board_info (host_us, slot, json) VALUES (?, ?, ?)")) &&
        prepare(m_insertParameters, QStringLiteral("INSERT INTO parameters (host_us, slot, json) VALUES (?, ?, ?)")) &&
        prepare(m_insertMarker,
                QStringLiteral("INSERT INTO markers (host_us, slot, kind, note, cell_index, true_range_m, "
                               "pan_deg, tilt_deg) VALUES (?, ?, ?, ?, ?, ?, ?, ?)")) &&
        prepare(m_insertSwarmPose,
                QStringLiteral("INSERT INTO swarm_poses (host_us, reference_board_id, board_id, x_m, y_m, z_m, qw, qx,"
                               " qy, qz, sigma_pos_m, status) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"));
    const QString now = QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs);
    const bool metaWritten = options.append
                                 ? writeMeta(session::kMetaResumedUtc, now)
                                 : writeMeta(session::kMetaSchemaVersion, QString::number(session::kSchemaVersion)) &&
                                       writeMeta(session::kMetaApplication,
                                                 application.isEmpty() ? QStringLiteral("reloki") : application) &&
                                       writeMeta(session::kMetaCreatedUtc, now);
    if (!prepared || !metaWritten) {
        m_db.rollback();
        return problem(m_lastSqlError);
    }
    if (!m_db.commit()) {
        const QString cause = describeSqlError(m_db.lastError());
        m_db.rollback();
        return problem(cause);
    }
    // The schema goes into the file itself at once: with it only in the log,
    // a damaged log would leave a file without even its tables.
    if (!checkpoint())
        return problem(m_lastSqlError);
    m_open = true;
    {
        const std::lock_guard lock(m_inbox->statsMutex);
        m_inbox->stats = RecorderStats{};
        m_inbox->stats.recording = true;
        m_inbox->stats.bytesOnDisk = bytesOnDisk();
        m_inbox->startedUs = hostTimeUs();
        m_inbox->stoppedUs = 0;
    }
    m_inbox->accepting.store(true);
    m_batchTimer.start(std::max(1, options.batchIntervalMs));
    return std::nullopt;
}

void RecorderWorker::flush()
{
    if (m_open)
        writeBatch(nullptr);
}

bool RecorderWorker::close(const QString &reason)
{
    if (!m_open)
        return false;
    m_inbox->accepting.store(false);
    const bool written = writeBatch(&reason);
    if (written) {
        leaveWalMode();
        closeDatabase();
        const std::lock_guard lock(m_inbox->statsMutex);
        m_inbox->stats.recording = false;
        m_inbox->stats.bytesOnDisk = bytesOnDisk();
        m_inbox->stoppedUs = hostTimeUs();
    }
    return written;
}

bool RecorderWorker::writeBatch(const QString *closeReason)
{
    if (const std::optional<QString> lost = m_fileLock ? m_fileLock->lostFile(m_path) : std::nullopt) {
        fail(*lost);
        return false;
    }
    bool overflowed = false;
    {
        const std::lock_guard lock(m_inbox->itemsMutex);
        m_batch.swap(m_inbox->items);
        overflowed = m_inbox->overflowed;
    }
    if (overflowed) {
        fail(QStringLiteral("the disk cannot keep up: more than %1 items were waiting to be written")
                 .arg(Recorder::kMaxQueuedItems));
        return false;
    }
    if (m_batch.empty() && !closeReason) {
        // Nothing new: only the size changes (a checkpoint).
        if (!checkpointWhenDue())
            return false;
        const std::lock_guard lock(m_inbox->statsMutex);
        m_inbox->stats.bytesOnDisk = bytesOnDisk();
        return true;
    }

    if (!m_db.transaction()) {
        fail(describeSqlError(m_db.lastError()));
        return false;
    }
    BatchCounts counts;
    bool ok = true;
    for (const RecorderItem &item : m_batch) {
        ok = std::visit([&](const auto &value) { return writeItem(value, counts); }, item);
        if (!ok)
            break;
    }
    m_batch.clear();
    ok = ok && m_frames.flush(m_lastSqlError) && m_measurements.flush(m_lastSqlError) &&
         m_estimates.flush(m_lastSqlError) && writeParameterSnapshots();
    if (ok && closeReason)
        ok = writeMeta(session::kMetaClosedUtc, QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs)) &&
             writeMeta(session::kMetaStopReason, *closeReason);
    if (ok && !m_db.commit()) {
        m_lastSqlError = describeSqlError(m_db.lastError());
        ok = false;
    }
    if (!ok) {
        fail(m_lastSqlError);
        return false;
    }
    m_committedSinceCheckpoint = true;
    if (!closeReason && !checkpointWhenDue())
        return false;

    {
        const std::lock_guard lock(m_inbox->statsMutex);
        m_inbox->stats.framesWritten += counts.frames;
        m_inbox->stats.estimatesWritten += counts.estimates;
        m_inbox->stats.markersWritten += counts.markers;
        m_inbox->stats.bytesOnDisk = bytesOnDisk();
    }
    emit batchWritten(m_inbox->snapshot());
    return true;
}

bool RecorderWorker::checkpoint()
{
    QSqlQuery query(m_db);
    // PASSIVE never waits for a reader beside the recording; pages a reader
    // still holds go at a later checkpoint.
    if (!query.exec(QStringLiteral("PRAGMA wal_checkpoint(PASSIVE)"))) {
        m_lastSqlError = describeSqlError(query.lastError());
        return false;
    }
    m_sinceCheckpoint.start();
    m_committedSinceCheckpoint = false;
    return true;
}

bool RecorderWorker::checkpointWhenDue()
{
    if (!m_committedSinceCheckpoint || !m_sinceCheckpoint.hasExpired(m_options.checkpointIntervalMs))
        return true;
    if (checkpoint())
        return true;
    fail(m_lastSqlError);
    return false;
}

void RecorderWorker::leaveWalMode()
{
    // Best effort: a reader beside the recording keeps the file in WAL mode
    // (it then needs a writable folder to open, as after a crash).
    releaseStatements();
    QSqlQuery query(m_db);
    query.exec(QStringLiteral("PRAGMA busy_timeout=250"));
    if (!query.exec(QStringLiteral("PRAGMA journal_mode=DELETE")) || !query.next())
        qCWarning(lcRecorder) << "recording" << m_path << "stays in WAL mode:" << describeSqlError(query.lastError());
    else if (query.value(0).toString().compare(QLatin1String("delete"), Qt::CaseInsensitive) != 0)
        qCWarning(lcRecorder) << "recording" << m_path << "stays in journal mode" << query.value(0).toString();
}

bool RecorderWorker::withinBoardLimit(int slot)
{
    if (slot >= 0 && slot < session::kMaxBoards)
        return true;
    m_lastSqlError = QStringLiteral("a recording holds at most %1 boards (slots 0 to %2); board slot %3 is beyond them")
                         .arg(session::kMaxBoards)
                         .arg(session::kMaxBoards - 1)
                         .arg(slot);
    return false;
}

bool RecorderWorker::ensureBoardRow(int slot, qint64 hostUs)
{
    if (m_slots.contains(slot))
        return true;
    if (!withinBoardLimit(slot))
        return false;
    m_slots.emplace(slot, SlotState{});
    m_insertBoard.bindValue(0, slot);
    m_insertBoard.bindValue(1, QVariant(QMetaType::fromType<int>()));
    m_insertBoard.bindValue(2, QVariant(QMetaType::fromType<QString>()));
    m_insertBoard.bindValue(3, QStringLiteral("unknown"));
    m_insertBoard.bindValue(4, hostUs);
    return run(m_insertBoard);
}

bool RecorderWorker::writeItem(const RecorderBoardItem &item, BatchCounts &)
{
    if (!m_slots.contains(item.slot)) {
        if (!withinBoardLimit(item.slot))
            return false;
        m_slots.emplace(item.slot, SlotState{});
        m_insertBoard.bindValue(0, item.slot);
        m_insertBoard.bindValue(1, item.info ? QVariant(item.info->boardId) : QVariant(QMetaType::fromType<int>()));
        m_insertBoard.bindValue(2, item.info ? QVariant(QString::fromStdString(item.info->usbSerial))
                                             : QVariant(QMetaType::fromType<QString>()));
        m_insertBoard.bindValue(3, item.link);
        m_insertBoard.bindValue(4, item.hostUs);
        if (!run(m_insertBoard))
            return false;
    }
    return !item.info || writeBoardInfo(item.slot, item.hostUs, *item.info);
}

bool RecorderWorker::writeBoardInfo(int slot, qint64 hostUs, const proto::BoardInfo &info)
{
    SlotState &state = m_slots[slot];
    if (state.info == info)
        return true;
    state.info = info;
    m_updateBoard.bindValue(0, info.boardId);
    m_updateBoard.bindValue(1, QString::fromStdString(info.usbSerial));
    m_updateBoard.bindValue(2, slot);
    m_insertBoardInfo.bindValue(0, hostUs);
    m_insertBoardInfo.bindValue(1, slot);
    m_insertBoardInfo.bindValue(2, QString::fromStdString(boardInfoRecordingJson(info)));
    return run(m_updateBoard) && run(m_insertBoardInfo);
}

bool RecorderWorker::writeItem(const RecorderFrameItem &item, BatchCounts &counts)
{
    const proto::DecodedFrame &frame = item.frame.frame;
    const qint64 hostUs = item.frame.hostTimeUs;
    if (!ensureBoardRow(item.slot, hostUs))
        return false;

    // The decoder keeps the message, not its bytes; encoding it again gives
    // the bytes the board sent (flags are reserved as zero, and the payload
    // layout is fixed for this protocol version).
    m_frameBytes.clear();
    proto::encodeFrame(frame.message, frame.seq, frame.deviceTimeUs, m_frameBytes);
    const std::int64_t frameId = m_nextFrameId++;
    if (!m_frames.add({SqlValue::integer(frameId), SqlValue::integer(hostUs),
                       SqlValue::integer(static_cast<std::int64_t>(frame.deviceTimeUs)), SqlValue::integer(item.slot),
                       SqlValue::integer(frame.type), SqlValue::integer(frame.seq),
                       SqlValue::bytes(m_frameBytes.data(), m_frameBytes.size())},
                      m_lastSqlError))
        return false;
    ++counts.frames;

    const RecordedStationEstimate *station = item.station ? &*item.station : nullptr;
    if (const auto *rpp = std::get_if<proto::RppReport>(&frame.message))
        return writeMeasurements(frameId, *rpp, station) &&
               writeEstimates(frameId, item.slot, item.frame, *rpp, station, counts);
    if (const auto *info = std::get_if<proto::BoardInfo>(&frame.message))
        return writeBoardInfo(item.slot, hostUs, *info);
    if (const auto *value = std::get_if<proto::ParamValue>(&frame.message)) {
        SlotState &state = m_slots[item.slot];
        auto [it, inserted] = state.parameters.try_emplace(value->name, value->value);
        if (inserted || it->second != value->value) {
            it->second = value->value;
            state.parametersChanged = true;
        }
        state.parameterCount = value->count;
        state.parametersHostUs = hostUs;
        return true;
    }
    if (const auto *cell = std::get_if<proto::CellMarker>(&frame.message)) {
        m_insertMarker.bindValue(0, hostUs);
        m_insertMarker.bindValue(1, item.slot);
        m_insertMarker.bindValue(2, QString::fromLatin1(session::kMarkerSweepCell));
        m_insertMarker.bindValue(3, QVariant(QMetaType::fromType<QString>()));
        m_insertMarker.bindValue(4, static_cast<qint64>(cell->cellIndex));
        m_insertMarker.bindValue(5, static_cast<double>(cell->trueRangeM));
        m_insertMarker.bindValue(6, radToDeg(static_cast<double>(cell->panRad)));
        m_insertMarker.bindValue(7, radToDeg(static_cast<double>(cell->tiltRad)));
        if (!run(m_insertMarker))
            return false;
        ++counts.markers;
    }
    return true;
}

bool RecorderWorker::writeMeasurements(std::int64_t frameId, const proto::RppReport &rpp,
                                       const RecordedStationEstimate *station)
{
    std::array<SqlValue, 1 + kAntennaColumns * 4> row;
    row[0] = SqlValue::integer(frameId);
    for (std::size_t n = 0; n < rpp.antennas.size(); ++n) {
        const proto::AntennaSample &a = rpp.antennas[n];
        const bool hasPhase = a.i != 0 || a.q != 0;
        const double phase = station ? station->phaseRad[n] : phaseOfArrival(a.i, a.q, a.sfdAngleRad);
        const std::array<SqlValue, kAntennaColumns> columns{SqlValue::integer(a.i),
                                                            SqlValue::integer(a.q),
                                                            SqlValue::real(static_cast<double>(a.sfdAngleRad)),
                                                            SqlValue::nullableReal(hasPhase, phase),
                                                            SqlValue::integer(a.firstPathIndex),
                                                            SqlValue::real(static_cast<double>(a.firstPathPowerDbm)),
                                                            SqlValue::real(static_cast<double>(a.rxPowerDbm))};
        std::copy(columns.begin(), columns.end(), row.begin() + 1 + static_cast<std::ptrdiff_t>(n * kAntennaColumns));
    }
    return m_measurements.add(row, m_lastSqlError);
}

bool RecorderWorker::writeEstimates(std::int64_t frameId, int slot, const BoardFrame &frame,
                                    const proto::RppReport &rpp, const RecordedStationEstimate *station,
                                    BatchCounts &counts)
{
    const SlotState &state = m_slots[slot];
    const std::uint16_t boardId = station && station->boardId != 0 ? station->boardId
                                  : state.info                     ? state.info->boardId
                                                                   : 0;
    const double range = static_cast<double>(rpp.rangeM);
    auto add = [&](std::string_view source, bool hasBearing, bool hasPosition, double azimuthRad, double elevationRad,
                   const Eigen::Vector3d &position, std::uint8_t mask, std::string_view status) {
        if (!m_estimates.add(
                {SqlValue::integer(frameId), SqlValue::staticText(source), SqlValue::integer(frame.hostTimeUs),
                 SqlValue::integer(static_cast<std::int64_t>(frame.frame.deviceTimeUs)), SqlValue::integer(slot),
                 SqlValue::integer(boardId), SqlValue::integer(rpp.sourceId), SqlValue::nullableReal(rpp.twrOk, range),
                 SqlValue::nullableReal(hasPosition, position.x()), SqlValue::nullableReal(hasPosition, position.y()),
                 SqlValue::nullableReal(hasPosition, position.z()),
                 SqlValue::nullableReal(hasBearing, radToDeg(azimuthRad)),
                 SqlValue::nullableReal(hasBearing, radToDeg(elevationRad)), SqlValue::integer(mask),
                 SqlValue::staticText(status)},
                m_lastSqlError))
            return false;
        ++counts.estimates;
        return true;
    };

    const bool boardHasBearing = rpp.boardStatus == proto::BoardBearingStatus::Ok;
    const double boardAz = static_cast<double>(rpp.boardAzimuthRad);
    const double boardEl = static_cast<double>(rpp.boardElevationRad);
    const Eigen::Vector3d boardPosition = range * directionFromAzEl(boardAz, boardEl);
    if (!add("board", boardHasBearing, boardHasBearing && rpp.twrOk, boardAz, boardEl, boardPosition, rpp.boardMask,
             boardStatusWord(rpp.boardStatus)))
        return false;
    if (!station)
        return true;
    return add("station", station->status == BearingStatus::Ok, station->hasPosition, station->azEl.azimuth,
               station->azEl.elevation, station->position, station->mask, bearingStatusName(station->status));
}

bool RecorderWorker::writeParameterSnapshots()
{
    // One snapshot per board and batch, once the board has reported its
    // whole list, and again whenever a value changes after that.
    for (auto &[slot, state] : m_slots) {
        if (!state.parametersChanged || state.parameterCount == 0 || state.parameters.size() < state.parameterCount)
            continue;
        ParameterValues values;
        for (const auto &[name, value] : state.parameters)
            values[name] = value;
        const ConfigFile file =
            makeConfigFile(values, state.info ? std::optional<std::int32_t>(state.info->boardId) : std::nullopt,
                           state.info ? firmwareText(*state.info) : std::string());
        m_insertParameters.bindValue(0, state.parametersHostUs);
        m_insertParameters.bindValue(1, slot);
        m_insertParameters.bindValue(2, QString::fromStdString(formatConfigJson(file)));
        if (!run(m_insertParameters))
            return false;
        state.parametersChanged = false;
    }
    return true;
}

bool RecorderWorker::writeItem(const RecorderMarkerItem &item, BatchCounts &counts)
{
    m_insertMarker.bindValue(0, item.hostUs);
    m_insertMarker.bindValue(1, item.slot ? QVariant(*item.slot) : QVariant(QMetaType::fromType<int>()));
    m_insertMarker.bindValue(2, QString::fromLatin1(item.kind));
    m_insertMarker.bindValue(3, item.note.isNull() ? QVariant(QMetaType::fromType<QString>()) : QVariant(item.note));
    m_insertMarker.bindValue(4, item.cellIndex ? QVariant(static_cast<qint64>(*item.cellIndex))
                                               : QVariant(QMetaType::fromType<qint64>()));
    int column = 5;
    for (const std::optional<double> *value : {&item.trueRangeM, &item.panDeg, &item.tiltDeg})
        m_insertMarker.bindValue(column++, *value ? QVariant(**value) : QVariant(QMetaType::fromType<double>()));
    if (!run(m_insertMarker))
        return false;
    ++counts.markers;
    return true;
}

bool RecorderWorker::writeItem(const RecorderSwarmPoseItem &item, BatchCounts &)
{
    const SwarmPose &pose = item.pose;
    // A value the estimator did not have (NaN) is NULL, as SQLite stores it.
    const auto real = [](double value) {
        return std::isfinite(value) ? QVariant(value) : QVariant(QMetaType::fromType<double>());
    };
    m_insertSwarmPose.bindValue(0, static_cast<qint64>(std::llround(pose.hostTimeS * 1e6)));
    m_insertSwarmPose.bindValue(1, static_cast<int>(pose.referenceBoardId));
    m_insertSwarmPose.bindValue(2, static_cast<int>(pose.boardId));
    const std::array<double, 8> reals{pose.positionM.x(),   pose.positionM.y(),   pose.positionM.z(),
                                      pose.orientation.w(), pose.orientation.x(), pose.orientation.y(),
                                      pose.orientation.z(), pose.sigmaPositionM};
    int column = 3;
    for (double value : reals)
        m_insertSwarmPose.bindValue(column++, real(value));
    m_insertSwarmPose.bindValue(column, QString::fromLatin1(swarmStatusName(pose.status)));
    return run(m_insertSwarmPose);
}

bool RecorderWorker::writeMeta(const char *key, const QString &value)
{
    m_insertMeta.bindValue(0, QString::fromLatin1(key));
    m_insertMeta.bindValue(1, value);
    return run(m_insertMeta);
}

void RecorderWorker::fail(const QString &cause)
{
    m_inbox->accepting.store(false);
    for (RowBatch *rows : {&m_frames, &m_measurements, &m_estimates})
        rows->discard();
    if (m_db.isOpen()) {
        // Whatever this batch wrote goes; every earlier batch stays as it was.
        m_db.rollback();
        // Best effort: the reason helps whoever opens the file later. It
        // does not make the file complete (no closed_utc), and when the
        // disk is full it fails like the batch did.
        if (m_db.transaction() &&
            !(writeMeta(session::kMetaStopReason, QStringLiteral("error: ") + cause) && m_db.commit()))
            m_db.rollback();
    }
    closeDatabase();
    {
        const std::lock_guard lock(m_inbox->itemsMutex);
        m_inbox->items.clear();
    }
    {
        const std::lock_guard lock(m_inbox->statsMutex);
        m_inbox->stats.recording = false;
        m_inbox->stats.bytesOnDisk = bytesOnDisk();
        m_inbox->stoppedUs = hostTimeUs();
    }
    emit failed(QStringLiteral("recording to %1 stopped: %2; what was written before is kept").arg(m_path, cause));
}

void RecorderWorker::releaseStatements()
{
    for (RowBatch *rows : {&m_frames, &m_measurements, &m_estimates})
        rows->reset();
    for (QSqlQuery *query : {&m_insertBoard, &m_updateBoard, &m_insertBoardInfo, &m_insertParameters, &m_insertMarker,
                             &m_insertSwarmPose, &m_insertMeta})
        *query = QSqlQuery();
}

void RecorderWorker::closeDatabase()
{
    m_batchTimer.stop();
    m_open = false;
    releaseStatements();
    if (m_db.isValid()) {
        m_db.close();
        m_db = QSqlDatabase();
        QSqlDatabase::removeDatabase(m_connectionName);
    }
}

qint64 RecorderWorker::bytesOnDisk() const
{
    // The log keeps its pages after a checkpoint and is reused, so the file
    // and the log together overstate the recording several times over.
    if (m_db.isValid() && m_db.isOpen()) {
        QSqlQuery pages(m_db);
        QSqlQuery pageSize(m_db);
        if (pages.exec(QStringLiteral("PRAGMA page_count")) && pages.next() &&
            pageSize.exec(QStringLiteral("PRAGMA page_size")) && pageSize.next())
            return pages.value(0).toLongLong() * pageSize.value(0).toLongLong();
    }
    return QFileInfo(m_path).size();
}

} // namespace reloki
