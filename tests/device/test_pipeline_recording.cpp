// PipelineRecording: a pipeline of its own recorded to one session file
// from start to finish (`reloki record`, `reloki sweep`): the refusal of a
// file that is there, the boards' problems passed on, and an end that
// closes the file once, with what it wrote.
#include "FakeLink.h"
#include "PipelineRecording.h"
#include "VirtualBoard.h"

#include <QCoreApplication>
#include <QFile>
#include <QSignalSpy>
#include <QTemporaryDir>

#include <gtest/gtest.h>

using namespace reloki;
using reloki::test::FakeLink;
using reloki::test::VirtualBoard;

TEST(PipelineRecording, RecordsEveryFrameOfItsBoardsAndClosesTheFileOnce)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("session.db"));
    PipelineRecording recording;
    ASSERT_EQ(recording.start(path, {}).has_value(), false);
    VirtualBoard board(recording.pipeline(), sim::ScenarioConfig{}, sim::ScenarioConfig{}.defaultBoard());
    board.runFor(2.0);

    EXPECT_TRUE(recording.finish(QStringLiteral("duration")));
    EXPECT_GT(recording.stats().framesWritten, 0u);
    EXPECT_TRUE(recording.finish(QStringLiteral("user"))); // once: the first end holds
    EXPECT_TRUE(QFile::exists(path));
}

TEST(PipelineRecording, RefusesAFileThatIsThereAndSaysOverwriteWouldReplaceIt)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("session.db"));
    {
        QFile existing(path);
        ASSERT_TRUE(existing.open(QIODevice::WriteOnly));
    }
    PipelineRecording refused;
    const std::optional<RecordingRefusal> refusal = refused.start(path, {});
    ASSERT_TRUE(refusal.has_value());
    EXPECT_FALSE(refusal->problem.isEmpty());
    EXPECT_TRUE(refusal->overwriteWouldReplace);

    PipelineRecording replacing;
    RecorderOptions overwrite;
    overwrite.overwrite = true;
    EXPECT_FALSE(replacing.start(path, overwrite).has_value());
    EXPECT_TRUE(replacing.finish(QStringLiteral("user")));
}

TEST(PipelineRecording, PassesOnItsBoardsProblemsAndAFailedEndLeavesTheFileNotClosed)
{
    QTemporaryDir dir;
    PipelineRecording recording;
    ASSERT_FALSE(recording.start(dir.filePath(QStringLiteral("session.db")), {}).has_value());
    auto owned = std::make_unique<FakeLink>();
    FakeLink *link = owned.get();
    QSignalSpy problems(&recording, &PipelineRecording::boardProblem);
    recording.addBoard(std::move(owned));
    QCoreApplication::processEvents();
    link->unplug();
    EXPECT_GE(problems.count(), 1);
    EXPECT_FALSE(recording.finish(QString()));
}
