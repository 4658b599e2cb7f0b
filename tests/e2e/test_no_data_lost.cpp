// No data lost when the process dies: the real `reloki` binary killed with
// SIGKILL at random moments, again and again. A recording must leave a file
// that opens, passes SQLite's integrity check and holds every batch that
// was committed before the kill; a config file being written must be the
// previous file or the whole new one, never a truncated one.
//
// The kill moments come from a seed printed at the start of each test;
// RELOKI_KILL_SEED=N repeats a run.
#include "ConfigFile.h"
#include "RecordedFile.h"
#include "RelokiRun.h"
#include "SessionReader.h"
#include "SessionSchema.h"
#include "SimProcess.h"
#include "WaitFor.h"

#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QTemporaryDir>
#include <QThread>

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <random>

using namespace reloki;
using reloki::test::CliRun;
using reloki::test::describe;
using reloki::test::RecordedFile;
using reloki::test::runReloki;
using reloki::test::SimProcess;
using reloki::test::waitFor;

namespace {

std::mt19937 seededRandom(const char *test)
{
    const char *given = std::getenv("RELOKI_KILL_SEED");
    const unsigned seed = given ? static_cast<unsigned>(std::strtoul(given, nullptr, 10)) : std::random_device{}();
    std::cout << test << ": kill moments from RELOKI_KILL_SEED=" << seed << std::endl;
    return std::mt19937(seed);
}

/// What a reader beside the recording sees committed at one moment.
struct Committed {
    bool tables = false; ///< the schema transaction is committed
    qint64 frames = 0;
    qint64 lastFrameId = 0;
};

Committed committed(const QString &path)
{
    Committed seen;
    if (!QFileInfo::exists(path))
        return seen;
    RecordedFile file(path);
    if (!file.opened())
        return seen;
    // One read transaction: the count and the last id of the same snapshot.
    QSqlQuery rows = file.query(QStringLiteral("SELECT COUNT(*), COALESCE(MAX(id), 0) FROM frames"));
    if (!rows.next())
        return seen;
    seen.tables = true;
    seen.frames = rows.value(0).toLongLong();
    seen.lastFrameId = rows.value(1).toLongLong();
    return seen;
}

/// Polls what is committed until `ms` after `clock` started, then kills.
/// It reads at least once, so a kill due at once still knows what the
/// file held just before it.
Committed recordThenKill(QProcess &process, const QString &path, const QElapsedTimer &clock, qint64 killAtMs)
{
    Committed seen;
    do {
        const Committed now = committed(path);
        if (now.tables)
            seen = now;
        if (clock.elapsed() >= killAtMs)
            break;
        QThread::msleep(15);
    } while (clock.elapsed() < killAtMs);
    process.kill(); // SIGKILL: no handler runs, no last batch, no closing meta
    EXPECT_TRUE(process.waitForFinished(10'000));
    return seen;
}

/// The file a killed recording left, against what was committed before
/// the kill.
void expectNothingCommittedWasLost(const QString &path, const Committed &seen)
{
    if (!QFileInfo::exists(path)) {
        EXPECT_FALSE(seen.tables) << "the file vanished";
        return;
    }
    RecordedFile file(path);
    ASSERT_TRUE(file.opened());
    EXPECT_EQ(file.integrity(), QStringLiteral("ok"));
    if (!seen.tables && !file.hasMeta(session::kMetaSchemaVersion)) {
        // Killed before the schema's transaction committed: no tables at
        // all (it is one transaction), so nothing was lost.
        EXPECT_EQ(file.count(QStringLiteral("sqlite_master WHERE type = 'table'")), 0);
        return;
    }
    EXPECT_GE(file.count(QStringLiteral("frames")), seen.frames);
    // Every row seen before the kill is still there.
    EXPECT_EQ(file.count(QStringLiteral("frames WHERE id <= %1").arg(seen.lastFrameId)), seen.frames);
    EXPECT_EQ(file.undecodableFrames(), 0);
    // Batches are whole: every RPP frame has its measurements and estimates.
    const qint64 rpp = file.count(QStringLiteral("frames WHERE type = 2"));
    EXPECT_EQ(file.count(QStringLiteral("measurements")), 4 * rpp);
    EXPECT_EQ(file.count(QStringLiteral("estimates")), 2 * rpp);
    EXPECT_FALSE(file.hasMeta(session::kMetaClosedUtc));

    // And the station's own reader takes it: `reloki info`, export, replay.
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    ASSERT_TRUE(reader) << reader.error();
    EXPECT_FALSE((*reader)->checkIntegrity()) << (*reader)->checkIntegrity()->message;
    const Result<SessionSummary> summary = (*reader)->summary();
    ASSERT_TRUE(summary) << summary.error();
    EXPECT_FALSE(summary->complete());
    EXPECT_GE(summary->frames, seen.frames);
}

QByteArray contents(const QString &path)
{
    QFile file(path);
    return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

void write(const QString &path, const QByteArray &bytes)
{
    QFile file(path);
    ASSERT_TRUE(file.open(QIODevice::WriteOnly | QIODevice::Truncate));
    ASSERT_EQ(file.write(bytes), bytes.size());
}

} // namespace

TEST(NoDataLost, KillNineOfARecordingAtRandomMomentsLosesNoCommittedBatch)
{
    std::mt19937 random = seededRandom("KillNineOfARecording");
    // A few kills while the program starts and creates the file, then
    // twenty while it records, each at a random moment after the first
    // committed batch.
    constexpr int kStartupKills = 4;
    constexpr int kRecordingKills = 20;
    std::uniform_int_distribution<int> startupMs(0, 800);
    std::uniform_int_distribution<int> recordingMs(0, 1500);
    int killsWithData = 0;
    for (int kill = 0; kill < kStartupKills + kRecordingKills; ++kill) {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("session.db"));
        QProcess process;
        process.start(QStringLiteral(RELOKI_CLI),
                      {QStringLiteral("record"), QStringLiteral("--simulate"), QStringLiteral("--output"), path});
        ASSERT_TRUE(process.waitForStarted(10'000));
        QElapsedTimer clock;
        clock.start();
        qint64 killAtMs = startupMs(random);
        if (kill >= kStartupKills) {
            ASSERT_TRUE(waitFor([&] { return committed(path).frames > 0; }, 30'000)) << "no batch was committed";
            killAtMs = clock.elapsed() + recordingMs(random);
        }
        SCOPED_TRACE("kill " + std::to_string(kill + 1) + " at " + std::to_string(killAtMs) + " ms");
        const Committed seen = recordThenKill(process, path, clock, killAtMs);
        ASSERT_EQ(process.exitStatus(), QProcess::CrashExit) << "the recording ended before it was killed";
        expectNothingCommittedWasLost(path, seen);
        killsWithData += seen.frames > 0;
        if (HasFatalFailure())
            return;
    }
    EXPECT_GE(killsWithData, kRecordingKills);
}

TEST(NoDataLost, KillNineDuringConfigGetNeverLeavesATruncatedFile)
{
    std::mt19937 random = seededRandom("KillNineDuringConfigGet");
    SimProcess sim(
        {QStringLiteral("--seed"), QStringLiteral("5"), QStringLiteral("--duration"), QStringLiteral("300")});
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("board.json"));
    const QStringList get{QStringLiteral("config"),   QStringLiteral("get"),
                          QStringLiteral("--port"),   sim.path(),
                          QStringLiteral("--output"), path};

    // One whole run: the file the board gives, and how long a get takes.
    QElapsedTimer clock;
    clock.start();
    const CliRun whole = runReloki(get);
    ASSERT_EQ(whole.exitCode, 0) << describe(whole);
    const qint64 runMs = clock.elapsed();
    const QByteArray fresh = contents(path);
    ASSERT_TRUE(parseConfigJson(fresh.toStdString()));

    // Each kill replaces a previous file that differs from the fresh one
    // (another board id), so what is left shows whether the write happened.
    Result<ConfigFile> previousFile = parseConfigJson(fresh.toStdString());
    ASSERT_TRUE(previousFile);
    ConfigFile older = *previousFile;
    older.boardId = 999;
    const QByteArray previous = QByteArray::fromStdString(formatConfigJson(older));
    ASSERT_NE(previous, fresh);

    constexpr int kKills = 20;
    std::uniform_int_distribution<qint64> killMs(0, runMs + runMs / 4);
    int keptPrevious = 0;
    int wroteFresh = 0;
    int finishedFirst = 0; ///< runs that ended before their kill moment
    for (int kill = 0; kill < kKills; ++kill) {
        write(path, previous);
        QProcess process;
        process.start(QStringLiteral(RELOKI_CLI), get);
        ASSERT_TRUE(process.waitForStarted(10'000));
        const qint64 killAtMs = killMs(random);
        SCOPED_TRACE("kill " + std::to_string(kill + 1) + " at " + std::to_string(killAtMs) + " ms");
        // A run that ends before its moment is killed as it finishes.
        waitFor([&] { return process.state() == QProcess::NotRunning; }, static_cast<int>(killAtMs));
        if (process.state() != QProcess::NotRunning) {
            process.kill();
            ASSERT_TRUE(process.waitForFinished(10'000));
        } else {
            ++finishedFirst;
        }

        const QByteArray left = contents(path);
        if (left == previous) {
            ++keptPrevious;
        } else {
            EXPECT_EQ(left, fresh) << "neither the previous file nor the whole new one:\n" << left.toStdString();
            ++wroteFresh;
        }
        const Result<ConfigFile> loaded = loadConfigFile(path.toStdString());
        EXPECT_TRUE(loaded) << loaded.error();
        if (HasFatalFailure())
            return;
    }
    std::cout << "config get: " << kKills - finishedFirst << " killed, " << finishedFirst << " ended first; "
              << keptPrevious << " left the previous file, " << wroteFresh << " the whole new one" << std::endl;
    EXPECT_EQ(keptPrevious + wroteFresh, kKills);

    // A killed get leaves its lock on the port behind (LCK..<tty> holding a
    // dead process id). The next get must take the port over, as it does
    // in the loop; this last one also clears what the last kill left, so a
    // later process given the same id cannot make the lock look held to the
    // next program given this pty's number.
    const CliRun after = runReloki(get);
    EXPECT_EQ(after.exitCode, 0) << "the port stayed locked after the kills\n" << describe(after);
    EXPECT_EQ(contents(path), fresh);
}
