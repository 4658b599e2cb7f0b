// Every long-running `reloki` command stopped by SIGINT and by SIGTERM, as
// a user's Ctrl+C or a service manager stops it: each must end within
// two seconds with its documented exit status, its files closed cleanly
// (reloki-station: tests/gui/test_station_cli.cpp).
// And a replay whose file fails while it starts must end too, rather than
// print its error and wait for ever.
#include "RecordedFile.h"
#include "RelokiRun.h"
#include "SessionSchema.h"
#include "SimProcess.h"
#include "WaitFor.h"

#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QThread>

#include <gtest/gtest.h>

#include <csignal>
#include <memory>

using reloki::test::CliRun;
using reloki::test::describe;
using reloki::test::RecordedFile;
using reloki::test::runReloki;
using reloki::test::SimProcess;
using reloki::test::waitFor;
namespace session = reloki::session;

namespace {

/// How long a command may take from the signal to its exit.
constexpr int kStopWithinMs = 2000;

/// What a process left running did once it ends (exit code -1 when a signal ended it).
CliRun outcome(QProcess &process)
{
    CliRun run;
    run.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
    run.out = QString::fromUtf8(process.readAllStandardOutput());
    run.err = QString::fromUtf8(process.readAllStandardError());
    return run;
}

/// Sends `signal` and waits for the end, at most kStopWithinMs; kills a
/// process that outlives it so the test goes on.
CliRun stopWith(QProcess &process, int signal, qint64 *tookMs)
{
    QElapsedTimer clock;
    clock.start();
    ::kill(static_cast<pid_t>(process.processId()), signal);
    const bool ended = process.waitForFinished(kStopWithinMs);
    *tookMs = clock.elapsed();
    if (!ended) {
        process.kill();
        process.waitForFinished(5000);
        *tookMs = -1;
    }
    return outcome(process);
}

void startReloki(QProcess &process, const QStringList &arguments)
{
    process.start(QStringLiteral(RELOKI_CLI), arguments);
    ASSERT_TRUE(process.waitForStarted(5000));
}

/// Frames committed so far in a file another process is writing.
qint64 committedFrames(const QString &path)
{
    const RecordedFile file(path);
    return file.opened() ? file.count(QStringLiteral("frames")) : 0;
}

/// Reads the process's stdout until a line holding `part` came, at most `timeoutMs`.
bool waitForOutput(QProcess &process, const QString &part, int timeoutMs, QString *seen)
{
    return waitFor(
        [&] {
            process.waitForReadyRead(20);
            *seen += QString::fromUtf8(process.readAllStandardOutput());
            return seen->contains(part);
        },
        timeoutMs);
}

std::string signalName(int signal) { return signal == SIGINT ? "SIGINT" : "SIGTERM"; }

/// A recording of the simulated boards, 6 s (about 500 frames), made once.
class StopSignals : public ::testing::TestWithParam<int> {
protected:
    static void SetUpTestSuite()
    {
        s_dir = std::make_unique<QTemporaryDir>();
        s_recording = s_dir->filePath(QStringLiteral("recording.db"));
        const CliRun run =
            runReloki({QStringLiteral("record"), QStringLiteral("--simulate"), QStringLiteral("--duration"),
                       QStringLiteral("6"), QStringLiteral("--output"), s_recording},
                      60'000);
        ASSERT_EQ(run.exitCode, 0) << describe(run);
    }
    static void TearDownTestSuite() { s_dir.reset(); }

    static inline std::unique_ptr<QTemporaryDir> s_dir;
    static inline QString s_recording;
    QTemporaryDir m_dir;
};

} // namespace

TEST_P(StopSignals, RecordClosesTheFileCleanly)
{
    const QString path = m_dir.filePath(QStringLiteral("session.db"));
    QProcess process;
    startReloki(process, {QStringLiteral("record"), QStringLiteral("--simulate"), QStringLiteral("--output"), path});
    ASSERT_TRUE(waitFor([&] { return committedFrames(path) > 0; }, 30'000));
    qint64 tookMs = 0;
    const CliRun run = stopWith(process, GetParam(), &tookMs);
    EXPECT_GE(tookMs, 0) << signalName(GetParam()) << " did not stop it within " << kStopWithinMs << " ms";
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.out.startsWith(QStringLiteral("recorded "))) << describe(run);
    const RecordedFile file(path);
    EXPECT_TRUE(file.hasMeta(session::kMetaClosedUtc));
    EXPECT_EQ(file.meta(session::kMetaStopReason), QStringLiteral("user"));
}

TEST_P(StopSignals, ReplayKeepsTheRowsSoFar)
{
    const QString csv = m_dir.filePath(QStringLiteral("replay.csv"));
    QProcess process;
    startReloki(process, {QStringLiteral("replay"), s_recording, QStringLiteral("--speed"), QStringLiteral("1"),
                          QStringLiteral("--csv"), csv});
    QThread::msleep(1500); // well into the 6 s of the recording, at real time
    ASSERT_EQ(process.state(), QProcess::Running) << describe(outcome(process));
    qint64 tookMs = 0;
    const CliRun run = stopWith(process, GetParam(), &tookMs);
    EXPECT_GE(tookMs, 0) << signalName(GetParam()) << " did not stop it within " << kStopWithinMs << " ms";
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.out.startsWith(QStringLiteral("stopped at "))) << describe(run);
    EXPECT_TRUE(QFileInfo::exists(csv)) << describe(run);
}

TEST_P(StopSignals, SimStopsServingThePty)
{
    SimProcess sim({});
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    QThread::msleep(500);
    qint64 tookMs = 0;
    const CliRun run = stopWith(sim.process(), GetParam(), &tookMs);
    EXPECT_GE(tookMs, 0) << signalName(GetParam()) << " did not stop it within " << kStopWithinMs << " ms";
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.err.contains(QStringLiteral("served board"))) << describe(run);
}

TEST_P(StopSignals, MonitorPrintsItsSummary)
{
    SimProcess sim({});
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    QProcess process;
    startReloki(process, {QStringLiteral("monitor"), QStringLiteral("--port"), sim.path()});
    QString seen;
    ASSERT_TRUE(waitForOutput(process, QStringLiteral("connected"), 20'000, &seen)) << seen.toStdString();
    qint64 tookMs = 0;
    CliRun run = stopWith(process, GetParam(), &tookMs);
    run.out.prepend(seen);
    EXPECT_GE(tookMs, 0) << signalName(GetParam()) << " did not stop it within " << kStopWithinMs << " ms";
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("summary: "))) << describe(run);
}

TEST_P(StopSignals, ConformStopsWithNoVerdict)
{
    SimProcess sim({});
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    QProcess process;
    startReloki(process, {QStringLiteral("conform"), QStringLiteral("--port"), sim.path(), QStringLiteral("--duration"),
                          QStringLiteral("60")});
    // Well into its listening, when a user gives up waiting.
    QThread::msleep(1500);
    qint64 tookMs = 0;
    const CliRun run = stopWith(process, GetParam(), &tookMs);
    EXPECT_GE(tookMs, 0) << signalName(GetParam()) << " did not stop it within " << kStopWithinMs << " ms";
    EXPECT_EQ(run.exitCode, 1) << describe(run);
    EXPECT_TRUE(run.err.contains(QStringLiteral("stopped before every check was made: nothing was written")))
        << describe(run);
    EXPECT_FALSE(run.out.contains(QStringLiteral(" pass "))) << "no verdict: " << describe(run);
}

TEST_P(StopSignals, SweepClosesTheFileCleanly)
{
    const QString path = m_dir.filePath(QStringLiteral("sweep.db"));
    QProcess process;
    startReloki(process, {QStringLiteral("sweep"), QStringLiteral("--simulate"), QStringLiteral("--output"), path});
    ASSERT_TRUE(waitFor([&] { return committedFrames(path) > 0; }, 30'000));
    qint64 tookMs = 0;
    const CliRun run = stopWith(process, GetParam(), &tookMs);
    EXPECT_GE(tookMs, 0) << signalName(GetParam()) << " did not stop it within " << kStopWithinMs << " ms";
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("stopped after "))) << describe(run);
    const RecordedFile file(path);
    EXPECT_TRUE(file.hasMeta(session::kMetaClosedUtc));
    EXPECT_EQ(file.meta(session::kMetaStopReason), QStringLiteral("user"));
}

TEST_P(StopSignals, TrackStopsComparingNothing)
{
    QProcess process;
    startReloki(process, {QStringLiteral("track"), QStringLiteral("--simulate"), QStringLiteral("--duration"),
                          QStringLiteral("86400")});
    QThread::msleep(1000);
    ASSERT_EQ(process.state(), QProcess::Running) << describe(outcome(process));
    qint64 tookMs = 0;
    const CliRun run = stopWith(process, GetParam(), &tookMs);
    EXPECT_GE(tookMs, 0) << signalName(GetParam()) << " did not stop it within " << kStopWithinMs << " ms";
    EXPECT_EQ(run.exitCode, 1) << describe(run);
    EXPECT_TRUE(run.err.contains(QStringLiteral("s simulated: nothing compared"))) << describe(run);
    EXPECT_TRUE(run.out.isEmpty()) << describe(run);
}

INSTANTIATE_TEST_SUITE_P(BySignal, StopSignals, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int> &param) { return signalName(param.param); });

TEST_F(StopSignals, AReplayWhoseFileFailsAsItStartsEndsWithTheError)
{
    // Frame 250 lies in the first chunk the replay reads (2,048 frames),
    // before its event loop starts. A host time that is not an integer yet
    // lies among the others passes the summary's first-and-last check and
    // fails the read.
    const QString damaged = m_dir.filePath(QStringLiteral("damaged.db"));
    ASSERT_TRUE(QFile::copy(s_recording, damaged));
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("damage"));
        db.setDatabaseName(damaged);
        ASSERT_TRUE(db.open());
        QSqlQuery update(db);
        ASSERT_TRUE(update.exec(QStringLiteral(
            "UPDATE frames SET host_us = (SELECT host_us FROM frames WHERE id = 249) + 0.5 WHERE id = 250")));
        ASSERT_EQ(update.numRowsAffected(), 1);
        db.close();
    }
    QSqlDatabase::removeDatabase(QStringLiteral("damage"));

    for (const QString &pace : {QStringLiteral("--speed=1"), QStringLiteral("--max")}) {
        QProcess process;
        QElapsedTimer clock;
        clock.start();
        startReloki(process, {QStringLiteral("replay"), damaged, pace, QStringLiteral("--csv"),
                              m_dir.filePath(QStringLiteral("damaged.csv"))});
        const bool ended = process.waitForFinished(10'000);
        if (!ended) {
            process.kill();
            process.waitForFinished(5000);
        }
        const CliRun run = outcome(process);
        ASSERT_TRUE(ended) << pace.toStdString() << ": still running after 10 s\n" << describe(run);
        EXPECT_LT(clock.elapsed(), 5000) << pace.toStdString();
        EXPECT_EQ(run.exitCode, 1) << pace.toStdString() << "\n" << describe(run);
        EXPECT_TRUE(run.err.contains(QStringLiteral("frame 250 has a host time that is not an integer")))
            << describe(run);
        EXPECT_EQ(run.err.count(QLatin1Char('\n')), 1) << describe(run);
        EXPECT_FALSE(QFileInfo::exists(m_dir.filePath(QStringLiteral("damaged.csv")))) << describe(run);
    }
}
