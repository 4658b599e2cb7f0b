// `reloki record` as a user runs it: the real binary recording the
// in-process simulated boards to a real file, stopped by duration, by
// SIGTERM, by kill -9 and by a file size limit; the file is then opened
// with plain QSQLITE, as any reader would. Across unplugs, `reloki record
// --port` of a `reloki sim --pty` board.
#include "RecordedFile.h"
#include "RelokiRun.h"
#include "SessionSchema.h"
#include "SimProcess.h"
#include "WaitFor.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <csignal>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

using reloki::test::CliRun;
using reloki::test::describe;
using reloki::test::RecordedFile;
using reloki::test::runReloki;
using reloki::test::waitFor;
namespace session = reloki::session;

namespace {

/// What a `reloki record` started with start() did, once it ends.
CliRun finish(QProcess &process, int timeoutMs)
{
    EXPECT_TRUE(process.waitForFinished(timeoutMs)) << "reloki record did not finish";
    CliRun run;
    run.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
    run.out = QString::fromUtf8(process.readAllStandardOutput());
    run.err = QString::fromUtf8(process.readAllStandardError());
    return run;
}

/// `reloki record ARGS`, left running.
void start(QProcess &process, const QStringList &arguments)
{
    process.start(QStringLiteral(RELOKI_CLI), QStringList{QStringLiteral("record")} + arguments);
}

/// `reloki record --simulate --output PATH`, until stopped.
void startSimulated(QProcess &process, const QString &path)
{
    start(process, {QStringLiteral("--simulate"), QStringLiteral("--output"), path});
}

CliRun record(const QStringList &arguments)
{
    return runReloki(QStringList{QStringLiteral("record")} + arguments, 60'000);
}

/// `reloki record --simulate --duration S [MORE] --output PATH` to the end.
CliRun recordSimulated(const QString &path, int seconds, const QStringList &more = {})
{
    return record(QStringList{QStringLiteral("--simulate"), QStringLiteral("--duration"), QString::number(seconds)} +
                  more + QStringList{QStringLiteral("--output"), path});
}

/// Frames committed so far in a file another process is writing (WAL lets
/// a reader in beside the writer); 0 before the file has its tables.
qint64 committedFrames(const QString &path)
{
    RecordedFile file(path);
    return file.opened() ? file.count(QStringLiteral("frames")) : 0;
}

/// startSimulated, until the file holds a committed batch.
bool startSimulatedUntilTheFirstBatch(QProcess &process, const QString &path)
{
    startSimulated(process, path);
    return waitFor([&] { return committedFrames(path) > 0; }, 30'000);
}

} // namespace

TEST(RecordCli, RecordsTheSimulatedBoardsForADurationAndClosesTheFile)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("session.db"));
    const CliRun run = recordSimulated(path, 3);
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.out.startsWith(QStringLiteral("recorded "))) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("from 3 boards"))) << describe(run);
    EXPECT_TRUE(run.out.contains(path)) << describe(run);
    EXPECT_EQ(run.out.count(QLatin1Char('\n')), 1) << describe(run);

    RecordedFile file(path);
    ASSERT_TRUE(file.opened());
    EXPECT_EQ(file.integrity(), QStringLiteral("ok"));
    EXPECT_EQ(file.meta(session::kMetaSchemaVersion), QString::number(session::kSchemaVersion));
    EXPECT_TRUE(file.meta(session::kMetaApplication).startsWith(QStringLiteral("reloki")));
    EXPECT_TRUE(file.hasMeta(session::kMetaCreatedUtc));
    EXPECT_TRUE(file.hasMeta(session::kMetaClosedUtc));
    EXPECT_EQ(file.meta(session::kMetaStopReason), QStringLiteral("duration"));
    EXPECT_EQ(file.count(QStringLiteral("boards")), 3);
    EXPECT_EQ(file.value(QStringLiteral("SELECT board_id FROM boards WHERE slot = 0")).toInt(),
              3); // the receiver first
    EXPECT_EQ(file.count(QStringLiteral("board_info")), 3);
    EXPECT_GT(file.count(QStringLiteral("frames WHERE type = 2")), 10);
    EXPECT_EQ(file.undecodableFrames(), 0);
    const qint64 rpp = file.count(QStringLiteral("frames WHERE type = 2"));
    EXPECT_EQ(file.count(QStringLiteral("estimates")), 2 * rpp);
    EXPECT_EQ(file.count(QStringLiteral("measurements")), 4 * rpp);
    EXPECT_TRUE(run.out.contains(QStringLiteral("%1 estimates").arg(2 * rpp))) << describe(run);
}

TEST(RecordCli, SigtermStopsAndClosesTheFileCleanly)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("session.db"));
    QProcess process;
    ASSERT_TRUE(startSimulatedUntilTheFirstBatch(process, path));
    process.terminate();
    const CliRun run = finish(process, 10'000);
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    RecordedFile file(path);
    EXPECT_TRUE(file.hasMeta(session::kMetaClosedUtc));
    EXPECT_EQ(file.meta(session::kMetaStopReason), QStringLiteral("user"));
}

TEST(RecordCli, KillNineLeavesAFileThatOpensWithEveryCommittedBatch)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("session.db"));
    QProcess process;
    ASSERT_TRUE(startSimulatedUntilTheFirstBatch(process, path));
    // More than a second of recording, then what was committed just before
    // the kill is looked at: the file must hold at least that.
    waitFor([] { return false; }, 1200);
    qint64 seenBeforeKill = 0;
    ASSERT_TRUE(waitFor([&] { return (seenBeforeKill = committedFrames(path)) > 0; }, 5'000));
    process.kill(); // SIGKILL: no handler, no last batch, no closing meta
    ASSERT_TRUE(process.waitForFinished(10'000));
    ASSERT_EQ(process.exitStatus(), QProcess::CrashExit);

    RecordedFile file(path);
    ASSERT_TRUE(file.opened());
    EXPECT_EQ(file.integrity(), QStringLiteral("ok"));
    EXPECT_EQ(file.meta(session::kMetaSchemaVersion), QString::number(session::kSchemaVersion));
    EXPECT_TRUE(file.hasMeta(session::kMetaCreatedUtc));
    EXPECT_FALSE(file.hasMeta(session::kMetaClosedUtc)); // not complete
    EXPECT_GE(file.count(QStringLiteral("frames")), seenBeforeKill);
    EXPECT_EQ(file.undecodableFrames(), 0);
    // Batches are whole: every RPP frame has its measurements and estimates.
    const qint64 rpp = file.count(QStringLiteral("frames WHERE type = 2"));
    EXPECT_GT(rpp, 0);
    EXPECT_EQ(file.count(QStringLiteral("measurements")), 4 * rpp);
    EXPECT_EQ(file.count(QStringLiteral("estimates")), 2 * rpp);
}

TEST(RecordCli, AFullDiskStopsWithOneClearErrorAndAFileThatOpens)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("session.db"));
    QProcess process;
    // A real write failure: the kernel refuses to grow any file of the
    // process past 160 KiB (EFBIG), as a full disk refuses more blocks.
    process.setChildProcessModifier([] {
        std::signal(SIGXFSZ, SIG_IGN);
        const rlimit limit{160 * 1024, 160 * 1024};
        setrlimit(RLIMIT_FSIZE, &limit);
    });
    start(process, {QStringLiteral("--simulate"), QStringLiteral("--duration"), QStringLiteral("120"),
                    QStringLiteral("--output"), path});
    const CliRun run = finish(process, 100'000);
    ASSERT_EQ(run.exitCode, 1) << describe(run);
    EXPECT_TRUE(run.err.contains(QStringLiteral("recording to %1 stopped").arg(path))) << describe(run);
    EXPECT_TRUE(run.err.contains(QStringLiteral("disk is full")) ||
                run.err.contains(QStringLiteral("disk write failed")))
        << describe(run);
    EXPECT_EQ(run.err.count(QStringLiteral("stopped")), 1) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("not closed cleanly"))) << describe(run);

    RecordedFile file(path);
    ASSERT_TRUE(file.opened());
    EXPECT_EQ(file.integrity(), QStringLiteral("ok"));
    EXPECT_FALSE(file.hasMeta(session::kMetaClosedUtc));
    EXPECT_GT(file.count(QStringLiteral("frames")), 0);
    EXPECT_EQ(file.undecodableFrames(), 0);
}

TEST(RecordCli, AMissingOrUnwritableFolderIsAClearErrorWithExitOne)
{
    QTemporaryDir dir;
    const QString missing = dir.filePath(QStringLiteral("no-such-folder/session.db"));
    const CliRun noFolder = recordSimulated(missing, 1);
    EXPECT_EQ(noFolder.exitCode, 1) << describe(noFolder);
    EXPECT_TRUE(noFolder.err.contains(QStringLiteral("does not exist"))) << describe(noFolder);
    EXPECT_TRUE(noFolder.err.contains(missing)) << describe(noFolder);
    EXPECT_TRUE(noFolder.out.isEmpty()) << describe(noFolder);

    // A folder this user may not write to (root may write anywhere a mode
    // allows, but not into sysfs).
    QString unwritable = QStringLiteral("/sys/reloki-record-test.db");
    if (geteuid() != 0) {
        ASSERT_TRUE(QDir(dir.path()).mkdir(QStringLiteral("locked")));
        ASSERT_TRUE(QFile::setPermissions(dir.filePath(QStringLiteral("locked")), QFile::ReadOwner | QFile::ExeOwner));
        unwritable = dir.filePath(QStringLiteral("locked/session.db"));
    }
    const CliRun locked = recordSimulated(unwritable, 1);
    EXPECT_EQ(locked.exitCode, 1) << describe(locked);
    EXPECT_TRUE(locked.err.contains(QStringLiteral("cannot record to %1").arg(unwritable))) << describe(locked);
    EXPECT_TRUE(locked.err.contains(QStringLiteral("Permission denied"))) << describe(locked);
    EXPECT_FALSE(QFileInfo::exists(unwritable));
}

TEST(RecordCli, RefusesToReplaceAFileUnlessForced)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("session.db"));
    {
        QFile existing(path);
        ASSERT_TRUE(existing.open(QIODevice::WriteOnly));
        existing.write("an earlier field day");
    }
    const CliRun refused = recordSimulated(path, 1);
    EXPECT_EQ(refused.exitCode, 1) << describe(refused);
    EXPECT_TRUE(refused.err.contains(QStringLiteral("exists already"))) << describe(refused);
    EXPECT_TRUE(refused.err.contains(QStringLiteral("--force"))) << describe(refused);
    QFile kept(path);
    ASSERT_TRUE(kept.open(QIODevice::ReadOnly));
    EXPECT_EQ(kept.readAll(), QByteArray("an earlier field day"));
    kept.close();

    const CliRun forced = recordSimulated(path, 1, {QStringLiteral("--force")});
    ASSERT_EQ(forced.exitCode, 0) << describe(forced);
    RecordedFile file(path);
    EXPECT_EQ(file.integrity(), QStringLiteral("ok"));
    EXPECT_TRUE(file.hasMeta(session::kMetaClosedUtc));
}

TEST(RecordCli, ASecondRecordingOfAFileBeingRecordedIsRefusedEvenWithForceAndTheFirstGoesOn)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("session.db"));
    QProcess first;
    ASSERT_TRUE(startSimulatedUntilTheFirstBatch(first, path));
    const QString holder =
        QStringLiteral("%1 is being recorded by process %2 (reloki)").arg(path).arg(first.processId());

    for (const QStringList &more : {QStringList{}, QStringList{QStringLiteral("--force")}}) {
        const CliRun second = recordSimulated(path, 1, more);
        EXPECT_EQ(second.exitCode, 1) << describe(second);
        EXPECT_TRUE(second.err.contains(holder)) << describe(second);
        EXPECT_FALSE(second.err.contains(QStringLiteral("--force replaces it"))) << describe(second);
    }
    const CliRun sweep = runReloki({QStringLiteral("sweep"), QStringLiteral("--simulate"), QStringLiteral("--grid"),
                                    QStringLiteral("coarse"), QStringLiteral("--readings"), QStringLiteral("1"),
                                    QStringLiteral("--output"), path, QStringLiteral("--force")},
                                   60'000);
    EXPECT_EQ(sweep.exitCode, 1) << describe(sweep);
    EXPECT_TRUE(sweep.err.contains(holder)) << describe(sweep);

    const qint64 seen = committedFrames(path);
    first.terminate();
    const CliRun run = finish(first, 10'000);
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    RecordedFile file(path);
    ASSERT_TRUE(file.opened());
    EXPECT_EQ(file.integrity(), QStringLiteral("ok"));
    EXPECT_TRUE(file.hasMeta(session::kMetaClosedUtc));
    EXPECT_GE(file.count(QStringLiteral("frames")), seen);
    EXPECT_TRUE(run.out.contains(QStringLiteral("recorded %1 frames").arg(file.count(QStringLiteral("frames")))))
        << describe(run);
}

TEST(RecordCli, ARecordingWhoseFileIsReplacedOrRemovedStopsWithExitOne)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("session.db"));
    for (const bool replaced : {true, false}) {
        QProcess process;
        ASSERT_TRUE(startSimulatedUntilTheFirstBatch(process, path));
        ASSERT_TRUE(QFile::rename(path, dir.filePath(QStringLiteral("moved.db"))));
        if (replaced) {
            QFile other(path);
            ASSERT_TRUE(other.open(QIODevice::WriteOnly));
            other.write("someone else's notes");
        }
        const CliRun run = finish(process, 10'000);
        EXPECT_EQ(run.exitCode, 1) << describe(run);
        EXPECT_TRUE(run.err.contains(QStringLiteral("recording to %1 stopped").arg(path))) << describe(run);
        EXPECT_TRUE(run.err.contains(replaced ? QStringLiteral("replaced") : QStringLiteral("removed")))
            << describe(run);
        if (replaced) {
            QFile other(path);
            ASSERT_TRUE(other.open(QIODevice::ReadOnly));
            EXPECT_EQ(other.readAll(), QByteArray("someone else's notes"));
            other.close();
            ASSERT_TRUE(QFile::remove(path));
        }
        ASSERT_TRUE(QFile::remove(dir.filePath(QStringLiteral("moved.db"))));
    }
}

TEST(RecordCli, ADeviceOrAFifoIsRefusedAsTheOutputAndLeftAlone)
{
    const CliRun device = recordSimulated(QStringLiteral("/dev/null"), 1);
    EXPECT_EQ(device.exitCode, 1) << describe(device);
    EXPECT_TRUE(device.err.contains(
        QStringLiteral("/dev/null is a character device, not a file: a recording must be a regular file")))
        << describe(device);
    EXPECT_FALSE(device.err.contains(QStringLiteral("--force"))) << describe(device);

    // --force on a FIFO and on a character device of the test's own (never
    // the system's /dev/null: replacing it is what is being tried).
    QTemporaryDir dir;
    std::vector<QString> specials;
    const QString fifo = dir.filePath(QStringLiteral("pipe.db"));
    ASSERT_EQ(mkfifo(QFile::encodeName(fifo).constData(), 0600), 0);
    specials.push_back(fifo);
    const QString null = dir.filePath(QStringLiteral("null.db"));
    if (mknod(QFile::encodeName(null).constData(), S_IFCHR | 0666, makedev(1, 3)) == 0)
        specials.push_back(null);
    for (const QString &special : specials) {
        struct stat before {};
        ASSERT_EQ(::stat(QFile::encodeName(special).constData(), &before), 0);
        for (const QString &command : {QStringLiteral("record"), QStringLiteral("sweep")}) {
            const CliRun run = runReloki(
                {command, QStringLiteral("--simulate"), QStringLiteral("--output"), special, QStringLiteral("--force")},
                60'000);
            EXPECT_EQ(run.exitCode, 1) << describe(run);
            EXPECT_TRUE(run.err.contains(QStringLiteral("not a file: a recording must be a regular file")))
                << describe(run);
            struct stat after {};
            ASSERT_EQ(::stat(QFile::encodeName(special).constData(), &after), 0)
                << special.toStdString() << " was removed";
            EXPECT_EQ(after.st_ino, before.st_ino);
            EXPECT_EQ(after.st_mode, before.st_mode);
        }
    }
}

TEST(RecordCli, ACompleteRecordingOpensOnReadOnlyMedia)
{
    QTemporaryDir dir;
    const QString card = dir.filePath(QStringLiteral("card"));
    ASSERT_TRUE(QDir().mkpath(card));
    if (QProcess::execute(QStringLiteral("mount"), {QStringLiteral("-t"), QStringLiteral("tmpfs"), QStringLiteral("-o"),
                                                    QStringLiteral("size=8m"), QStringLiteral("tmpfs"), card}) != 0)
        GTEST_SKIP() << "mounting a tmpfs is not permitted here";
    struct Unmount {
        QString path;
        ~Unmount() { QProcess::execute(QStringLiteral("umount"), {path}); }
    } unmount{card};

    const QString path = QDir(card).filePath(QStringLiteral("session.db"));
    const CliRun recorded = recordSimulated(path, 2);
    ASSERT_EQ(recorded.exitCode, 0) << describe(recorded);
    EXPECT_FALSE(QFileInfo::exists(path + QStringLiteral("-wal")));
    EXPECT_FALSE(QFileInfo::exists(path + QStringLiteral("-shm")));
    ASSERT_EQ(QProcess::execute(QStringLiteral("mount"), {QStringLiteral("-o"), QStringLiteral("remount,ro"), card}),
              0);

    const CliRun info = runReloki({QStringLiteral("info"), path});
    EXPECT_EQ(info.exitCode, 0) << describe(info);
    EXPECT_TRUE(info.out.contains(QStringLiteral("complete"))) << describe(info);
    EXPECT_FALSE(info.out.contains(QStringLiteral("incomplete"))) << describe(info);
    const CliRun exported = runReloki({QStringLiteral("export"), path, QStringLiteral("--csv"), QStringLiteral("-")});
    EXPECT_EQ(exported.exitCode, 0) << describe(exported);
    EXPECT_GT(exported.out.count(QLatin1Char('\n')), 10) << describe(exported);
    const CliRun replayed = runReloki({QStringLiteral("replay"), path, QStringLiteral("--max"), QStringLiteral("--csv"),
                                       dir.filePath(QStringLiteral("replayed.csv"))});
    EXPECT_EQ(replayed.exitCode, 0) << describe(replayed);
}

TEST(RecordCli, ACompleteRecordingOpensForAReaderWhoMayNotWriteItsFolder)
{
    QTemporaryDir dir;
    const QString share = dir.filePath(QStringLiteral("share"));
    ASSERT_TRUE(QDir().mkpath(share));
    const QString path = QDir(share).filePath(QStringLiteral("session.db"));
    const CliRun recorded = recordSimulated(path, 2);
    ASSERT_EQ(recorded.exitCode, 0) << describe(recorded);
    // Readable by all, writable by none (as a read-only share).
    const auto readable = QFile::ReadOwner | QFile::ReadGroup | QFile::ReadOther;
    const auto enterable = QFile::ExeOwner | QFile::ExeGroup | QFile::ExeOther;
    ASSERT_TRUE(QFile::setPermissions(dir.path(), readable | enterable | QFile::WriteOwner));
    ASSERT_TRUE(QFile::setPermissions(share, readable | enterable));
    ASSERT_TRUE(QFile::setPermissions(path, readable));

    // Root may write anywhere: the reader is then another user.
    QStringList program{QStringLiteral(RELOKI_CLI)};
    if (geteuid() == 0) {
        const QString runuser = QStandardPaths::findExecutable(QStringLiteral("runuser"));
        if (runuser.isEmpty())
            GTEST_SKIP() << "no runuser to read as another user";
        program = QStringList{runuser, QStringLiteral("-u"), QStringLiteral("nobody"), QStringLiteral("--")} + program;
    }
    for (const QStringList &command :
         {QStringList{QStringLiteral("info"), path},
          QStringList{QStringLiteral("export"), path, QStringLiteral("--csv"), QStringLiteral("-")}}) {
        QProcess reader;
        reader.start(program.first(), program.mid(1) + command);
        CliRun run = finish(reader, 60'000);
        EXPECT_EQ(run.exitCode, 0) << command.join(QLatin1Char(' ')).toStdString() << "\n" << describe(run);
        EXPECT_FALSE(run.out.isEmpty()) << describe(run);
    }
    EXPECT_FALSE(QFileInfo::exists(path + QStringLiteral("-shm")));
    QFile::setPermissions(share, readable | enterable | QFile::WriteOwner);
}

TEST(RecordCli, ARecordingGoesOnAcrossUnplugsWithEachGapMarked)
{
    // The port vanishes at 5-6 s and 10-11 s of the simulator's time and
    // comes back under another tty name; the recording spans both.
    QTemporaryDir dir;
    const QString link = dir.filePath(QStringLiteral("board3"));
    const QString path = dir.filePath(QStringLiteral("across-unplugs.db"));
    reloki::test::SimProcess sim({QStringLiteral("--seed"), QStringLiteral("3"), QStringLiteral("--link"), link,
                                  QStringLiteral("--unplug-every"), QStringLiteral("5"), QStringLiteral("--unplug-for"),
                                  QStringLiteral("1"), QStringLiteral("--duration"), QStringLiteral("40")});
    ASSERT_EQ(sim.path(), link) << sim.firstLine().toStdString();
    const CliRun run = record({QStringLiteral("--port"), link, QStringLiteral("--duration"), QStringLiteral("13"),
                               QStringLiteral("--output"), path});
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("from 1 board"))) << describe(run);

    RecordedFile file(path);
    ASSERT_TRUE(file.opened());
    EXPECT_EQ(file.integrity(), QStringLiteral("ok"));
    // One board, the same one before and after every replug.
    EXPECT_EQ(file.count(QStringLiteral("boards")), 1);
    EXPECT_EQ(file.value(QStringLiteral("SELECT board_id FROM boards")).toInt(), 3);
    EXPECT_EQ(file.count(QStringLiteral("board_info")), 1) << "an unchanged board adds no board_info row";
    EXPECT_EQ(file.undecodableFrames(), 0);

    struct Gap {
        qint64 lostUs = 0;
        qint64 backUs = 0;
    };
    std::vector<Gap> gaps;
    for (QSqlQuery q = file.query(QStringLiteral("SELECT kind, host_us, slot, note FROM markers ORDER BY host_us, id"));
         q.next();) {
        EXPECT_EQ(q.value(2).toInt(), 0);
        EXPECT_EQ(q.value(3).toString(), link);
        if (q.value(0).toString() == QLatin1String(session::kMarkerLinkLost)) {
            ASSERT_TRUE(gaps.empty() || gaps.back().backUs != 0) << "two losses without a return";
            gaps.push_back({q.value(1).toLongLong(), 0});
        } else {
            ASSERT_EQ(q.value(0).toString(), QLatin1String(session::kMarkerLinkBack));
            ASSERT_FALSE(gaps.empty()) << "a return without a loss";
            gaps.back().backUs = q.value(1).toLongLong();
        }
    }
    ASSERT_EQ(gaps.size(), 2u) << "one gap per unplug";
    qint64 previousBackUs = 0;
    for (const Gap &gap : gaps) {
        ASSERT_GT(gap.backUs, gap.lostUs);
        // The port was away for 1 s (how soon after it the station was back
        // is PtyEndToEnd.UnplugAndReplugUnderANewTtyReconnectsWithinTwoSeconds).
        EXPECT_GT(gap.backUs - gap.lostUs, 500'000);
        EXPECT_EQ(
            file.count(QStringLiteral("frames WHERE host_us > %1 AND host_us < %2").arg(gap.lostUs).arg(gap.backUs)), 0)
            << "no frame inside a gap";
        EXPECT_GT(file.count(QStringLiteral("frames WHERE type = 2 AND host_us >= %1 AND host_us <= %2")
                                 .arg(previousBackUs)
                                 .arg(gap.lostUs)),
                  10)
            << "RPPs before the gap";
        previousBackUs = gap.backUs;
    }
    EXPECT_GT(file.count(QStringLiteral("frames WHERE type = 2 AND host_us >= %1").arg(previousBackUs)), 10)
        << "RPPs after the last gap";

    // reloki info shows the same gaps.
    const CliRun info = runReloki({QStringLiteral("info"), QStringLiteral("--json"), path});
    ASSERT_EQ(info.exitCode, 0) << describe(info);
    const QJsonArray listed =
        QJsonDocument::fromJson(info.out.toUtf8()).object().value(QStringLiteral("link_gaps")).toArray();
    ASSERT_EQ(listed.size(), 2) << info.out.toStdString();
    for (qsizetype n = 0; n < listed.size(); ++n) {
        const QJsonObject gap = listed.at(n).toObject();
        EXPECT_EQ(gap.value(QStringLiteral("board_id")).toInt(), 3);
        EXPECT_EQ(gap.value(QStringLiteral("lost_host_us")).toInteger(), gaps[static_cast<std::size_t>(n)].lostUs);
        EXPECT_EQ(gap.value(QStringLiteral("back_host_us")).toInteger(), gaps[static_cast<std::size_t>(n)].backUs);
    }
    const CliRun text = runReloki({QStringLiteral("info"), path});
    EXPECT_TRUE(text.out.contains(QStringLiteral("link gaps     2 (slot 0: "))) << describe(text);
}

TEST(RecordCli, UsageErrorsExitTwoAndCreateNothing)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("session.db"));
    struct Case {
        QStringList arguments;
        QString message;
    };
    const std::vector<Case> cases{
        {{QStringLiteral("--simulate")}, QStringLiteral("--output FILE.db is required")},
        {{QStringLiteral("--output"), path}, QStringLiteral("either --port")},
        {{QStringLiteral("--simulate"), QStringLiteral("--port"), QStringLiteral("/dev/ttyACM0"),
          QStringLiteral("--output"), path},
         QStringLiteral("either --port")},
        {{QStringLiteral("--port"), QStringLiteral("/dev/ttyACM0"), QStringLiteral("--seed"), QStringLiteral("2"),
          QStringLiteral("--output"), path},
         QStringLiteral("--seed applies to --simulate only")},
        {{QStringLiteral("--simulate"), QStringLiteral("--duration"), QStringLiteral("0"), QStringLiteral("--output"),
          path},
         QStringLiteral("--duration must be a positive number")},
        {{QStringLiteral("--simulate"), QStringLiteral("--agents"), QStringLiteral("40"), QStringLiteral("--output"),
          path},
         QStringLiteral("--agents must be")},
        {{QStringLiteral("--simulate"), QStringLiteral("--output"), path, QStringLiteral("extra")},
         QStringLiteral("unexpected argument 'extra'")},
        {{QStringLiteral("--simulate"), QStringLiteral("--bogus"), QStringLiteral("--output"), path},
         QStringLiteral("bogus")},
    };
    for (const Case &c : cases) {
        const CliRun run = record(c.arguments);
        EXPECT_EQ(run.exitCode, 2) << c.arguments.join(QLatin1Char(' ')).toStdString() << "\n" << describe(run);
        EXPECT_TRUE(run.err.contains(c.message)) << c.arguments.join(QLatin1Char(' ')).toStdString() << "\n"
                                                 << describe(run);
        EXPECT_FALSE(QFileInfo::exists(path));
    }
}
