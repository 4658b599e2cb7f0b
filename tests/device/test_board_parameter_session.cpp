// BoardParameterSession on the simulated board in-process (SimLink): the
// handshake, values written in order and verified by read-back, a value the
// board refuses, the save to flash; and a link where no board answers.

#include "BoardParameterSession.h"
#include "FakeLink.h"
#include "ParameterSchema.h"
#include "SimLink.h"
#include "WaitFor.h"

#include <QSignalSpy>

#include <gtest/gtest.h>

#include <optional>

using namespace reloki;

namespace {

const ParameterSpec &threshold() { return *ParameterSchema::board().find("pdoa.threshold_deg"); }

} // namespace

TEST(BoardParameterSession, WritesEachValueInOrderVerifiedThenSaves)
{
    sim::SimLinkSettings settings;
    settings.speed = 10.0;
    auto owned = std::make_unique<sim::SimLink>(settings);
    const sim::SimLink &link = *owned;
    BoardParameterSession board(std::move(owned));
    QSignalSpy connected(&board, &BoardParameterSession::connected);
    board.start();
    ASSERT_TRUE(connected.wait(5000));

    std::vector<std::string> outcomes;
    std::optional<std::vector<std::string>> failed;
    board.writeAll(
        {{&threshold(), 150.0}, {&threshold(), 500.0}},
        [&](const ParameterWrite &write, bool ok, const QString &reason) {
            outcomes.push_back(ParameterSchema::formatValue(*write.spec, write.value) + (ok ? " ok" : " refused"));
            EXPECT_EQ(ok, reason.isEmpty()) << reason.toStdString();
        },
        [&](const std::vector<std::string> &names) { failed = names; });
    ASSERT_TRUE(reloki::test::waitFor([&] { return failed.has_value(); }, 5000));
    ASSERT_EQ(outcomes.size(), 2u);
    EXPECT_EQ(outcomes[0], ParameterSchema::formatValue(threshold(), 150.0) + " ok");
    EXPECT_EQ(outcomes[1], ParameterSchema::formatValue(threshold(), 500.0) + " refused");
    EXPECT_EQ(*failed, std::vector<std::string>{"pdoa.threshold_deg"});
    EXPECT_EQ(link.board().parameters().live("pdoa.threshold_deg"), ParameterValue{150.0});

    std::optional<bool> saved;
    board.saveToFlash([&](bool ok, const QString &) { saved = ok; });
    ASSERT_TRUE(reloki::test::waitFor([&] { return saved.has_value(); }, 5000));
    EXPECT_TRUE(*saved);
    board.close();
}

TEST(BoardParameterSession, NothingToWriteIsDoneAtOnce)
{
    BoardParameterSession board(std::make_unique<reloki::test::FakeLink>());
    bool done = false;
    board.writeAll(
        {}, [](const ParameterWrite &, bool, const QString &) { FAIL() << "nothing was written"; },
        [&](const std::vector<std::string> &failed) {
            EXPECT_TRUE(failed.empty());
            done = true;
        });
    EXPECT_TRUE(done);
}

TEST(BoardParameterSession, SaysSoWhenNoBoardAnswersInTime)
{
    BoardParameterSession board(std::make_unique<reloki::test::FakeLink>(), 200);
    QSignalSpy connected(&board, &BoardParameterSession::connected);
    QSignalSpy noAnswer(&board, &BoardParameterSession::noAnswer);
    board.start();
    ASSERT_TRUE(noAnswer.wait(3000));
    EXPECT_EQ(connected.count(), 0);
    EXPECT_EQ(board.connectTimeoutMs(), 200);
    EXPECT_EQ(BoardParameterSession::kConnectTimeoutMs, 5000);
}
