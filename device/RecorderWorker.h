#pragma once

// The Recorder's writing side, on the recorder thread. Only Recorder.cpp
// and the worker itself include this header.

#include "Recorder.h"
#include "SessionSchema.h"

#include <QElapsedTimer>
#include <QLoggingCategory>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QString>
#include <QTimer>

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <initializer_list>
#include <variant>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

Q_DECLARE_LOGGING_CATEGORY(lcRecorder)

namespace reloki {

struct RecorderBoardItem {
    int slot = 0;
    qint64 hostUs = 0;
    QString link;
    std::optional<proto::BoardInfo> info;
};

/// What a recording keeps of the station's sample of one RPP (a fraction
/// of a NeighbourSample, so the queue stays small).
struct RecordedStationEstimate {
    std::uint16_t boardId = 0;
    std::array<double, 4> phaseRad{};
    BearingStatus status = BearingStatus::TooFewRows;
    std::uint8_t mask = 0;
    AzEl azEl;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    bool hasPosition = false; ///< a bearing and a range

    explicit RecordedStationEstimate(const NeighbourSample &sample);
};

struct RecorderFrameItem {
    int slot = 0;
    BoardFrame frame;
    std::optional<RecordedStationEstimate> station;
};

struct RecorderMarkerItem {
    qint64 hostUs = 0;
    std::optional<int> slot;
    QString note;
    const char *kind = session::kMarkerUser;
    /// The cell fields (rig_cell, sweep_cell_end); NULL when unset.
    std::optional<std::uint32_t> cellIndex = std::nullopt;
    std::optional<double> trueRangeM = std::nullopt;
    std::optional<double> panDeg = std::nullopt;
    std::optional<double> tiltDeg = std::nullopt;
};

using RecorderItem = std::variant<RecorderBoardItem, RecorderFrameItem, RecorderMarkerItem>;

/// What the producers (any thread) and the worker share.
struct RecorderInbox {
    /// False until the file is open, and again once stopped or failed: then
    /// the producers' calls return at once.
    std::atomic<bool> accepting{false};

    std::mutex itemsMutex;
    std::vector<RecorderItem> items; ///< in arrival order
    bool overflowed = false;
    /// Asks the worker for a batch before its timer does (set and cleared
    /// under itemsMutex by the Recorder, so it never outlives the worker).
    std::function<void()> wakeWorker; ///< at Recorder::kWakeItems waiting

    mutable std::mutex statsMutex;
    RecorderStats stats;
    qint64 startedUs = 0;
    qint64 stoppedUs = 0;

    /// Queues one item unless stopped; past the bound, stops accepting and
    /// flags the overflow for the worker to report.
    void push(RecorderItem item);
    RecorderStats snapshot() const;
};

/// One column's value in a RowBatch: NULL, an integer, a real, a text that
/// outlives the batch (a literal) or bytes the batch copies.
struct SqlValue {
    enum class Kind : std::uint8_t { Null, Integer, Real, StaticText, Bytes };

    static SqlValue null() { return {}; }
    static SqlValue integer(std::int64_t value) { return {Kind::Integer, value, 0.0, nullptr, 0}; }
    static SqlValue real(double value) { return {Kind::Real, 0, value, nullptr, 0}; }
    /// NULL when `present` is false.
    static SqlValue nullableReal(bool present, double value) { return present ? real(value) : null(); }
    static SqlValue staticText(std::string_view text) { return {Kind::StaticText, 0, 0.0, text.data(), text.size()}; }
    static SqlValue bytes(const std::uint8_t *data, std::size_t size)
    {
        return {Kind::Bytes, 0, 0.0, reinterpret_cast<const char *>(data), size};
    }

    Kind kind = Kind::Null;
    std::int64_t i64 = 0; ///< the integer; for queued bytes, their offset in the batch's copy
    double f64 = 0.0;
    const char *data = nullptr;
    std::size_t size = 0;
};

/// Rows of one table inserted `rowsPerStatement` at a time through SQLite's
/// own API on the Qt connection's handle: the hot path of a recording,
/// where Qt's QVariant binding cost more than SQLite's writing. SQLite's
/// cost per statement is paid once per `rowsPerStatement` rows.
class RowBatch {
public:
    RowBatch() = default;
    RowBatch(const RowBatch &) = delete;
    RowBatch &operator=(const RowBatch &) = delete;
    ~RowBatch();

    /// Prepares the statements on `db` (the connection's sqlite3 handle);
    /// false with the reason in `error`.
    bool prepare(sqlite3 *db, const char *table, const std::vector<std::string> &columns, int rowsPerStatement,
                 QString &error);
    /// Queues one row (one value per column); writes when a statement is full.
    bool add(std::span<const SqlValue> row, QString &error);
    bool add(std::initializer_list<SqlValue> row, QString &error)
    {
        return add(std::span(row.begin(), row.end()), error);
    }
    /// Writes the rows still queued.
    bool flush(QString &error);
    /// Forgets the queued rows (a failed batch).
    void discard();
    /// Forgets the queued rows and the statements.
    void reset();

private:
    bool write(sqlite3_stmt *statement, std::size_t firstValue, std::size_t values, QString &error);

    sqlite3 *m_db = nullptr;
    sqlite3_stmt *m_full = nullptr;   ///< rowsPerStatement rows
    sqlite3_stmt *m_single = nullptr; ///< one row, for what is left at the end of a batch
    std::size_t m_columns = 0;
    std::size_t m_rowsPerStatement = 1;
    std::vector<SqlValue> m_values;
    std::vector<char> m_bytes; ///< the queued rows' bytes values
};

class RecorderWorker : public QObject {
    Q_OBJECT
public:
    explicit RecorderWorker(std::shared_ptr<RecorderInbox> inbox, QObject *parent = nullptr);
    ~RecorderWorker() override;

    /// Opens the (new, empty) file, creates the schema and meta, starts
    /// the batch timer. Nullopt on success, else why not. `fileLock` (the
    /// Recorder's, outliving the worker) is what each batch checks the
    /// path still names.
    std::optional<QString> open(const QString &path, const RecorderOptions &options, const RecorderFileLock *fileLock);
    /// After an appending open: the first slot after the file's own.
    int slotOffset() const { return m_slotOffset; }
    /// The last batch and the closing meta in one transaction, then closes.
    /// False when that failed (failed() was emitted).
    bool close(const QString &reason);
    /// Writes what is queued now (the batch timer's tick, or a producer's
    /// wake when many items wait).
    void flush();

signals:
    void failed(const QString &message);
    void batchWritten(const reloki::RecorderStats &stats);

private:
    struct SlotState {
        std::optional<proto::BoardInfo> info;
        std::map<std::string, proto::ParamWireValue> parameters;
        std::uint16_t parameterCount = 0;
        bool parametersChanged = false;
        qint64 parametersHostUs = 0;
    };
    struct BatchCounts {
        quint64 frames = 0;
        quint64 estimates = 0;
        quint64 markers = 0;
    };

    /// One transaction: the queued items, then the closing meta when
    /// `closeReason` is set. False (and the transaction rolled back) on error.
    bool writeBatch(const QString *closeReason);
    bool writeItem(const RecorderBoardItem &item, BatchCounts &counts);
    bool writeItem(const RecorderFrameItem &item, BatchCounts &counts);
    bool writeItem(const RecorderMarkerItem &item, BatchCounts &counts);
    bool writeMeasurements(std::int64_t frameId, const proto::RppReport &rpp, const RecordedStationEstimate *station);
    bool writeEstimates(std::int64_t frameId, int slot, const BoardFrame &frame, const proto::RppReport &rpp,
                        const RecordedStationEstimate *station, BatchCounts &counts);
    bool writeBoardInfo(int slot, qint64 hostUs, const proto::BoardInfo &info);
    bool writeParameterSnapshots();
    bool ensureBoardRow(int slot, qint64 hostUs);
    /// False (the error set) for a slot beyond session::kMaxBoards.
    bool withinBoardLimit(int slot);
    /// Folds the write-ahead log into the file (PRAGMA wal_checkpoint).
    bool checkpoint();
    /// checkpoint() once the interval has passed since the last one and a
    /// batch was committed since; false (reported) when it failed.
    bool checkpointWhenDue();
    /// At a clean close: the file leaves WAL mode, so no -wal or -shm stay
    /// beside it and it opens on read-only media.
    void leaveWalMode();
    bool writeMeta(const char *key, const QString &value);
    /// Appending: checks the file's schema and takes its next frame id and
    /// slot; nullopt when it can be continued.
    std::optional<QString> continueFile();
    bool run(QSqlQuery &query);
    bool prepare(QSqlQuery &query, const QString &sql);
    /// Stops for good on a write error: rolls back, closes, reports once.
    void fail(const QString &cause);
    /// Finalises every prepared statement (a journal mode change needs none).
    void releaseStatements();
    void closeDatabase();
    qint64 bytesOnDisk() const;

    std::shared_ptr<RecorderInbox> m_inbox;
    RecorderOptions m_options;
    QString m_path;
    QString m_connectionName;
    QSqlDatabase m_db;
    QTimer m_batchTimer;
    QElapsedTimer m_sinceCheckpoint;
    bool m_committedSinceCheckpoint = false;
    QString m_lastSqlError;
    bool m_open = false;
    const RecorderFileLock *m_fileLock = nullptr;

    RowBatch m_frames;
    RowBatch m_measurements;
    RowBatch m_estimates;
    QSqlQuery m_insertBoard;
    QSqlQuery m_updateBoard;
    QSqlQuery m_insertBoardInfo;
    QSqlQuery m_insertParameters;
    QSqlQuery m_insertMarker;
    QSqlQuery m_insertMeta;

    std::map<int, SlotState> m_slots;
    std::vector<RecorderItem> m_batch;
    std::vector<std::uint8_t> m_frameBytes;
    std::int64_t m_nextFrameId = 1;
    int m_slotOffset = 0;
};

} // namespace reloki
