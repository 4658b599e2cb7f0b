#pragma once

// The Recorder's writing side, on the recorder thread. Only Recorder.cpp
// and the worker itself include this header (and the recorder's own
// RecorderInbox.h, RowBatch.h, RecorderSchema.h and SqliteErrors.h).

#include "Recorder.h"
#include "RecorderInbox.h"
#include "RowBatch.h"
#include "SessionSchema.h"

#include <QElapsedTimer>
#include <QLoggingCategory>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QString>
#include <QTimer>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

Q_DECLARE_LOGGING_CATEGORY(lcRecorder)

namespace reloki {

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
    bool writeItem(const RecorderSwarmPoseItem &item, BatchCounts &counts);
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
    QSqlQuery m_insertSwarmPose;
    QSqlQuery m_insertMeta;

    std::map<int, SlotState> m_slots;
    std::vector<RecorderItem> m_batch;
    std::vector<std::uint8_t> m_frameBytes;
    std::int64_t m_nextFrameId = 1;
    int m_slotOffset = 0;
};

} // namespace reloki
