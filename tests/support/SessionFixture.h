#pragma once

// Session recordings for tests, laid out as the recorder writes them
// (device/SessionSchema.h): the boards of a simulated scenario run by
// SimulatedBoard, their real encoded frames stamped with host times as a
// port read would, the decoded measurements, the board's and the station's
// estimates (the station's from a BoardEstimator that follows board_info
// and parameter echoes, as the live pipeline does), board info, parameter
// snapshots and markers. And the files a reader must refuse: empty, random
// bytes, truncated, foreign SQLite, another schema version.

#include "Angles.h"
#include "BoardEstimator.h"
#include "BoardInfo.h"
#include "ConfigFile.h"
#include "Frame.h"
#include "FrameDecoder.h"
#include "SessionReader.h"
#include "SessionSchema.h"
#include "SimulatedBoard.h"

#include <QByteArray>
#include <QFile>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QString>
#include <QVariant>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace reloki::test {

struct SessionFixtureOptions {
    sim::ScenarioConfig scenario; ///< paper-3agents, seed 1
    /// Board ids in slot order; empty: every board of the scenario.
    std::vector<std::uint16_t> boards;
    double durationS = 20.0;
    qint64 startHostUs = 1'750'000'000'000'000;
    /// The host reads each port this often (all frames of a read share its
    /// host time).
    std::uint64_t readIntervalUs = 5000;
    /// Closed cleanly (closed_utc set); false: as a killed recording.
    bool closed = true;
    /// The station asks every board for its parameter list then (a
    /// recording station does), so param_value frames are recorded.
    double parameterReadS = 0.5;
    /// pdoa.threshold_deg is set to thresholdDeg on every board at this
    /// time (negative: never), so the settings change mid-session.
    double thresholdChangeS = -1.0;
    double thresholdDeg = 120.0;
    /// User markers: (seconds into the session, note).
    std::vector<std::pair<double, std::string>> userMarkers;
    /// The board_info frames are recorded; false: only their board_info
    /// rows, at the start, as when a recording starts after the boards'
    /// handshake.
    bool boardInfoFrames = true;
    /// The layout written: the recorder's, or 1 (a file an older station
    /// wrote, one measurements row per antenna) or 2 (no swarm_poses).
    int schemaVersion = session::kSchemaVersion;
};

/// What a fixture holds, to check readers against.
struct SessionFixtureCounts {
    qint64 frames = 0;
    std::map<std::string, qint64> framesByType;
    qint64 estimates = 0;
    qint64 measurements = 0;
    qint64 markers = 0;
    qint64 firstHostUs = 0;
    qint64 lastHostUs = 0;
};

namespace detail {

inline QString nextConnectionName()
{
    static std::atomic<int> count{0};
    return QStringLiteral("session-fixture-%1").arg(count.fetch_add(1));
}

inline QVariant nullable(const std::optional<double> &value)
{
    return value ? QVariant(*value) : QVariant(QMetaType::fromType<double>());
}

// Runs `sql` with positional values; false (with the error in `error`)
// when SQLite refused.
inline bool exec(QSqlQuery &query, const std::vector<QVariant> &values, std::string &error)
{
    for (std::size_t i = 0; i < values.size(); ++i)
        query.bindValue(static_cast<int>(i), values[i]);
    if (query.exec())
        return true;
    error = query.lastError().text().toStdString();
    return false;
}

struct FixtureBoard {
    int slot = 0;
    std::unique_ptr<sim::SimulatedBoard> board;
    proto::FrameDecoder decoder;
    BoardEstimator estimator;
    std::optional<proto::BoardInfo> info;
    ParameterValues parameters;
    std::uint16_t parameterCount = 0;
    std::uint16_t hostSeq = 0;
    qint64 hostOffsetUs = 0;

    void request(const proto::Message &message)
    {
        const std::vector<std::uint8_t> frame = proto::encodeFrame(message, hostSeq++, 0);
        board->receiveHostBytes(frame);
    }
};

} // namespace detail

/// Writes a complete recording to `path` (replacing it); empty on success,
/// else SQLite's complaint.
inline std::string writeSessionFixture(const QString &path, const SessionFixtureOptions &options = {},
                                       SessionFixtureCounts *counts = nullptr)
{
    QFile::remove(path);
    QFile::remove(path + QStringLiteral("-wal"));
    QFile::remove(path + QStringLiteral("-shm"));
    SessionFixtureCounts tally;
    std::string error;
    const QString connection = detail::nextConnectionName();
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection);
        db.setDatabaseName(path);
        if (!db.open())
            return db.lastError().text().toStdString();
        QSqlQuery query(db);
        query.exec(QStringLiteral("PRAGMA journal_mode=WAL"));
        const bool version1 = options.schemaVersion == 1;
        const auto statements = [](const auto &list) { return std::vector<const char *>(list.begin(), list.end()); };
        for (const char *statement : version1                     ? statements(session::kCreateStatementsV1)
                                     : options.schemaVersion == 2 ? statements(session::kCreateStatementsV2)
                                                                  : statements(session::kCreateStatements))
            if (!query.exec(QString::fromLatin1(statement)))
                return query.lastError().text().toStdString();
        db.transaction();

        auto prepared = [&](const char *sql) {
            QSqlQuery q(db);
            q.prepare(QString::fromLatin1(sql));
            return q;
        };
        QSqlQuery insertMeta = prepared("INSERT INTO meta (key, value) VALUES (?, ?)");
        QSqlQuery insertBoard = prepared(
            "INSERT INTO boards (slot, board_id, usb_serial, link, first_host_us) VALUES (?, NULL, NULL, ?, ?)");
        QSqlQuery updateBoard = prepared("UPDATE boards SET board_id = ?, usb_serial = ? WHERE slot = ?");
        QSqlQuery insertFrame = prepared(
            "INSERT INTO frames (id, host_us, device_us, slot, type, seq, bytes) VALUES (?, ?, ?, ?, ?, ?, ?)");
        QSqlQuery insertMeasurement = prepared(
            version1
                ? "INSERT INTO measurements (frame_id, antenna, i, q, sfd_angle_rad, phase_rad, first_path_index,"
                  " first_path_power_dbm, rx_power_dbm) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)"
                : "INSERT INTO rpp_measurements VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?,"
                  " ?, ?, ?, ?, ?, ?, ?, ?)");
        QSqlQuery insertEstimate =
            prepared("INSERT INTO estimates (frame_id, source, host_us, device_us, slot, board_id, neighbour_id, "
                     "range_m, x_m, y_m,"
                     " z_m, az_deg, el_deg, mask, status) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
        QSqlQuery insertBoardInfo = prepared("INSERT INTO board_info (host_us, slot, json) VALUES (?, ?, ?)");
        QSqlQuery insertParameters = prepared("INSERT INTO parameters (host_us, slot, json) VALUES (?, ?, ?)");
        QSqlQuery insertMarker =
            prepared("INSERT INTO markers (host_us, slot, kind, note, cell_index, true_range_m, pan_deg, tilt_deg)"
                     " VALUES (?, ?, ?, ?, ?, ?, ?, ?)");

        bool ok =
            detail::exec(insertMeta,
                         {QString::fromLatin1(session::kMetaSchemaVersion), QString::number(options.schemaVersion)},
                         error) &&
            detail::exec(insertMeta,
                         {QString::fromLatin1(session::kMetaApplication), QStringLiteral("reloki test fixture")},
                         error) &&
            detail::exec(insertMeta,
                         {QString::fromLatin1(session::kMetaCreatedUtc), QStringLiteral("2025-06-15T14:13:20Z")},
                         error);

        std::vector<std::uint16_t> ids = options.boards;
        if (ids.empty())
            for (int id = 1; id <= options.scenario.boardCount(); ++id)
                ids.push_back(static_cast<std::uint16_t>(id));
        std::vector<std::unique_ptr<detail::FixtureBoard>> boards;
        for (std::size_t slot = 0; slot < ids.size() && ok; ++slot) {
            auto b = std::make_unique<detail::FixtureBoard>();
            b->slot = static_cast<int>(slot);
            b->board = std::make_unique<sim::SimulatedBoard>(options.scenario, ids[slot]);
            // Each port is read at its own moment, so host times interleave.
            b->hostOffsetUs = static_cast<qint64>((slot * 1777) % options.readIntervalUs);
            ok = detail::exec(
                insertBoard,
                {b->slot, QStringLiteral("simulated board %1").arg(ids[slot]), options.startHostUs + b->hostOffsetUs},
                error);
            boards.push_back(std::move(b));
        }

        qint64 frameId = 0;
        std::size_t nextMarker = 0;
        bool parametersRead = false;
        bool thresholdChanged = false;
        std::vector<std::uint8_t> bytes;
        const auto durationUs = static_cast<std::uint64_t>(options.durationS * 1e6);
        for (std::uint64_t t = options.readIntervalUs; t <= durationUs && ok; t += options.readIntervalUs) {
            const double seconds = static_cast<double>(t) / 1e6;
            const bool readParameters = !parametersRead && seconds >= options.parameterReadS;
            const bool changeThreshold =
                !thresholdChanged && options.thresholdChangeS >= 0 && seconds >= options.thresholdChangeS;
            parametersRead = parametersRead || readParameters;
            thresholdChanged = thresholdChanged || changeThreshold;
            for (auto &b : boards) {
                if (readParameters)
                    b->request(proto::ParamListRequest{});
                if (changeThreshold)
                    b->request(proto::ParamSet{"pdoa.threshold_deg", options.thresholdDeg});
                bytes.clear();
                b->board->advanceTo(t, bytes);
                const qint64 hostUs = options.startHostUs + static_cast<qint64>(t) + b->hostOffsetUs;
                for (std::size_t pos = 0; pos + proto::kHeaderBytes <= bytes.size() && ok;) {
                    const std::size_t length = bytes[pos + 2] | static_cast<std::size_t>(bytes[pos + 3]) << 8;
                    const std::size_t size = proto::kHeaderBytes + length + proto::kCrcBytes;
                    const std::span<const std::uint8_t> raw(bytes.data() + pos, size);
                    pos += size;
                    std::optional<proto::DecodedFrame> decoded;
                    b->decoder.feed(raw, [&](proto::DecodedFrame &&frame) { decoded = std::move(frame); });
                    if (!decoded)
                        continue;
                    const auto *info = std::get_if<proto::BoardInfo>(&decoded->message);
                    if (info) {
                        b->info = *info;
                        b->estimator.setBoardInfo(*info);
                        ok = detail::exec(
                                 updateBoard,
                                 {static_cast<int>(info->boardId), QString::fromStdString(info->usbSerial), b->slot},
                                 error) &&
                             detail::exec(insertBoardInfo,
                                          {options.boardInfoFrames ? hostUs : options.startHostUs, b->slot,
                                           QString::fromStdString(boardInfoRecordingJson(*info))},
                                          error);
                        if (!options.boardInfoFrames)
                            continue;
                    }
                    ++frameId;
                    ++tally.frames;
                    ++tally.framesByType[std::string(proto::messageTypeName(decoded->type))];
                    if (tally.firstHostUs == 0)
                        tally.firstHostUs = hostUs;
                    tally.firstHostUs = std::min(tally.firstHostUs, hostUs);
                    tally.lastHostUs = std::max(tally.lastHostUs, hostUs);
                    ok = detail::exec(
                        insertFrame,
                        {frameId, hostUs, static_cast<qint64>(decoded->deviceTimeUs), b->slot,
                         static_cast<int>(decoded->type), static_cast<int>(decoded->seq),
                         QByteArray(reinterpret_cast<const char *>(raw.data()), static_cast<qsizetype>(raw.size()))},
                        error);
                    if (const auto *value = std::get_if<proto::ParamValue>(&decoded->message)) {
                        b->estimator.setParameter(value->name, value->value);
                        const bool changed =
                            b->parameters.count(value->name) && b->parameters[value->name] != value->value;
                        b->parameters[value->name] = value->value;
                        b->parameterCount = std::max(b->parameterCount, value->count);
                        if (changed ||
                            (b->parameters.size() == b->parameterCount && value->index + 1 == value->count)) {
                            const ConfigFile file = makeConfigFile(
                                b->parameters, b->info ? std::optional<std::int32_t>(b->info->boardId) : std::nullopt,
                                "0.4.0");
                            ok = ok &&
                                 detail::exec(insertParameters,
                                              {hostUs, b->slot, QString::fromStdString(formatConfigJson(file))}, error);
                        }
                    } else if (const auto *rpp = std::get_if<proto::RppReport>(&decoded->message)) {
                        NeighbourSample sample = b->estimator.estimate(*rpp, hostUs, decoded->deviceTimeUs);
                        sample.slot = b->slot;
                        std::vector<QVariant> antennaRows{frameId};
                        for (std::size_t n = 0; n < rpp->antennas.size() && ok; ++n) {
                            const proto::AntennaSample &a = rpp->antennas[n];
                            const std::vector<QVariant> values{static_cast<int>(a.i),
                                                               static_cast<int>(a.q),
                                                               static_cast<double>(a.sfdAngleRad),
                                                               detail::nullable(std::isfinite(sample.phaseRad[n])
                                                                                    ? std::optional(sample.phaseRad[n])
                                                                                    : std::nullopt),
                                                               static_cast<int>(a.firstPathIndex),
                                                               static_cast<double>(a.firstPathPowerDbm),
                                                               static_cast<double>(a.rxPowerDbm)};
                            if (version1) {
                                std::vector<QVariant> row{frameId, static_cast<int>(n)};
                                row.insert(row.end(), values.begin(), values.end());
                                ok = detail::exec(insertMeasurement, row, error);
                            } else {
                                antennaRows.insert(antennaRows.end(), values.begin(), values.end());
                            }
                            ++tally.measurements;
                        }
                        if (!version1)
                            ok = ok && detail::exec(insertMeasurement, antennaRows, error);
                        const int boardId = b->info ? b->info->boardId : 0;
                        for (const SessionEstimate &row :
                             {boardEstimateOf(sample, boardId), stationEstimateOf(sample, boardId)}) {
                            ok = ok && detail::exec(insertEstimate,
                                                    {frameId, QString::fromStdString(row.source), row.hostUs,
                                                     row.deviceUs, row.slot, row.boardId, row.neighbourId,
                                                     detail::nullable(row.rangeM), detail::nullable(row.xM),
                                                     detail::nullable(row.yM), detail::nullable(row.zM),
                                                     detail::nullable(row.azDeg), detail::nullable(row.elDeg), row.mask,
                                                     QString::fromStdString(row.status)},
                                                    error);
                            ++tally.estimates;
                        }
                    } else if (const auto *cell = std::get_if<proto::CellMarker>(&decoded->message)) {
                        ok = ok &&
                             detail::exec(insertMarker,
                                          {hostUs, b->slot, QStringLiteral("sweep_cell"),
                                           QVariant(QMetaType::fromType<QString>()),
                                           static_cast<qint64>(cell->cellIndex), static_cast<double>(cell->trueRangeM),
                                           radToDeg(static_cast<double>(cell->panRad)),
                                           radToDeg(static_cast<double>(cell->tiltRad))},
                                          error);
                        ++tally.markers;
                    }
                }
            }
            while (ok && nextMarker < options.userMarkers.size() && options.userMarkers[nextMarker].first <= seconds) {
                ok = detail::exec(insertMarker,
                                  {options.startHostUs + static_cast<qint64>(t), QVariant(QMetaType::fromType<int>()),
                                   QStringLiteral("user"),
                                   QString::fromStdString(options.userMarkers[nextMarker].second),
                                   QVariant(QMetaType::fromType<qint64>()), QVariant(QMetaType::fromType<double>()),
                                   QVariant(QMetaType::fromType<double>()), QVariant(QMetaType::fromType<double>())},
                                  error);
                ++tally.markers;
                ++nextMarker;
            }
        }
        if (ok && options.closed)
            ok = detail::exec(insertMeta,
                              {QString::fromLatin1(session::kMetaClosedUtc), QStringLiteral("2025-06-15T14:20:00Z")},
                              error) &&
                 detail::exec(insertMeta, {QString::fromLatin1(session::kMetaStopReason), QStringLiteral("user")},
                              error);
        if (ok && !db.commit())
            error = db.lastError().text().toStdString();
        for (QSqlQuery *q : {&query, &insertMeta, &insertBoard, &updateBoard, &insertFrame, &insertMeasurement,
                             &insertEstimate, &insertBoardInfo, &insertParameters, &insertMarker})
            *q = QSqlQuery();
        db.close();
    }
    QSqlDatabase::removeDatabase(connection);
    if (counts)
        *counts = tally;
    return error;
}

/// Runs statements on an existing file (to damage or age a fixture); empty
/// on success.
inline std::string execOnFile(const QString &path, const std::vector<QString> &statements)
{
    std::string error;
    const QString connection = detail::nextConnectionName();
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection);
        db.setDatabaseName(path);
        if (!db.open()) {
            error = db.lastError().text().toStdString();
        } else {
            QSqlQuery query(db);
            for (const QString &statement : statements)
                if (error.empty() && !query.exec(statement))
                    error = query.lastError().text().toStdString();
            query = QSqlQuery();
            db.close();
        }
    }
    QSqlDatabase::removeDatabase(connection);
    return error;
}

/// The file offsets of the pages holding `tables` (tables or indexes), in
/// page order, from SQLite's dbstat table; empty when it cannot tell.
inline std::vector<qsizetype> pageOffsetsOf(const QString &path, const std::vector<QString> &tables)
{
    std::vector<qsizetype> offsets;
    const QString connection = detail::nextConnectionName();
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection);
        db.setDatabaseName(path);
        if (db.open()) {
            QSqlQuery query(db);
            QStringList quoted;
            for (const QString &table : tables)
                quoted.append(QLatin1Char('\'') + table + QLatin1Char('\''));
            if (query.exec(QStringLiteral("SELECT pageno, (SELECT page_size FROM pragma_page_size()) FROM dbstat"
                                          " WHERE name IN (%1) ORDER BY pageno")
                               .arg(quoted.join(QLatin1Char(',')))))
                while (query.next())
                    offsets.push_back((query.value(0).toLongLong() - 1) * query.value(1).toLongLong());
            query = QSqlQuery();
            db.close();
        }
    }
    QSqlDatabase::removeDatabase(connection);
    return offsets;
}

inline bool writeBytes(const QString &path, const QByteArray &bytes)
{
    QFile file(path);
    return file.open(QIODevice::WriteOnly | QIODevice::Truncate) && file.write(bytes) == bytes.size();
}

inline QByteArray randomBytes(qsizetype size, std::uint32_t seed)
{
    std::mt19937 rng(seed);
    QByteArray bytes(size, '\0');
    for (char &c : bytes)
        c = static_cast<char>(rng());
    return bytes;
}

/// `bytes` with `size` bytes from `at` on replaced by noise (clamped to the end).
inline QByteArray withNoise(QByteArray bytes, qsizetype at, qsizetype size, std::uint32_t seed)
{
    at = std::clamp<qsizetype>(at, 0, bytes.size());
    size = std::min(size, bytes.size() - at);
    bytes.replace(at, size, randomBytes(size, seed));
    return bytes;
}

inline QByteArray fileBytes(const QString &path)
{
    QFile file(path);
    return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

/// A valid SQLite database of another application.
inline std::string writeForeignDatabase(const QString &path)
{
    QFile::remove(path);
    return execOnFile(path, {QStringLiteral("CREATE TABLE songs (title TEXT, seconds INTEGER)"),
                             QStringLiteral("INSERT INTO songs VALUES ('Blue', 180)")});
}

} // namespace reloki::test
