// ParameterService: one model per board, an id on every request, and each
// answer delivered to its requester alone while every observer sees what
// the board now holds.

#include "ParameterService.h"
#include "StationFixture.h"
#include "StationState.h"

#include <QSignalSpy>

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <vector>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr const char *kThreshold = "pdoa.threshold_deg";

/// A view that asks the model and keeps the answers it is given.
struct Requester : QObject {
    std::vector<ParameterReply> replies;
    std::vector<ParameterValues> observed;
    ParameterModel::ReplyHandler keep()
    {
        return [this](const ParameterReply &reply) { replies.push_back(reply); };
    }
};

TEST(ParameterService, OneModelPerBoardMadeOnFirstUse)
{
    ServicesStation station({3, 1});
    ParameterService &parameters = station.host.parameters();
    ParameterModel &first = parameters.board(0);
    EXPECT_EQ(&first, &parameters.board(0));
    EXPECT_NE(&first, &parameters.board(1));
    EXPECT_EQ(first.slot(), 0);
    EXPECT_EQ(parameters.board(1).slot(), 1);
    EXPECT_TRUE(first.values().empty());
}

TEST(ParameterService, RepliesReachOnlyTheirRequester)
{
    ServicesStation station;
    ASSERT_TRUE(station.waitConnected());
    ParameterModel &model = station.host.parameters().board(0);
    Requester editor;
    Requester wizard;
    int progressReports = 0;

    const ParameterRequestId read =
        model.readAll(&editor, editor.keep(), [&progressReports](int, int) { ++progressReports; });
    const ParameterRequestId write = model.write(kThreshold, ParameterValue{150.0}, &wizard, wizard.keep());
    EXPECT_NE(read, write);
    EXPECT_TRUE(model.isPending(read));
    EXPECT_TRUE(model.isPending(write));
    EXPECT_EQ(model.pending(), (std::vector<ParameterRequestId>{read, write}));

    ASSERT_TRUE(waitFor([&] { return !model.isPending(read) && !model.isPending(write); }, kBoardTimeoutMs));
    ASSERT_EQ(editor.replies.size(), 1u);
    ASSERT_EQ(wizard.replies.size(), 1u);
    EXPECT_EQ(editor.replies[0].id, read);
    EXPECT_EQ(editor.replies[0].request, ParameterRequest::ReadAll);
    EXPECT_TRUE(editor.replies[0].ok) << editor.replies[0].reason.toStdString();
    EXPECT_TRUE(editor.replies[0].values.count(kThreshold));
    EXPECT_GT(progressReports, 0);

    EXPECT_EQ(wizard.replies[0].id, write);
    EXPECT_EQ(wizard.replies[0].request, ParameterRequest::Write);
    EXPECT_EQ(wizard.replies[0].name, kThreshold);
    EXPECT_TRUE(wizard.replies[0].ok) << wizard.replies[0].reason.toStdString();
    ASSERT_TRUE(wizard.replies[0].boardValue);
    EXPECT_EQ(std::get<double>(*wizard.replies[0].boardValue), 150.0);
    // The model holds what the board reported last, whoever asked.
    EXPECT_EQ(std::get<double>(model.values().at(kThreshold)), 150.0);
}

TEST(ParameterService, EveryObserverSeesWhatAnotherWrote)
{
    ServicesStation station;
    ASSERT_TRUE(station.waitConnected());
    ParameterService &parameters = station.host.parameters();
    ParameterModel &model = parameters.board(0);
    Requester editor;
    Requester wizard;
    model.readAll(&editor, editor.keep());
    ASSERT_TRUE(waitFor([&] { return editor.replies.size() == 1; }, kBoardTimeoutMs));

    QSignalSpy boardChanges(&model, &ParameterModel::valuesChanged);
    QSignalSpy stationChanges(&parameters, &ParameterService::valuesChanged);
    model.write(kThreshold, ParameterValue{140.0}, &wizard, wizard.keep());
    ASSERT_TRUE(waitFor([&] { return wizard.replies.size() == 1; }, kBoardTimeoutMs));
    EXPECT_EQ(editor.replies.size(), 1u); // the editor's own read only
    ASSERT_EQ(boardChanges.count(), 1);
    const auto changed = boardChanges.at(0).at(0).value<ParameterValues>();
    ASSERT_EQ(changed.size(), 1u);
    EXPECT_EQ(std::get<double>(changed.at(kThreshold)), 140.0);
    ASSERT_EQ(stationChanges.count(), 1);
    EXPECT_EQ(stationChanges.at(0).at(0).toInt(), 0);

    // The same value again changes nothing an observer would see.
    model.write(kThreshold, ParameterValue{140.0}, &wizard, wizard.keep());
    ASSERT_TRUE(waitFor([&] { return wizard.replies.size() == 2; }, kBoardTimeoutMs));
    EXPECT_EQ(boardChanges.count(), 1);
}

TEST(ParameterService, AnswersNoOneOnceTheRequesterIsGone)
{
    ServicesStation station;
    ASSERT_TRUE(station.waitConnected());
    ParameterModel &model = station.host.parameters().board(0);
    bool answered = false;
    auto requester = std::make_unique<QObject>();
    const ParameterRequestId id =
        model.readAll(requester.get(), [&answered](const ParameterReply &) { answered = true; });
    requester.reset();
    ASSERT_TRUE(waitFor([&] { return !model.isPending(id); }, kBoardTimeoutMs));
    EXPECT_FALSE(answered);
    EXPECT_FALSE(model.values().empty());
}

TEST(ParameterService, ARefusalNamesTheBoardByItsIdOrItsPort)
{
    StationState state;
    BoardView board;
    board.slot = 2;
    board.link = QStringLiteral("/dev/ttyACM0");
    state.updateBoard(board);
    EXPECT_EQ(noBoardIn(state, 2), QStringLiteral("the board on /dev/ttyACM0 is not connected"));
    board.info = proto::BoardInfo{};
    board.info->boardId = 3;
    state.updateBoard(board);
    EXPECT_EQ(noBoardIn(state, 2), QStringLiteral("board 3 is not connected"));
    EXPECT_EQ(noBoardIn(state, 5), QStringLiteral("no such board is connected"));
}

TEST(ParameterService, ASlotWithoutABoardAnswersWithAFailure)
{
    ServicesStation station;
    ParameterModel &model = station.host.parameters().board(7);
    Requester view;
    const ParameterRequestId save = model.save(&view, view.keep());
    const ParameterRequestId reboot = model.reboot(&view, view.keep());
    ASSERT_TRUE(waitFor([&] { return view.replies.size() == 2; }, kBoardTimeoutMs));
    EXPECT_EQ(view.replies[0].id, save);
    EXPECT_FALSE(view.replies[0].ok);
    EXPECT_EQ(view.replies[0].reason, QStringLiteral("no such board is connected"));
    EXPECT_EQ(view.replies[0].command, QStringLiteral("param_save"));
    EXPECT_EQ(view.replies[1].id, reboot);
    EXPECT_EQ(view.replies[1].command, QStringLiteral("reboot"));
}

TEST(ParameterService, TheHostsReadParametersAnswersThroughTheModel)
{
    ServicesStation station;
    ASSERT_TRUE(station.waitConnected());
    QSignalSpy read(&station.host, &PipelineHost::parametersRead);
    station.host.readParameters(0);
    ASSERT_TRUE(waitFor([&] { return read.count() == 1; }, kBoardTimeoutMs));
    EXPECT_EQ(read.at(0).at(0).toInt(), 0);
    EXPECT_TRUE(read.at(0).at(1).toBool());
    EXPECT_FALSE(station.host.parameters().board(0).values().empty());
}

} // namespace
