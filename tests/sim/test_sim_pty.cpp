// End to end: the real `reloki sim --pty` binary, read through its
// pseudo-terminal with plain POSIX calls.
#include "SimTestSupport.h"

#include <QElapsedTimer>
#include <QFileInfo>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <fcntl.h>
#include "SimProcess.h"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

using namespace reloki;
using namespace reloki::sim::testing;
using reloki::test::SimProcess;

namespace {

/// Opens a pty slave like a minimal serial client: raw, non-blocking.
int openRaw(const QString &path)
{
    const int fd = ::open(path.toLocal8Bit().constData(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0)
        return fd;
    termios t{};
    ::tcgetattr(fd, &t);
    ::cfmakeraw(&t);
    ::tcsetattr(fd, TCSANOW, &t);
    return fd;
}

std::vector<std::uint8_t> readFor(int fd, int milliseconds)
{
    std::vector<std::uint8_t> bytes;
    QElapsedTimer clock;
    clock.start();
    while (clock.elapsed() < milliseconds) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 20) > 0 && (p.revents & POLLIN)) {
            std::uint8_t buffer[4096];
            const ssize_t n = ::read(fd, buffer, sizeof buffer);
            if (n > 0)
                bytes.insert(bytes.end(), buffer, buffer + n);
        }
    }
    return bytes;
}

} // namespace

TEST(SimPty, ServesBoardInfoAndRppReportsOnThePseudoTerminal)
{
    SimProcess sim({QStringLiteral("--duration"), QStringLiteral("3")});
    ASSERT_TRUE(sim.firstLine().startsWith(QStringLiteral("PTY /dev/"))) << sim.firstLine().toStdString();
    const int fd = openRaw(sim.path());
    ASSERT_GE(fd, 0) << sim.path().toStdString();

    // Ask as well, in case the boot-time board info was read by nobody.
    const std::vector<std::uint8_t> request = proto::encodeFrame(proto::BoardInfoRequest{}, 1, 0);
    ASSERT_EQ(::write(fd, request.data(), request.size()), static_cast<ssize_t>(request.size()));
    const std::vector<std::uint8_t> bytes = readFor(fd, 1000);
    ::close(fd);

    proto::FrameDecoder decoder;
    const auto frames = decodeAll(bytes, &decoder);
    const auto infos = messagesOf<proto::BoardInfo>(frames);
    ASSERT_FALSE(infos.empty());
    EXPECT_EQ(infos.front().boardId, 3);
    EXPECT_EQ(infos.front().protocolVersion, proto::kProtocolVersion);
    EXPECT_GE(messagesOf<proto::RppReport>(frames).size(), 10u);
    EXPECT_EQ(decoder.counters().crcErrors, 0u);

    ASSERT_TRUE(sim.process().waitForFinished(8000));
    EXPECT_EQ(sim.process().exitStatus(), QProcess::NormalExit);
    EXPECT_EQ(sim.process().exitCode(), 0);
    EXPECT_TRUE(QString::fromUtf8(sim.process().readAllStandardError()).contains(QStringLiteral("served board 3")));
}

TEST(SimPty, SigtermEndsTheSimulatorCleanly)
{
    SimProcess sim({});
    ASSERT_TRUE(sim.firstLine().startsWith(QStringLiteral("PTY "))) << sim.firstLine().toStdString();
    const QString tty = sim.path();
    sim.process().terminate();
    ASSERT_TRUE(sim.process().waitForFinished(5000));
    EXPECT_EQ(sim.process().exitStatus(), QProcess::NormalExit);
    EXPECT_EQ(sim.process().exitCode(), 0);
}

TEST(SimPty, TheLinkFollowsEveryReplugToANewTty)
{
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString link = dir.filePath(QStringLiteral("board3"));
    SimProcess sim({QStringLiteral("--link"), link, QStringLiteral("--unplug-every"), QStringLiteral("1"),
                    QStringLiteral("--unplug-for"), QStringLiteral("0.4"), QStringLiteral("--duration"),
                    QStringLiteral("2.8")});
    ASSERT_EQ(sim.firstLine(), QStringLiteral("PTY ") + link);
    const QString first = QFileInfo(link).symLinkTarget();
    ASSERT_TRUE(first.startsWith(QStringLiteral("/dev/"))) << first.toStdString();

    // A client holding the old tty sees it go away.
    const int fd = openRaw(link);
    ASSERT_GE(fd, 0);
    EXPECT_EQ(sim.readLine(4000), QStringLiteral("PTY ") + link); // replugged
    const QString second = QFileInfo(link).symLinkTarget();
    EXPECT_NE(second, first);
    pollfd p{fd, POLLIN, 0};
    ::poll(&p, 1, 100);
    EXPECT_TRUE(p.revents & (POLLHUP | POLLERR)) << p.revents;
    ::close(fd);

    const int again = openRaw(link);
    ASSERT_GE(again, 0);
    const auto frames = decodeAll(readFor(again, 400));
    ::close(again);
    ASSERT_FALSE(frames.empty());
    EXPECT_TRUE(std::holds_alternative<proto::BoardInfo>(frames.front().message)); // freshly booted

    ASSERT_TRUE(sim.process().waitForFinished(8000));
    EXPECT_EQ(sim.process().exitCode(), 0);
    EXPECT_FALSE(QFileInfo::exists(link)); // removed on exit
    EXPECT_FALSE(QFileInfo(link).isSymLink());
}

TEST(SimPty, AHostThatNeverReadsDoesNotBlockTheSimulator)
{
    SimProcess sim({QStringLiteral("--duration"), QStringLiteral("20"), QStringLiteral("--speed"), QStringLiteral("10"),
                    QStringLiteral("--garbage-rate"), QStringLiteral("0.3")});
    ASSERT_TRUE(sim.firstLine().startsWith(QStringLiteral("PTY "))) << sim.firstLine().toStdString();
    QElapsedTimer clock;
    clock.start();
    ASSERT_TRUE(sim.process().waitForFinished(8000));
    EXPECT_LT(clock.elapsed(), 5000); // 20 s simulated at 10x
    EXPECT_EQ(sim.process().exitCode(), 0);
    const QString err = QString::fromUtf8(sim.process().readAllStandardError());
    const QRegularExpressionMatch discarded =
        QRegularExpression(QStringLiteral("(\\d+) bytes discarded unread")).match(err);
    ASSERT_TRUE(discarded.hasMatch()) << err.toStdString();
    EXPECT_GT(discarded.captured(1).toLongLong(), 0) << err.toStdString();
}

TEST(SimPty, InvalidOptionsExitWithTwoAndNameTheOption)
{
    struct Case {
        QStringList arguments;
        QString named;
    };
    const QList<Case> cases = {
        {{QStringLiteral("--agents"), QStringLiteral("1")}, QStringLiteral("--agents")},
        {{QStringLiteral("--scenario"), QStringLiteral("circus")}, QStringLiteral("--scenario")},
        {{QStringLiteral("--array"), QStringLiteral("hexagon")}, QStringLiteral("--array")},
        {{QStringLiteral("--board"), QStringLiteral("4")}, QStringLiteral("--board")},
        {{QStringLiteral("--seed"), QStringLiteral("-3")}, QStringLiteral("--seed")},
        {{QStringLiteral("--speed"), QStringLiteral("0")}, QStringLiteral("--speed")},
        {{QStringLiteral("--duration"), QStringLiteral("soon")}, QStringLiteral("--duration")},
        {{QStringLiteral("--garbage-rate"), QStringLiteral("1.5")}, QStringLiteral("--garbage-rate")},
        {{QStringLiteral("--bitflip-rate"), QStringLiteral("-1")}, QStringLiteral("--bitflip-rate")},
        {{QStringLiteral("--drop-rate"), QStringLiteral("x")}, QStringLiteral("--drop-rate")},
        {{QStringLiteral("--host-drop-rate"), QStringLiteral("1")}, QStringLiteral("--host-drop-rate")},
        {{QStringLiteral("--reboot-every"), QStringLiteral("0")}, QStringLiteral("--reboot-every")},
        {{QStringLiteral("--unplug-every"), QStringLiteral("5")}, QStringLiteral("--unplug-for")},
        {{QStringLiteral("--readings"), QStringLiteral("5")}, QStringLiteral("--readings")},
        {{QStringLiteral("--scenario"), QStringLiteral("sweep"), QStringLiteral("--agents"), QStringLiteral("4")},
         QStringLiteral("--agents")},
        {{QStringLiteral("--scenario"), QStringLiteral("sweep"), QStringLiteral("--pan"), QStringLiteral("10:0:5")},
         QStringLiteral("--pan")},
        {{QStringLiteral("--bogus")}, QStringLiteral("bogus")},
    };
    for (const Case &c : cases) {
        QProcess process;
        process.start(QStringLiteral(RELOKI_CLI),
                      QStringList{QStringLiteral("sim"), QStringLiteral("--pty")} + c.arguments);
        ASSERT_TRUE(process.waitForFinished(10000)) << c.arguments.join(QLatin1Char(' ')).toStdString();
        const QString err = QString::fromUtf8(process.readAllStandardError());
        EXPECT_EQ(process.exitCode(), 2) << c.arguments.join(QLatin1Char(' ')).toStdString();
        EXPECT_TRUE(err.contains(c.named)) << err.toStdString();
        EXPECT_TRUE(process.readAllStandardOutput().isEmpty()); // no PTY line: nothing was served
    }
    QProcess withoutPty;
    withoutPty.start(QStringLiteral(RELOKI_CLI), {QStringLiteral("sim")});
    ASSERT_TRUE(withoutPty.waitForFinished(10000));
    EXPECT_EQ(withoutPty.exitCode(), 2);
    EXPECT_TRUE(QString::fromUtf8(withoutPty.readAllStandardError()).contains(QStringLiteral("--pty")));
}
