#include "BoardSession.h"
#include "FakeLink.h"
#include "FrameDecoder.h"
#include "WaitFor.h"

#include <QSignalSpy>
#include <QTest>

#include <gtest/gtest.h>

using namespace reloki;
using reloki::test::fakeBoardInfo;
using reloki::test::FakeLink;

namespace {

// The host messages in what the fake link was given.
std::vector<proto::Message> hostMessages(const FakeLink &link)
{
    std::vector<proto::Message> messages;
    proto::FrameDecoder decoder;
    for (const QByteArray &bytes : link.written)
        decoder.feed(std::span(reinterpret_cast<const std::uint8_t *>(bytes.constData()),
                               static_cast<std::size_t>(bytes.size())),
                     [&](proto::DecodedFrame &&f) { messages.push_back(f.message); });
    return messages;
}

struct Fixture {
    Fixture(BoardSessionOptions options = {})
    {
        auto owned = std::make_unique<FakeLink>();
        link = owned.get();
        session = std::make_unique<BoardSession>(std::move(owned), options);
    }
    FakeLink *link = nullptr;
    std::unique_ptr<BoardSession> session;
};

} // namespace

TEST(BoardSession, HandshakeAsksForBoardInfoAndConnects)
{
    Fixture f;
    QSignalSpy infos(f.session.get(), &BoardSession::boardInfoReceived);
    f.session->start();
    EXPECT_EQ(f.session->state(), BoardState::Handshaking);
    const auto sent = hostMessages(*f.link);
    ASSERT_EQ(sent.size(), 1u);
    EXPECT_TRUE(std::holds_alternative<proto::BoardInfoRequest>(sent[0]));

    f.link->deliver(fakeBoardInfo(), 0, 100);
    EXPECT_EQ(f.session->state(), BoardState::Connected);
    EXPECT_EQ(infos.count(), 1);
    ASSERT_TRUE(f.session->boardInfo());
    EXPECT_EQ(f.session->boardInfo()->boardId, 3);
    EXPECT_EQ(f.link->rememberedSerial, QStringLiteral("RLK-3"));
}

TEST(BoardSession, RetriesTheHandshakeUntilTheBoardAnswers)
{
    BoardSessionOptions options;
    options.handshakeRetryMs = 150;
    options.staleAfterMs = 10000;
    Fixture f(options);
    f.session->start();
    QTest::qWait(500);
    EXPECT_GE(hostMessages(*f.link).size(), 3u);
    EXPECT_EQ(f.session->state(), BoardState::Handshaking);
}

TEST(BoardSession, RefusesAnotherMajorVersionNamingBoth)
{
    Fixture f;
    QSignalSpy errors(f.session.get(), &BoardSession::errorOccurred);
    f.session->start();
    f.link->deliver(fakeBoardInfo(0x0200), 0, 100);
    EXPECT_EQ(f.session->state(), BoardState::Incompatible);
    ASSERT_EQ(errors.count(), 1);
    const QString message = errors.at(0).at(0).toString();
    EXPECT_TRUE(message.contains(QStringLiteral("2.0"))) << message.toStdString();
    EXPECT_TRUE(message.contains(QStringLiteral("1.0"))) << message.toStdString();
    EXPECT_FALSE(f.link->isOpen);
    // Nothing more is taken from an incompatible board.
    QSignalSpy frames(f.session.get(), &BoardSession::frameReceived);
    f.link->deliver(proto::LogLine{}, 1, 200);
    EXPECT_EQ(frames.count(), 0);
}

TEST(BoardSession, AcceptsANewerMinorVersion)
{
    Fixture f;
    f.session->start();
    f.link->deliver(fakeBoardInfo(0x0107), 0, 100);
    EXPECT_EQ(f.session->state(), BoardState::Connected);
}

TEST(BoardSession, GoesStaleWithoutFramesAndRecovers)
{
    BoardSessionOptions options;
    options.staleAfterMs = 300;
    Fixture f(options);
    f.session->start();
    f.link->deliver(fakeBoardInfo(), 0, 100);
    ASSERT_EQ(f.session->state(), BoardState::Connected);
    QTest::qWait(600);
    EXPECT_EQ(f.session->state(), BoardState::Stale);
    f.link->deliver(proto::LogLine{}, 1, 200);
    EXPECT_EQ(f.session->state(), BoardState::Connected);
}

/// A session that calls a port without frames silent after 300 ms.
Fixture quickToCallSilent()
{
    BoardSessionOptions options;
    options.noFramesWarnMs = 300;
    options.staleAfterMs = 10000;
    return Fixture(options);
}

TEST(BoardSession, AReplayedBoardIsReplayingAndAPauseNeverMakesItStale)
{
    BoardSessionOptions options;
    options.staleAfterMs = 300;
    options.noFramesWarnMs = 300;
    options.replay = true;
    Fixture f(options);
    QSignalSpy silent(f.session.get(), &BoardSession::noFramesFromPort);
    f.session->start();
    f.link->deliver(fakeBoardInfo(), 0, 100);
    ASSERT_EQ(f.session->state(), BoardState::Replaying);
    EXPECT_EQ(boardStateName(f.session->state()), QStringLiteral("replaying"));
    QTest::qWait(600);
    EXPECT_EQ(f.session->state(), BoardState::Replaying);
    EXPECT_EQ(silent.count(), 0);
}

TEST(BoardSession, SaysOnceWhenAPortGivesNoFrames)
{
    Fixture f = quickToCallSilent();
    QSignalSpy silent(f.session.get(), &BoardSession::noFramesFromPort);
    f.session->start();
    emit f.link->bytesReceived(QByteArray("login: "), 0);
    QTest::qWait(800);
    ASSERT_EQ(silent.count(), 1);
    const QString message = silent.at(0).at(0).toString();
    EXPECT_TRUE(message.contains(QStringLiteral("no frames from this port for"))) << message.toStdString();
    EXPECT_TRUE(message.contains(QStringLiteral("is a ReLoki board on it?"))) << message.toStdString();
    EXPECT_TRUE(message.contains(QStringLiteral("7 byte(s) received, 7 of them garbage"))) << message.toStdString();
}

TEST(BoardSession, ABoardThatAnswersIsNeverCalledSilent)
{
    Fixture f = quickToCallSilent();
    QSignalSpy silent(f.session.get(), &BoardSession::noFramesFromPort);
    f.session->start();
    f.link->deliver(fakeBoardInfo(), 0, 100);
    QTest::qWait(600);
    EXPECT_EQ(silent.count(), 0);
}

TEST(BoardSession, ReconnectsWithBackoffAndReportsOncePerCycle)
{
    BoardSessionOptions options;
    options.reconnectInitialMs = 20;
    options.reconnectMaxMs = 80;
    Fixture f(options);
    QSignalSpy errors(f.session.get(), &BoardSession::errorOccurred);
    f.session->start();
    f.link->deliver(fakeBoardInfo(), 0, 100);
    f.link->failOpens = 4;
    f.link->unplug();
    EXPECT_EQ(f.session->state(), BoardState::Reconnecting);
    ASSERT_TRUE(reloki::test::waitFor([&] { return f.session->state() == BoardState::Handshaking; }, 2000));
    EXPECT_EQ(f.link->opens, 6);  // first open, 4 failures, the success
    EXPECT_EQ(errors.count(), 1); // the unplug; the failed reopens are the same cycle
    EXPECT_EQ(f.session->reconnects(), 1);
    f.link->deliver(fakeBoardInfo(), 0, 50); // the board after the replug
    EXPECT_EQ(f.session->state(), BoardState::Connected);
    f.link->unplug();
    EXPECT_EQ(errors.count(), 2); // a new cycle reports again
}

TEST(BoardSession, DetectsRebootsAndHandshakesAgain)
{
    Fixture f;
    QSignalSpy reboots(f.session.get(), &BoardSession::boardRebooted);
    f.session->start();
    f.link->deliver(fakeBoardInfo(), 0, 100);
    f.link->deliver(proto::LogLine{}, 1, 200000);
    f.link->written.clear();
    f.link->deliver(proto::LogLine{}, 0, 1000); // time went back
    EXPECT_EQ(reboots.count(), 1);
    EXPECT_EQ(f.session->counters().reboots, 1u);
    EXPECT_EQ(f.session->state(), BoardState::Handshaking);
    const auto sent = hostMessages(*f.link);
    ASSERT_EQ(sent.size(), 1u);
    EXPECT_TRUE(std::holds_alternative<proto::BoardInfoRequest>(sent[0]));
}

TEST(BoardSession, SendReportsARefusedWrite)
{
    Fixture f;
    f.session->start();
    f.link->refuseWrites = true;
    EXPECT_FALSE(f.session->send(proto::ParamListRequest{}).has_value());
    f.link->refuseWrites = false;
    const auto first = f.session->send(proto::ParamListRequest{});
    const auto second = f.session->send(proto::ParamListRequest{});
    ASSERT_TRUE(first && second);
    EXPECT_EQ(static_cast<std::uint16_t>(*first + 1), *second);
}

TEST(BoardSession, CloseIsFinal)
{
    Fixture f;
    f.session->start();
    f.session->close();
    EXPECT_EQ(f.session->state(), BoardState::Closed);
    f.link->unplug();
    QTest::qWait(50);
    EXPECT_EQ(f.session->state(), BoardState::Closed);
}
