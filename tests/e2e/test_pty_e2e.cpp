#include "BoardSession.h"
#include "ParameterClient.h"
#include "SerialLink.h"
#include "SimProcess.h"
#include "WaitFor.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QSignalSpy>
#include <QSysInfo>
#include <QTemporaryDir>
#include <QTest>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

using namespace reloki;
using reloki::test::SimProcess;

namespace {

struct MonitorRun {
    int exitCode = -1;
    QJsonObject summary;
    QStringList lines;
    QString err;
    qint64 wallMs = 0;
};

MonitorRun runMonitor(const QString &port, double seconds)
{
    QProcess monitor;
    QElapsedTimer clock;
    clock.start();
    monitor.start(QStringLiteral(RELOKI_CLI),
                  {QStringLiteral("monitor"), QStringLiteral("--port"), port, QStringLiteral("--duration"),
                   QString::number(seconds), QStringLiteral("--json")});
    EXPECT_TRUE(monitor.waitForFinished(static_cast<int>(seconds * 1000) + 15000));
    MonitorRun run;
    run.wallMs = clock.elapsed();
    run.exitCode = monitor.exitCode();
    run.lines = QString::fromUtf8(monitor.readAllStandardOutput()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    run.err = QString::fromUtf8(monitor.readAllStandardError());
    if (!run.lines.isEmpty())
        run.summary = QJsonDocument::fromJson(run.lines.last().toUtf8()).object();
    return run;
}

} // namespace

TEST(PtyEndToEnd, PaperScenarioRatesThroughTheRealSerialPath)
{
    SimProcess sim({QStringLiteral("--seed"), QStringLiteral("1"), QStringLiteral("--duration"), QStringLiteral("30")});
    const MonitorRun run = runMonitor(sim.path(), 10.0);
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    const QJsonObject s = run.summary;
    EXPECT_EQ(s.value(QStringLiteral("board_id")).toInt(), 3);
    EXPECT_EQ(s.value(QStringLiteral("crc_errors")).toInt(), 0);
    EXPECT_EQ(s.value(QStringLiteral("seq_gaps")).toInt(), 0);
    EXPECT_EQ(s.value(QStringLiteral("reboots")).toInt(), 0);
    const QJsonObject neighbours = s.value(QStringLiteral("neighbours")).toObject();
    ASSERT_EQ(neighbours.size(), 2) << QJsonDocument(s).toJson().toStdString();
    double total = 0.0;
    for (const QString &id : {QStringLiteral("1"), QStringLiteral("2")}) {
        const double rate = neighbours.value(id).toObject().value(QStringLiteral("rate_hz")).toDouble();
        EXPECT_GE(rate, 8.0) << id.toStdString();
        EXPECT_LE(rate, 12.0) << id.toStdString();
        EXPECT_GT(neighbours.value(id).toObject().value(QStringLiteral("bearing_ok")).toInt(), 0);
        total += rate;
    }
    // One channel carries at most 20 RPP/s. The monitor's rate runs over
    // host read times, so a loaded machine that reads the first or the last
    // frames late shortens the span; allow up to a quarter second at each
    // end of the ten.
    constexpr double kReadJitterS = 0.25;
    EXPECT_LE(total, 20.0 * 10.0 / (10.0 - 2.0 * kReadJitterS));
}

TEST(PtyEndToEnd, GarbageAndBitFlipsAreCountedAndFramesKeepFlowing)
{
    SimProcess sim({QStringLiteral("--seed"), QStringLiteral("2"), QStringLiteral("--garbage-rate"),
                    QStringLiteral("0.05"), QStringLiteral("--bitflip-rate"), QStringLiteral("1e-4"),
                    QStringLiteral("--duration"), QStringLiteral("30")});
    const MonitorRun run = runMonitor(sim.path(), 6.0);
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_GT(run.summary.value(QStringLiteral("crc_errors")).toInt() +
                  run.summary.value(QStringLiteral("resyncs")).toInt(),
              0);
    EXPECT_GT(run.summary.value(QStringLiteral("resyncs")).toInt(), 0);
    EXPECT_GT(run.summary.value(QStringLiteral("frames")).toInt(), 60);
}

TEST(PtyEndToEnd, UnplugAndReplugUnderANewTtyReconnectsWithinTwoSeconds)
{
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString link = dir.filePath(QStringLiteral("board3"));
    SimProcess sim({QStringLiteral("--seed"), QStringLiteral("3"), QStringLiteral("--link"), link,
                    QStringLiteral("--unplug-every"), QStringLiteral("4"), QStringLiteral("--unplug-for"),
                    QStringLiteral("1"), QStringLiteral("--duration"), QStringLiteral("40")});
    ASSERT_EQ(sim.path(), link) << sim.firstLine().toStdString();
    const QString firstTarget = QFileInfo(link).symLinkTarget();

    auto owned = std::make_unique<SerialLink>(SerialLinkSettings{link, {}, 921600, 64 * 1024});
    BoardSession session(std::move(owned));
    QSignalSpy states(&session, &BoardSession::stateChanged);
    session.start();
    ASSERT_TRUE(reloki::test::waitFor([&] { return session.state() == BoardState::Connected; }, 5000));

    // Wait for the unplug, then time how long until the board is back.
    ASSERT_TRUE(reloki::test::waitFor([&] { return session.state() == BoardState::Reconnecting; }, 8000));
    QElapsedTimer sinceUnplug;
    sinceUnplug.start();
    ASSERT_TRUE(reloki::test::waitFor([&] { return session.state() == BoardState::Connected; }, 5000));
    // The port was away for 1 s; reconnecting took the rest.
    EXPECT_LT(sinceUnplug.elapsed(), 1000 + 2000);
    EXPECT_EQ(session.reconnects(), 1);
    EXPECT_NE(QFileInfo(link).symLinkTarget(), firstTarget); // a new tty name
    ASSERT_TRUE(session.boardInfo());
    EXPECT_EQ(session.boardInfo()->boardId, 3);
    session.close();
}

TEST(PtyEndToEnd, AWedgedPortDoesNotBlockShutdown)
{
    // A pty nobody reads: writes back up in the kernel and in the link.
    int master = posix_openpt(O_RDWR | O_NOCTTY);
    ASSERT_GE(master, 0);
    ASSERT_EQ(grantpt(master), 0);
    ASSERT_EQ(unlockpt(master), 0);
    const QString slave = QString::fromLocal8Bit(ptsname(master));
    QElapsedTimer shutdown;
    {
        auto owned = std::make_unique<SerialLink>(SerialLinkSettings{slave, {}, 921600, 16 * 1024});
        SerialLink *linkPtr = owned.get();
        BoardSession session(std::move(owned));
        QSignalSpy warnings(&session, &BoardSession::warning);
        session.start();
        ASSERT_TRUE(reloki::test::waitFor([&] { return session.state() == BoardState::Handshaking; }, 3000));
        int refused = 0;
        for (int i = 0; i < 4000; ++i) {
            if (!session.send(proto::LogLine{proto::Severity::Info, std::string(200, 'x')}))
                ++refused;
            if (i % 100 == 0)
                QCoreApplication::processEvents();
        }
        EXPECT_GT(refused, 0);
        EXPECT_LE(linkPtr->writeBacklog(), 16 * 1024);
        ASSERT_TRUE(reloki::test::waitFor([&] { return warnings.count() >= 1; }, 2000));
        EXPECT_EQ(warnings.count(), 1); // reported once
        shutdown.start();
    }
    EXPECT_LT(shutdown.elapsed(), 3000);
    ::close(master);
}

TEST(PtyEndToEnd, APortThatCannotBeLockedSaysWhoItsLockFileNames)
{
    // QSerialPort takes LCK..<tty> in the first writable lock folder and
    // refuses the port while the file names a live process of its program
    // name. Two such processes: the simulator, which keeps its pty's slave
    // open, and another simulator, which has nothing to do with this pty
    // (what a lock left by a killed program looks like once its process id
    // is given to a new process).
    if (!QFileInfo(QStringLiteral("/var/lock")).isWritable())
        GTEST_SKIP() << "/var/lock is not writable here";
    SimProcess sim({QStringLiteral("--duration"), QStringLiteral("60")});
    SimProcess other({QStringLiteral("--duration"), QStringLiteral("60")});
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    ASSERT_FALSE(other.path().isEmpty()) << other.firstLine().toStdString();
    QString name = sim.path().mid(QStringLiteral("/dev/").size());
    name.replace(QLatin1Char('/'), QLatin1Char('_'));
    const QString lockFile = QStringLiteral("/var/lock/LCK..") + name;
    struct RemoveAtEnd {
        QString path;
        ~RemoveAtEnd() { QFile::remove(path); }
    } removeAtEnd{lockFile};

    auto lockNaming = [&](qint64 pid) {
        QFile file(lockFile);
        ASSERT_TRUE(file.open(QIODevice::WriteOnly | QIODevice::Truncate));
        file.write(QByteArray::number(pid) + "\nreloki\n" + QSysInfo::machineHostName().toUtf8() + "\n");
    };
    lockNaming(other.process().processId());
    const MonitorRun stale = runMonitor(sim.path(), 1.0);
    EXPECT_NE(stale.exitCode, 0);
    EXPECT_TRUE(stale.err.contains(QStringLiteral("the lock file ") + lockFile + QStringLiteral(" names process ") +
                                   QString::number(other.process().processId()) +
                                   QStringLiteral(" (reloki), which does not have the port open")))
        << stale.err.toStdString();
    EXPECT_TRUE(stale.err.contains(QStringLiteral("remove the file"))) << stale.err.toStdString();

    lockNaming(sim.process().processId());
    const MonitorRun held = runMonitor(sim.path(), 1.0);
    EXPECT_NE(held.exitCode, 0);
    EXPECT_TRUE(held.err.contains(QStringLiteral("process ") + QString::number(sim.process().processId()) +
                                  QStringLiteral(" (reloki) has the port open (lock file ") + lockFile))
        << held.err.toStdString();

    // The file gone, the same port opens.
    QFile::remove(lockFile);
    const MonitorRun free = runMonitor(sim.path(), 2.0);
    EXPECT_EQ(free.exitCode, 0) << free.err.toStdString();
}

TEST(PtyEndToEnd, ParametersReadSetVerifyAndChangeTheBoardsMasks)
{
    SimProcess sim({QStringLiteral("--seed"), QStringLiteral("4"), QStringLiteral("--duration"), QStringLiteral("60")});
    BoardSession session(std::make_unique<SerialLink>(SerialLinkSettings{sim.path(), {}, 921600, 64 * 1024}));
    ParameterClient client(session);
    session.start();
    ASSERT_TRUE(reloki::test::waitFor([&] { return session.state() == BoardState::Connected; }, 5000));

    QSignalSpy read(&client, &ParameterClient::readAllFinished);
    client.readAll();
    ASSERT_TRUE(read.wait(10000));
    ASSERT_TRUE(read.at(0).at(0).toBool()) << read.at(0).at(1).toString().toStdString();
    ASSERT_TRUE(client.values().count("pdoa.threshold_deg"));
    EXPECT_EQ(std::get<double>(client.values().at("pdoa.threshold_deg")), 165.0);

    // Count the pairs the board masks before and after lowering its threshold.
    int masked = 0;
    int reports = 0;
    QMetaObject::Connection counting =
        QObject::connect(&session, &BoardSession::frameReceived, [&](const BoardFrame &frame) {
            if (const auto *rpp = std::get_if<proto::RppReport>(&frame.frame.message)) {
                ++reports;
                for (int pair = 0; pair < 6; ++pair)
                    masked += (rpp->boardMask >> pair) & 1 ? 0 : 1;
            }
        });
    ASSERT_TRUE(reloki::test::waitFor([&] { return reports >= 40; }, 8000));
    const double maskedBefore = static_cast<double>(masked) / reports;

    QSignalSpy set(&client, &ParameterClient::setFinished);
    client.set("pdoa.threshold_deg", 95.0);
    ASSERT_TRUE(set.wait(5000));
    EXPECT_TRUE(set.at(0).at(1).toBool()) << set.at(0).at(2).toString().toStdString();
    masked = 0;
    reports = 0;
    ASSERT_TRUE(reloki::test::waitFor([&] { return reports >= 40; }, 8000));
    const double maskedAfter = static_cast<double>(masked) / reports;
    EXPECT_GT(maskedAfter, maskedBefore + 0.5) << maskedBefore << " -> " << maskedAfter;

    // Out of range is refused with the limits, and nothing changes.
    client.set("pdoa.threshold_deg", 200.0);
    ASSERT_TRUE(set.wait(5000));
    EXPECT_FALSE(set.at(1).at(1).toBool());
    EXPECT_TRUE(set.at(1).at(2).toString().contains(QStringLiteral("out of range")))
        << set.at(1).at(2).toString().toStdString();
    QObject::disconnect(counting);
    session.close();
}
