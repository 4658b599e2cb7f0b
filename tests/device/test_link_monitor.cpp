// LinkMonitor: `reloki monitor`'s watch of one board: each neighbour's RPP
// reports counted, one end on a stop request or an incompatible board;
// and RunLimit, the end of a command-line run it and the others share.
#include "FakeLink.h"
#include "LinkMonitor.h"

#include <QSignalSpy>
#include <QTest>

#include <gtest/gtest.h>

#include <atomic>

using namespace reloki;
using reloki::test::fakeBoardInfo;
using reloki::test::FakeLink;

namespace {

proto::RppReport rpp(std::uint16_t sourceId, bool twrOk, float rangeM, proto::BoardBearingStatus status)
{
    proto::RppReport report;
    report.sourceId = sourceId;
    report.twrOk = twrOk;
    report.rangeM = rangeM;
    report.boardStatus = status;
    return report;
}

} // namespace

TEST(LinkMonitor, CountsEachNeighboursReportsAndEndsOnceOnAStopRequest)
{
    std::atomic<bool> stop = false;
    auto owned = std::make_unique<FakeLink>();
    FakeLink *link = owned.get();
    LinkMonitor monitor(std::move(owned), 0.0, stop);
    QSignalSpy finished(&monitor, &LinkMonitor::finished);
    monitor.start();
    link->deliver(fakeBoardInfo(), 0, 100);
    link->deliver(rpp(7, true, 2.0f, proto::BoardBearingStatus::Ok), 1, 200);
    link->deliver(rpp(7, true, 4.0f, proto::BoardBearingStatus::NoMeasurement), 2, 300);
    link->deliver(rpp(7, false, 0.0f, proto::BoardBearingStatus::Ok), 3, 400);
    link->deliver(rpp(9, false, 0.0f, proto::BoardBearingStatus::NoMeasurement), 4, 500);

    ASSERT_EQ(monitor.neighbours().size(), 2u);
    const NeighbourLinkStats &seven = monitor.neighbours().at(7);
    EXPECT_EQ(seven.rpp, 3u);
    EXPECT_EQ(seven.rangeCount, 2u);
    EXPECT_DOUBLE_EQ(seven.meanRangeM(), 3.0);
    EXPECT_EQ(seven.bearingOk, 2u);
    EXPECT_EQ(monitor.neighbours().at(9).meanRangeM(), 0.0);
    EXPECT_TRUE(monitor.heardBoard());

    stop = true;
    EXPECT_TRUE(finished.wait(1000));
    ASSERT_EQ(finished.count(), 1);
    EXPECT_EQ(finished.at(0).at(0).value<BoardState>(), BoardState::Connected);
    EXPECT_FALSE(link->isOpen);
    QTest::qWait(150);
    EXPECT_EQ(finished.count(), 1);
}

TEST(LinkMonitor, EndsAfterItsDurationAndAtAnIncompatibleBoard)
{
    std::atomic<bool> stop = false;
    LinkMonitor timed(std::make_unique<FakeLink>(), 0.2, stop);
    QSignalSpy timedOut(&timed, &LinkMonitor::finished);
    timed.start();
    EXPECT_TRUE(timedOut.wait(2000));
    EXPECT_FALSE(timed.heardBoard());

    auto owned = std::make_unique<FakeLink>();
    FakeLink *link = owned.get();
    LinkMonitor incompatible(std::move(owned), 0.0, stop);
    QSignalSpy finished(&incompatible, &LinkMonitor::finished);
    incompatible.start();
    link->deliver(fakeBoardInfo(0x0200), 0, 100);
    ASSERT_EQ(finished.count(), 1);
    EXPECT_EQ(finished.at(0).at(0).value<BoardState>(), BoardState::Incompatible);
}

TEST(NeighbourLinkStats, RateIsReportsASecondBetweenTheFirstAndTheLast)
{
    NeighbourLinkStats stats;
    stats.rpp = 1;
    EXPECT_EQ(stats.rateHz(), 0.0);
    stats.rpp = 11;
    stats.firstHostUs = 1'000'000;
    stats.lastHostUs = 3'000'000;
    EXPECT_DOUBLE_EQ(stats.rateHz(), 5.0);
}

TEST(RunLimit, EndsOnceOnAStopRequestOrAfterItsDuration)
{
    std::atomic<bool> stopRequested{false};
    QStringList ends;
    RunLimit timed(stopRequested, 0.2, [&ends](const QString &reason) { ends.append(reason); });
    timed.start();
    EXPECT_TRUE(QTest::qWaitFor([&ends] { return !ends.isEmpty(); }, 5000));
    EXPECT_GE(timed.elapsedMs(), 200);
    QTest::qWait(200);
    EXPECT_EQ(ends, QStringList{QStringLiteral("duration")}) << "once";

    ends.clear();
    RunLimit untimed(stopRequested, 0.0, [&ends](const QString &reason) { ends.append(reason); });
    untimed.start();
    QTest::qWait(200);
    EXPECT_TRUE(ends.isEmpty()) << "no duration: until a stop is requested";
    stopRequested = true;
    EXPECT_TRUE(QTest::qWaitFor([&ends] { return !ends.isEmpty(); }, 5000));
    EXPECT_EQ(ends, QStringList{QStringLiteral("user")});

    ends.clear();
    RunLimit stopped(stopRequested, 0.0, [&ends](const QString &reason) { ends.append(reason); });
    stopped.start();
    stopped.stop();
    QTest::qWait(200);
    EXPECT_TRUE(ends.isEmpty()) << "stopped before it ends";
}
