// SimLink: the simulator in-process behind the Link interface, driven by
// a QTimer in real time, or stepped by its owner.
#include "SimTestSupport.h"

#include "SimLink.h"
#include "WaitFor.h"

#include <QDateTime>
#include <QSignalSpy>
#include <QTest>

#include <gtest/gtest.h>

using namespace reloki;
using namespace reloki::sim;
using namespace reloki::sim::testing;

namespace {

/// Collects and decodes what a link delivers.
class Receiver {
public:
    explicit Receiver(SimLink &link)
    {
        QObject::connect(&link, &Link::bytesReceived, [this](const QByteArray &bytes, qint64 hostTimeUs) {
            m_lastHostTimeUs = hostTimeUs;
            m_decoder.feed(std::span(reinterpret_cast<const std::uint8_t *>(bytes.constData()),
                                     static_cast<std::size_t>(bytes.size())),
                           [this](proto::DecodedFrame &&f) { m_frames.push_back(std::move(f)); });
        });
    }
    const std::vector<proto::DecodedFrame> &frames() const { return m_frames; }
    const proto::LinkCounters &counters() const { return m_decoder.counters(); }
    qint64 lastHostTimeUs() const { return m_lastHostTimeUs; }

private:
    proto::FrameDecoder m_decoder;
    std::vector<proto::DecodedFrame> m_frames;
    qint64 m_lastHostTimeUs = 0;
};

QByteArray frameBytes(const proto::Message &message, std::uint16_t seq)
{
    const std::vector<std::uint8_t> bytes = proto::encodeFrame(message, seq, 0);
    return QByteArray(reinterpret_cast<const char *>(bytes.data()), static_cast<qsizetype>(bytes.size()));
}

template <typename T>
int countOf(const Receiver &r)
{
    return static_cast<int>(messagesOf<T>(r.frames()).size());
}

SimLinkSettings fastSettings(double speed = 10.0)
{
    SimLinkSettings settings;
    settings.speed = speed;
    return settings;
}

} // namespace

TEST(SimLink, OpensAsynchronouslyAndStreamsTheBoardWithHostTimestamps)
{
    SimLink link(fastSettings());
    EXPECT_EQ(link.description(), QStringLiteral("simulated board 3 (paper-3agents, seed 1)"));
    Receiver receiver(link);
    QSignalSpy opened(&link, &Link::opened);
    link.open();
    EXPECT_EQ(opened.count(), 0); // not before the event loop runs
    ASSERT_TRUE(reloki::test::waitFor([&] { return opened.count() == 1; }, 2000));
    EXPECT_TRUE(link.isOpen());

    ASSERT_TRUE(reloki::test::waitFor([&] { return countOf<proto::RppReport>(receiver) > 20; }, 5000));
    EXPECT_GE(countOf<proto::BoardInfo>(receiver), 1);
    EXPECT_EQ(receiver.counters().crcErrors, 0u);
    const qint64 nowUs = QDateTime::currentMSecsSinceEpoch() * 1000;
    EXPECT_NEAR(static_cast<double>(receiver.lastHostTimeUs()), static_cast<double>(nowUs), 1e6);
}

TEST(SimLink, HostWritesReachTheBoard)
{
    SimLink link(fastSettings());
    Receiver receiver(link);
    QSignalSpy opened(&link, &Link::opened);
    EXPECT_FALSE(link.write(frameBytes(proto::BoardInfoRequest{}, 1))); // not open yet
    link.open();
    ASSERT_TRUE(reloki::test::waitFor([&] { return opened.count() == 1; }, 2000));
    ASSERT_TRUE(reloki::test::waitFor([&] { return countOf<proto::BoardInfo>(receiver) >= 1; }, 3000)); // booted
    EXPECT_TRUE(link.write(frameBytes(proto::ParamSet{"pdoa.threshold_deg", 150.0}, 7)));
    ASSERT_TRUE(reloki::test::waitFor([&] { return countOf<proto::Ack>(receiver) >= 1; }, 2000));
    const proto::Ack ack = messagesOf<proto::Ack>(receiver.frames()).front();
    EXPECT_EQ(ack.code, proto::AckCode::Ok);
    EXPECT_EQ(ack.requestSeq, 7);
    EXPECT_EQ(link.board().parameters().live("pdoa.threshold_deg"), ParameterValue{150.0});
}

TEST(SimLink, CloseStopsTheStream)
{
    SimLink link(fastSettings());
    Receiver receiver(link);
    QSignalSpy opened(&link, &Link::opened);
    QSignalSpy closed(&link, &Link::closed);
    QSignalSpy bytes(&link, &Link::bytesReceived);
    link.open();
    ASSERT_TRUE(reloki::test::waitFor([&] { return opened.count() == 1; }, 2000));
    ASSERT_TRUE(reloki::test::waitFor([&] { return bytes.count() > 0; }, 2000));
    link.close();
    EXPECT_EQ(closed.count(), 1);
    const int before = bytes.count();
    QTest::qWait(200);
    EXPECT_EQ(bytes.count(), before);
    EXPECT_FALSE(link.write(frameBytes(proto::BoardInfoRequest{}, 2)));
}

TEST(SimLink, AnUnplugReportsAnErrorAndTheBoardComesBackAfterThePause)
{
    SimLinkSettings settings = fastSettings(10.0);
    settings.faults.unplugEveryS = 3.0;
    settings.faults.unplugForS = 1.5;
    SimLink link(settings);
    Receiver receiver(link);
    QSignalSpy opened(&link, &Link::opened);
    QSignalSpy errors(&link, &Link::errorOccurred);
    link.open();
    ASSERT_TRUE(reloki::test::waitFor([&] { return opened.count() == 1; }, 2000));
    ASSERT_TRUE(reloki::test::waitFor([&] { return errors.count() == 1; }, 3000)); // at 3 s simulated
    EXPECT_TRUE(errors.first().first().toString().contains(QStringLiteral("unplugged")));
    EXPECT_FALSE(link.isOpen());

    // Reconnecting during the pause fails, once per attempt.
    link.open();
    ASSERT_TRUE(reloki::test::waitFor([&] { return errors.count() == 2; }, 1000));
    EXPECT_TRUE(errors.last().first().toString().contains(QStringLiteral("cannot open")));

    // After it the board is back, freshly booted.
    QTest::qWait(200);
    link.open();
    ASSERT_TRUE(reloki::test::waitFor([&] { return opened.count() == 2; }, 1000));
    const std::size_t before = receiver.frames().size();
    ASSERT_TRUE(reloki::test::waitFor([&] { return receiver.frames().size() > before; }, 2000));
    EXPECT_TRUE(std::holds_alternative<proto::BoardInfo>(receiver.frames()[before].message));
    EXPECT_EQ(receiver.frames()[before].seq, 0);
    EXPECT_EQ(receiver.counters().reboots, 1u);
    EXPECT_EQ(link.board().bootCount(), 2u);
}

TEST(SimLink, AStalledBoardHoldsHostWritesAndRefusesWhenTheBacklogIsFull)
{
    SimLinkSettings settings = fastSettings(10.0);
    settings.faults.stallAfterS = 0.5;
    settings.faults.stallForS = 3.0;
    settings.writeBacklogBytes = 200;
    SimLink link(settings);
    Receiver receiver(link);
    QSignalSpy opened(&link, &Link::opened);
    link.open();
    ASSERT_TRUE(reloki::test::waitFor([&] { return opened.count() == 1; }, 2000));
    ASSERT_TRUE(reloki::test::waitFor([&] { return link.simTimeUs() > 600'000; }, 2000));

    int accepted = 0;
    for (std::uint16_t seq = 1; seq <= 20; ++seq)
        accepted += link.write(frameBytes(proto::ParamGet{"pdoa.threshold_deg"}, seq)) ? 1 : 0;
    EXPECT_GT(accepted, 0);
    EXPECT_LT(accepted, 20);
    QTest::qWait(100);
    EXPECT_EQ(countOf<proto::ParamValue>(receiver), 0); // not read while stalled
    EXPECT_GT(countOf<proto::RppReport>(receiver), 0);  // but the board keeps sending

    // When the stall ends the held requests are answered.
    ASSERT_TRUE(reloki::test::waitFor([&] { return countOf<proto::ParamValue>(receiver) == accepted; }, 3000));
}

TEST(SimLink, ASteppedLinkRunsOnlyWhenAdvancedAndStampsItsStartPlusTheSimulationTime)
{
    SimLinkSettings settings;
    settings.steppedFromHostUs = 1'700'000'000'000'000;
    SimLink link(settings);
    Receiver receiver(link);
    QSignalSpy opened(&link, &Link::opened);
    link.open();
    ASSERT_TRUE(reloki::test::waitFor([&] { return opened.count() == 1; }, 2000));
    QTest::qWait(100);
    EXPECT_TRUE(receiver.frames().empty()); // no timer: the wall clock moves nothing
    EXPECT_EQ(link.simTimeUs(), 0u);

    link.advanceTo(3'000'000);
    EXPECT_EQ(link.simTimeUs(), 3'000'000u);
    EXPECT_EQ(receiver.lastHostTimeUs(), *settings.steppedFromHostUs + 3'000'000);
    // Exactly what the board itself sends in those three seconds.
    SimulatedBoard board(settings.scenario, settings.scenario.defaultBoard());
    std::vector<std::uint8_t> expected;
    board.advanceTo(3'000'000, expected);
    proto::FrameDecoder decoder;
    std::size_t expectedFrames = 0;
    decoder.feed(expected, [&](proto::DecodedFrame &&) { ++expectedFrames; });
    EXPECT_GT(countOf<proto::RppReport>(receiver), 20);
    EXPECT_EQ(receiver.frames().size(), expectedFrames);

    link.advanceTo(1'000'000); // time does not run backwards
    EXPECT_EQ(link.simTimeUs(), 3'000'000u);
}
