#pragma once

#include "BoardSession.h"
#include "Messages.h"
#include "NeighbourSample.h"
#include "SwarmPose.h"

#include <QMetaType>
#include <QObject>
#include <QString>

#include <memory>
#include <optional>
#include <vector>

class QThread;

namespace reloki {

class RecorderFileLock;
class RecorderWorker;
struct RecorderInbox;
struct RecorderMarkerItem;

/// While recording, committed batches are checkpointed from the write-ahead
/// log into the file this often (and once the schema is made): a damaged or
/// lost log loses at most this interval of the recording.
inline constexpr int kRecorderCheckpointIntervalMs = 10'000;

struct RecorderOptions {
    /// meta.application; empty: the running program's name and version.
    QString application;
    /// Replace an existing file at the path instead of refusing.
    bool overwrite = false;
    /// Continue an existing session file of this schema instead of creating
    /// one (the sweep wizard's resume): its rows stay, new frames follow
    /// its last, and this run's boards get slots after its last slot so
    /// nothing recorded before is confused with them. The file is
    /// incomplete (no closed_utc) until this run closes it.
    bool append = false;
    /// Queued rows are written in one transaction at most this often.
    int batchIntervalMs = 250;
    /// Committed batches are checkpointed into the file this often (a test
    /// makes it short).
    int checkpointIntervalMs = kRecorderCheckpointIntervalMs;
    /// Caps the file at this many database pages (SQLite max_page_count),
    /// so a test can fill it like a full disk; 0: no cap.
    int maxPageCount = 0;
};

/// What a recording has written so far, for an indicator.
struct RecorderStats {
    bool recording = false;
    quint64 framesWritten = 0;
    quint64 estimatesWritten = 0; ///< rows of both sources
    quint64 markersWritten = 0;
    /// The file's size as it is once closed: while recording, the database's
    /// pages (those still in the write-ahead log included, not the log's
    /// reused ones); after closing, the file.
    qint64 bytesOnDisk = 0;
    double durationS = 0.0; ///< since start, up to now or the stop
};

/// Records one session to one SQLite file (device/SessionSchema.h, docs/
/// file-formats.md "Session recording"). The file is written by a worker on
/// a thread of its own, in one transaction per batch at most every
/// batchIntervalMs, so a killed process leaves a file that opens and holds
/// every finished batch. The record* and addMarker calls are thread-safe
/// and cheap: they copy into a bounded in-memory queue. Any write error
/// stops the recording, leaves what was committed intact and is reported
/// once through failed(); the callers (the live pipeline) go on.
class Recorder : public QObject {
    Q_OBJECT
public:
    /// start() waits at most this long for the file to be created; stop()
    /// waits at most this long (by default) for the last batch and the
    /// thread: long enough for a full queue on a slow disk, bounded for a
    /// wedged one.
    static constexpr int kOpenTimeoutMs = 10'000;
    static constexpr int kShutdownTimeoutMs = 10'000;
    /// Rows queued beyond this mean the disk cannot keep up: the recording
    /// stops with an error rather than growing without bound.
    static constexpr std::size_t kMaxQueuedItems = 256 * 1024;
    /// This many items waiting wake the writer before its batch interval:
    /// a burst (a fast replay, a bench) is written while it arrives.
    static constexpr std::size_t kWakeItems = 4096;

    explicit Recorder(QObject *parent = nullptr);
    /// Stops (reason "user") when still recording.
    ~Recorder() override;

    /// Creates `path` (schema, meta) and starts recording; nullopt on
    /// success, else why not (naming the file): its folder is missing or
    /// not writable, it exists already, it is not a regular file (a device,
    /// a FIFO), another recorder has it, SQLite refused it. The file stays
    /// locked (RecorderFileLock) until the recording ends: a second
    /// recorder of it is refused, with overwrite or not. A symlink is
    /// followed: overwrite replaces the regular file it names and keeps it.
    std::optional<QString> start(const QString &path, const RecorderOptions &options = {});
    /// Whether start() with overwrite would replace what is at `path`: a
    /// regular file (or a symlink to one, or to nothing) no recorder has.
    static bool canReplace(const QString &path);
    /// Writes what is queued, marks the file complete (closed_utc,
    /// stop_reason) and closes it. False when the last batch failed (then
    /// failed() was emitted) or the thread did not finish within
    /// `timeoutMs` (then the file keeps every earlier batch, not complete).
    bool stop(const QString &reason = QStringLiteral("user"), int timeoutMs = kShutdownTimeoutMs);

    bool isRecording() const;
    QString path() const { return m_path; }
    /// Thread-safe.
    RecorderStats stats() const;

    // Thread-safe inputs, in the order the session saw them.
    /// A board the session has (slot = station index), with its info when
    /// known: a boards row, and a board_info row when the info is new.
    void recordBoard(int slot, const QString &link, const std::optional<proto::BoardInfo> &info);
    /// One frame of a board; for an RPP report, its sample (the station's
    /// recomputation beside the board's estimate) fills measurements and
    /// estimates. Board info, parameter echoes and cell markers also fill
    /// their tables.
    void recordFrame(int slot, const BoardFrame &frame, const NeighbourSample *sample = nullptr);
    /// A user marker at the current host time.
    void addMarker(const QString &note, std::optional<int> slot = std::nullopt);
    /// The sweep wizard's markers (SessionSchema.h): the plan's JSON, a
    /// cell the user set the rig to (from the readings after `hostUs`), and
    /// the end of a cell's capture (the readings before `hostUs` are its
    /// last). `slot` is the board on the rig, as the pipeline numbers it.
    void addSweepPlan(int slot, const QString &planJson, qint64 hostUs);
    void addRigCell(int slot, std::uint32_t cellIndex, double trueRangeM, double panDeg, double tiltDeg, qint64 hostUs);
    void endSweepCell(int slot, std::uint32_t cellIndex, qint64 hostUs);
    /// Swarm poses of one update (every board placed in the reference
    /// board's frame, or why not): swarm_poses rows at each pose's host time.
    void recordSwarmPoses(const std::vector<SwarmPose> &poses);
    /// The pipeline's slot `slot` is this slot in the file (appending: after
    /// the slots the file had).
    int fileSlot(int slot) const { return slot + m_slotOffset; }

    /// A board's link went away (the port vanished) or came back (the port
    /// opened again): a `link_lost` or `link_back` marker at `hostUs`,
    /// `note` the link's name. Between the two the board's frames are
    /// missing, not delayed.
    void markLinkLost(int slot, const QString &link, qint64 hostUs);
    void markLinkBack(int slot, const QString &link, qint64 hostUs);

signals:
    /// The recording stopped on an error; names the file and the cause.
    /// Emitted once, in the thread the Recorder lives in.
    void failed(const QString &message);
    /// After each batch written (in the Recorder's thread).
    void statsChanged(const reloki::RecorderStats &stats);

private:
    void onWorkerFailed(const QString &message);
    /// A markers row of `kind` (SessionSchema.h).
    void queueMarker(const char *kind, qint64 hostUs, std::optional<int> slot, const QString &note);
    void queueMarker(RecorderMarkerItem item);
    /// Ends the worker thread, after closing the file cleanly when
    /// `closeReason` is set; true when that close succeeded.
    bool shutdownThread(const std::optional<QString> &closeReason, int timeoutMs = kShutdownTimeoutMs);

    QThread *m_thread = nullptr;
    RecorderWorker *m_worker = nullptr;
    /// Held from start() until the worker has closed the file.
    std::unique_ptr<RecorderFileLock> m_fileLock;
    std::shared_ptr<RecorderInbox> m_inbox;
    QString m_path;
    int m_slotOffset = 0; ///< appending: the first slot after the file's
};

} // namespace reloki

Q_DECLARE_METATYPE(reloki::RecorderStats)
