#include "BoardPresence.h"
#include "TimeText.h"

#include <gtest/gtest.h>

using namespace reloki;

namespace {

const QString kBoard = QStringLiteral("board 3");
constexpr qint64 kStartUs = 1'700'000'000'000'000;

QString textOf(const std::optional<BoardPresence::Line> &line) { return line ? line->text : QString(); }

} // namespace

TEST(BoardPresence, DurationsReadAsPeopleSayThem)
{
    EXPECT_EQ(durationText(7.4), QStringLiteral("7 s"));
    EXPECT_EQ(durationText(200.0), QStringLiteral("3 min 20 s"));
    EXPECT_EQ(durationText(3900.0), QStringLiteral("1 h 05 min"));
    EXPECT_EQ(durationText(-1.0), QStringLiteral("0 s"));
}

TEST(BoardPresence, AnUnplugIsALossWithThePortsErrorAsDetailAndAReturnSaysHowLong)
{
    BoardPresence presence;
    EXPECT_FALSE(presence.follow(BoardState::Handshaking, kBoard, kStartUs, 0));
    EXPECT_FALSE(presence.follow(BoardState::Connected, kBoard, kStartUs, kStartUs));
    const QString error = QStringLiteral("/dev/pts/4: Inappropriate ioctl for device");
    EXPECT_TRUE(presence.takeError(BoardState::Connected, error));

    const auto lost = presence.follow(BoardState::Reconnecting, kBoard, kStartUs + 1'000'000, kStartUs);
    ASSERT_TRUE(lost);
    EXPECT_EQ(lost->severity, proto::Severity::Warning);
    const QString at = clockTimeText(kStartUs + 1'000'000);
    EXPECT_TRUE(lost->text.startsWith(QStringLiteral("board 3 lost at %1: its port went away").arg(at)))
        << lost->text.toStdString();
    EXPECT_TRUE(lost->text.endsWith(QStringLiteral("(detail: %1)").arg(error))) << lost->text.toStdString();

    // Reconnecting: the port opens, the board answers.
    EXPECT_FALSE(presence.follow(BoardState::Handshaking, kBoard, kStartUs + 7'500'000, kStartUs));
    const auto back = presence.follow(BoardState::Connected, kBoard, kStartUs + 8'000'000, kStartUs);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->severity, proto::Severity::Info);
    EXPECT_EQ(back->text, QStringLiteral("board 3 back at %1 after 7 s").arg(clockTimeText(kStartUs + 8'000'000)));
}

TEST(BoardPresence, ASilentBoardIsLostFromItsLastFrameAndItsPortGoingLaterIsSaidOnce)
{
    BoardPresence presence;
    presence.follow(BoardState::Connected, kBoard, kStartUs, kStartUs);
    const qint64 lastFrame = kStartUs + 10'000'000;
    const auto lost = presence.follow(BoardState::Stale, kBoard, lastFrame + 2'000'000, lastFrame);
    ASSERT_TRUE(lost);
    EXPECT_TRUE(textOf(lost).startsWith(
        QStringLiteral("board 3 lost at %1: no frames from it for 2 s").arg(clockTimeText(lastFrame))))
        << textOf(lost).toStdString();

    EXPECT_TRUE(presence.takeError(BoardState::Stale, QStringLiteral("gone")));
    const auto gone = presence.follow(BoardState::Reconnecting, kBoard, lastFrame + 5'000'000, lastFrame);
    EXPECT_TRUE(textOf(gone).contains(QStringLiteral("its port went away too"))) << textOf(gone).toStdString();
    EXPECT_TRUE(textOf(gone).endsWith(QStringLiteral("(detail: gone)")));

    const auto back = presence.follow(BoardState::Connected, kBoard, lastFrame + 12'000'000, lastFrame);
    EXPECT_TRUE(textOf(back).endsWith(QStringLiteral("after 12 s"))) << textOf(back).toStdString();
}

TEST(BoardPresence, APortThatNeverHadABoardOrAReplayIsNeverALoss)
{
    BoardPresence port;
    EXPECT_FALSE(port.takeError(BoardState::Handshaking, QStringLiteral("no such port")));
    EXPECT_FALSE(port.follow(BoardState::Reconnecting, kBoard, kStartUs, 0));

    BoardPresence replay;
    EXPECT_FALSE(replay.follow(BoardState::Replaying, kBoard, kStartUs, kStartUs));
    EXPECT_FALSE(replay.takeError(BoardState::Replaying, QStringLiteral("the replay is closed")));
    EXPECT_FALSE(replay.follow(BoardState::Reconnecting, kBoard, kStartUs, kStartUs));

    // Closed by the user: nothing said then, but a return says how long.
    BoardPresence closed;
    closed.follow(BoardState::Connected, kBoard, kStartUs, kStartUs);
    EXPECT_FALSE(closed.follow(BoardState::Closed, kBoard, kStartUs, kStartUs));
    EXPECT_TRUE(textOf(closed.follow(BoardState::Connected, kBoard, kStartUs + 3'000'000, kStartUs))
                    .endsWith(QStringLiteral("after 3 s")));
}
