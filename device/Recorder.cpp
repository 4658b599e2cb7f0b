#include "Recorder.h"

#include "HostClock.h"
#include "OutputFile.h"
#include "RecorderFileLock.h"
#include "RecorderWorker.h"

#include <QDeadlineTimer>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLoggingCategory>
#include <QThread>

#include <chrono>
#include <future>

Q_LOGGING_CATEGORY(lcRecorder, "reloki.device.recorder", QtWarningMsg)

namespace reloki {

namespace {

// SQLite's companions of a database file: an orphaned write-ahead log next
// to a new file would be replayed into it.
const std::array<QString, 3> kCompanionSuffixes{QStringLiteral("-wal"), QStringLiteral("-shm"),
                                                QStringLiteral("-journal")};

// What a path that is not a regular file names ("a character device");
// nullopt for a regular file, or when nothing is there.
std::optional<QString> specialFileKind(const QString &path)
{
    const std::optional<std::string> kind = nonRegularFileKind(QFile::encodeName(path).toStdString());
    return kind ? std::optional(QString::fromStdString(*kind)) : std::nullopt;
}

std::optional<QString> removeFile(const QString &path)
{
    QFile file(path);
    if (!QFileInfo(path).exists() && !QFileInfo(path).isSymLink())
        return std::nullopt;
    if (file.remove())
        return std::nullopt;
    return QStringLiteral("%1 cannot be removed (%2)").arg(path, file.errorString());
}

} // namespace

Recorder::Recorder(QObject *parent) : QObject(parent), m_inbox(std::make_shared<RecorderInbox>())
{
    qRegisterMetaType<RecorderStats>();
}

Recorder::~Recorder() { shutdownThread(QStringLiteral("user")); }

std::optional<QString> Recorder::start(const QString &path, const RecorderOptions &options)
{
    if (isRecording())
        return QStringLiteral("already recording to %1").arg(m_path);
    shutdownThread({}); // what is left of a recording that failed
    auto cannot = [&path](const QString &cause) { return QStringLiteral("cannot record to %1: %2").arg(path, cause); };
    if (path.isEmpty())
        return QStringLiteral("cannot record: no file name given");

    const QFileInfo file(path);
    const QString folder = file.absolutePath();
    if (!QFileInfo(folder).isDir())
        return cannot(QStringLiteral("the folder %1 does not exist").arg(QDir::toNativeSeparators(folder)));
    if (const std::optional<QString> kind = specialFileKind(path))
        return cannot(QStringLiteral("%1 is %2, not a file: a recording must be a regular file").arg(path, *kind));
    if (options.append && !file.exists())
        return cannot(QStringLiteral("there is no such file to continue"));

    // Another recorder's file is refused, overwrite or not: replacing it
    // would lose that whole recording while its recorder wrote on.
    std::unique_ptr<RecorderFileLock> held;
    if (file.exists()) {
        auto locked = RecorderFileLock::lockExisting(path);
        if (const QString *problem = std::get_if<QString>(&locked))
            return cannot(*problem);
        held = std::move(std::get<std::unique_ptr<RecorderFileLock>>(locked));
    }
    if (!options.append && (file.exists() || file.isSymLink()) && !options.overwrite)
        return cannot(QStringLiteral("the file exists already"));
    // A symlink stays and names the new file, made where its old target
    // was; SQLite names the companions after the target too.
    const QString target = file.exists() ? file.canonicalFilePath() : path;
    if (options.append) {
        // Its write-ahead log may hold committed batches: it stays.
        if (!file.isWritable())
            return cannot(QStringLiteral("it is not writable"));
    } else {
        if (const std::optional<QString> problem = removeFile(target))
            return cannot(*problem);
        for (const QString &suffix : kCompanionSuffixes) {
            if (const std::optional<QString> problem = removeFile(target + suffix))
                return cannot(*problem);
        }
        auto created = RecorderFileLock::createNew(target);
        if (const QString *problem = std::get_if<QString>(&created))
            return cannot(*problem);
        held = std::move(std::get<std::unique_ptr<RecorderFileLock>>(created));
    }
    m_fileLock = std::move(held);

    {
        const std::lock_guard lock(m_inbox->itemsMutex);
        m_inbox->items.clear();
        m_inbox->overflowed = false;
    }
    m_path = path;
    m_thread = new QThread;
    m_thread->setObjectName(QStringLiteral("recorder"));
    m_worker = new RecorderWorker(m_inbox);
    m_worker->moveToThread(m_thread);
    connect(m_worker, &RecorderWorker::failed, this, &Recorder::onWorkerFailed);
    connect(m_worker, &RecorderWorker::batchWritten, this, &Recorder::statsChanged);
    m_thread->start();

    // The connection must be made in the thread that uses it.
    auto result = std::make_shared<std::promise<std::optional<QString>>>();
    std::future<std::optional<QString>> opened = result->get_future();
    RecorderWorker *worker = m_worker;
    const RecorderFileLock *fileLock = m_fileLock.get();
    QMetaObject::invokeMethod(worker, [worker, path, options, fileLock, result] {
        result->set_value(worker->open(path, options, fileLock));
    });
    std::optional<QString> problem;
    if (opened.wait_for(std::chrono::milliseconds(kOpenTimeoutMs)) != std::future_status::ready)
        problem = cannot(QStringLiteral("creating the file took longer than %1 s").arg(kOpenTimeoutMs / 1000));
    else
        problem = opened.get();
    if (problem) {
        shutdownThread({});
        // Nothing was recorded: the half-made file goes too (a file being
        // continued is the user's and stays).
        if (!options.append) {
            removeFile(target);
            for (const QString &suffix : kCompanionSuffixes)
                removeFile(target + suffix);
        }
    } else {
        m_slotOffset = options.append ? worker->slotOffset() : 0;
        const std::lock_guard lock(m_inbox->itemsMutex);
        m_inbox->wakeWorker = [worker] {
            QMetaObject::invokeMethod(worker, &RecorderWorker::flush, Qt::QueuedConnection);
        };
    }
    return problem;
}

bool Recorder::canReplace(const QString &path)
{
    const QFileInfo file(path);
    if (!file.exists())
        return file.isSymLink();
    return !specialFileKind(path) &&
           std::holds_alternative<std::unique_ptr<RecorderFileLock>>(RecorderFileLock::lockExisting(path));
}

bool Recorder::stop(const QString &reason, int timeoutMs)
{
    if (!m_thread)
        return false;
    return shutdownThread(reason, timeoutMs);
}

bool Recorder::shutdownThread(const std::optional<QString> &closeReason, int timeoutMs)
{
    if (!m_thread)
        return true;
    m_inbox->accepting.store(false);
    {
        // Before the worker goes: a producer wakes it under this lock.
        const std::lock_guard lock(m_inbox->itemsMutex);
        m_inbox->wakeWorker = nullptr;
    }
    RecorderWorker *worker = m_worker;
    QThread *thread = m_thread;
    m_worker = nullptr;
    m_thread = nullptr;
    auto closed = std::make_shared<std::atomic<bool>>(false);
    // quit() comes from inside, after the last batch: an event loop told to
    // quit from outside may stop before running what was posted to it.
    QMetaObject::invokeMethod(worker, [worker, thread, closeReason, closed] {
        if (closeReason)
            closed->store(worker->close(*closeReason));
        delete worker;
        thread->quit();
    });
    if (thread->wait(QDeadlineTimer(timeoutMs))) {
        delete thread;
        m_fileLock.reset(); // the file is closed: another recorder may have it
        return closed->load();
    }
    // Destroying a running QThread aborts, and terminate() could leave
    // SQLite's locks held; the thread is left to the process exit instead,
    // and so is the file's lock (closing it would drop SQLite's locks).
    qCWarning(lcRecorder) << "the recorder thread did not stop within" << timeoutMs << "ms; leaving it";
    static_cast<void>(m_fileLock.release());
    return false;
}

void Recorder::onWorkerFailed(const QString &message)
{
    shutdownThread({});
    emit failed(message);
}

bool Recorder::isRecording() const { return m_inbox->snapshot().recording; }

RecorderStats Recorder::stats() const { return m_inbox->snapshot(); }

void Recorder::recordBoard(int slot, const QString &link, const std::optional<proto::BoardInfo> &info)
{
    if (m_inbox->accepting.load(std::memory_order_relaxed))
        m_inbox->push(RecorderBoardItem{fileSlot(slot), hostTimeUs(), link, info});
}

void Recorder::recordFrame(int slot, const BoardFrame &frame, const NeighbourSample *sample)
{
    if (!m_inbox->accepting.load(std::memory_order_relaxed))
        return;
    RecorderFrameItem item{fileSlot(slot), frame, std::nullopt};
    if (sample)
        item.station.emplace(*sample);
    m_inbox->push(std::move(item));
}

void Recorder::addMarker(const QString &note, std::optional<int> slot)
{
    queueMarker(session::kMarkerUser, hostTimeUs(), slot, note);
}

void Recorder::markLinkLost(int slot, const QString &link, qint64 hostUs)
{
    queueMarker(session::kMarkerLinkLost, hostUs, slot, link);
}

void Recorder::markLinkBack(int slot, const QString &link, qint64 hostUs)
{
    queueMarker(session::kMarkerLinkBack, hostUs, slot, link);
}

void Recorder::addSweepPlan(int slot, const QString &planJson, qint64 hostUs)
{
    queueMarker(session::kMarkerSweepPlan, hostUs, slot, planJson);
}

void Recorder::addRigCell(int slot, std::uint32_t cellIndex, double trueRangeM, double panDeg, double tiltDeg,
                          qint64 hostUs)
{
    RecorderMarkerItem item{hostUs, fileSlot(slot), QString(), session::kMarkerRigCell};
    item.cellIndex = cellIndex;
    item.trueRangeM = trueRangeM;
    item.panDeg = panDeg;
    item.tiltDeg = tiltDeg;
    queueMarker(std::move(item));
}

void Recorder::endSweepCell(int slot, std::uint32_t cellIndex, qint64 hostUs)
{
    RecorderMarkerItem item{hostUs, fileSlot(slot), QString(), session::kMarkerSweepCellEnd};
    item.cellIndex = cellIndex;
    queueMarker(std::move(item));
}

void Recorder::recordSwarmPoses(const std::vector<SwarmPose> &poses)
{
    for (const SwarmPose &pose : poses) {
        if (!m_inbox->accepting.load(std::memory_order_relaxed))
            return;
        m_inbox->push(RecorderSwarmPoseItem{pose});
    }
}

void Recorder::queueMarker(const char *kind, qint64 hostUs, std::optional<int> slot, const QString &note)
{
    queueMarker(RecorderMarkerItem{hostUs, slot ? std::optional<int>(fileSlot(*slot)) : std::nullopt, note, kind});
}

void Recorder::queueMarker(RecorderMarkerItem item)
{
    if (m_inbox->accepting.load(std::memory_order_relaxed))
        m_inbox->push(std::move(item));
}

} // namespace reloki
