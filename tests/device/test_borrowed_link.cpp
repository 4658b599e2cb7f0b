// BorrowedLink: a check shares the port a live session holds. It sees the
// owner's bytes once open, writes through the owner (in the owner's
// thread), and never opens or closes the owner's port.
#include "BorrowedLink.h"
#include "Conformance.h"
#include "FakeLink.h"

#include <QCoreApplication>
#include <QSignalSpy>
#include <QTest>
#include <QThread>

#include <gtest/gtest.h>

#include <set>

using reloki::BorrowedLink;
using reloki::test::FakeLink;

namespace {

QByteArray bytes(const char *text) { return QByteArray(text); }

} // namespace

TEST(BorrowedLink, SharesTheOwnersPortWithoutOpeningOrClosingIt)
{
    FakeLink owner;
    owner.open();
    BorrowedLink link(owner);
    EXPECT_EQ(link.description(), QStringLiteral("fake"));
    QSignalSpy opened(&link, &reloki::Link::opened);
    QSignalSpy received(&link, &reloki::Link::bytesReceived);
    emit owner.bytesReceived(bytes("before"), 1);
    EXPECT_FALSE(link.write(bytes("too early")));
    link.open();
    ASSERT_TRUE(opened.wait(1000));
    EXPECT_EQ(owner.opens, 1);
    EXPECT_EQ(received.count(), 0) << "bytes before its open are not its";

    emit owner.bytesReceived(bytes("frame"), 7);
    ASSERT_EQ(received.count(), 1);
    EXPECT_EQ(received.at(0).at(0).toByteArray(), bytes("frame"));
    EXPECT_EQ(received.at(0).at(1).toLongLong(), 7);

    EXPECT_TRUE(link.write(bytes("request")));
    EXPECT_TRUE(owner.written.isEmpty()) << "the write is queued into the owner's thread";
    QCoreApplication::processEvents();
    ASSERT_EQ(owner.written.size(), 1);
    EXPECT_EQ(owner.written.front(), bytes("request"));

    QSignalSpy closed(&link, &reloki::Link::closed);
    link.close();
    EXPECT_EQ(closed.count(), 1);
    EXPECT_EQ(owner.closes, 0);
    EXPECT_TRUE(owner.isOpen);
    emit owner.bytesReceived(bytes("after"), 9);
    EXPECT_EQ(received.count(), 1);
}

TEST(BorrowedLink, ThePortGoingAwayOrAFailEndsIt)
{
    FakeLink owner;
    owner.open();
    BorrowedLink link(owner);
    QSignalSpy errors(&link, &reloki::Link::errorOccurred);
    link.open();
    QCoreApplication::processEvents();
    owner.unplug();
    ASSERT_EQ(errors.count(), 1);
    EXPECT_EQ(errors.at(0).at(0).toString(), QStringLiteral("fake: port went away"));
    EXPECT_FALSE(link.write(bytes("request")));

    BorrowedLink other(owner);
    QSignalSpy otherErrors(&other, &reloki::Link::errorOccurred);
    other.open();
    QCoreApplication::processEvents();
    other.fail(QStringLiteral("the station is closing"));
    other.fail(QStringLiteral("twice"));
    ASSERT_EQ(otherErrors.count(), 1);
    EXPECT_FALSE(other.write(bytes("request")));
}

TEST(BorrowedLink, WorksFromAnotherThread)
{
    FakeLink owner; // this thread's
    owner.open();
    QThread worker;
    auto *link = new BorrowedLink(owner);
    link->moveToThread(&worker);
    QObject::connect(&worker, &QThread::finished, link, &QObject::deleteLater);
    std::atomic<bool> gotBytes = false;
    QObject::connect(link, &reloki::Link::bytesReceived, link, [&](const QByteArray &b) {
        // In the worker: the answer goes back through the owner.
        gotBytes = true;
        link->write(b + "-echo");
    });
    worker.start();
    QMetaObject::invokeMethod(link, [link] { link->open(); });
    QTest::qWait(50);
    emit owner.bytesReceived(bytes("ping"), 1);
    for (int i = 0; i < 100 && owner.written.isEmpty(); ++i)
        QTest::qWait(10);
    worker.quit();
    worker.wait();
    EXPECT_TRUE(gotBytes);
    ASSERT_EQ(owner.written.size(), 1);
    EXPECT_EQ(owner.written.front(), bytes("ping-echo"));
}

TEST(ConformanceStages, EveryRequirementIsInAStageAndTheWritesOnlyWhenAllowed)
{
    std::set<std::string> covered;
    for (const reloki::ConformanceStage &stage : reloki::ConformanceSuite::stages(true)) {
        EXPECT_FALSE(stage.what.empty());
        covered.insert(stage.requirements.begin(), stage.requirements.end());
    }
    for (const std::string_view id : reloki::ConformanceSuite::requirementIds())
        EXPECT_TRUE(covered.count(std::string(id))) << id;
    const auto readOnly = reloki::ConformanceSuite::stages(false);
    EXPECT_EQ(readOnly.size() + 1, reloki::ConformanceSuite::stages(true).size());
    for (const reloki::ConformanceStage &stage : readOnly)
        for (const std::string &id : stage.requirements)
            EXPECT_NE(id, "R15") << stage.what;
}
