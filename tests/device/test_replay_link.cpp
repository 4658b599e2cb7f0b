// ReplayClock and ReplayLink: recordings (tests/support/SessionFixture.h)
// played back through the real Pipeline (BoardSession, BoardEstimator) as
// live boards, and compared with the estimates the file holds.
#include "ParameterClient.h"
#include "Pipeline.h"
#include "ReplayLink.h"
#include "SessionFixture.h"
#include "SessionReaderCsv.h"
#include "StationState.h"
#include "WaitFor.h"

#include <QCoreApplication>
#include <QFile>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QSignalSpy>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <limits>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr int kTimeoutMs = 120'000;

struct Recording {
    QTemporaryDir dir;
    QString path;
    SessionFixtureCounts counts;
};

std::unique_ptr<Recording> record(SessionFixtureOptions options)
{
    auto recording = std::make_unique<Recording>();
    recording->path = recording->dir.filePath(QStringLiteral("session.db"));
    EXPECT_EQ(writeSessionFixture(recording->path, options, &recording->counts), "");
    return recording;
}

std::unique_ptr<Recording> record(double durationS)
{
    SessionFixtureOptions options;
    options.durationS = durationS;
    return record(options);
}

// The recorded station estimates as CSV lines, optionally from a host time on.
std::vector<std::string> recordedStationRows(const QString &path, qint64 fromUs = 0)
{
    std::vector<std::string> rows;
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    EXPECT_TRUE(reader) << reader.error();
    if (!reader)
        return rows;
    EXPECT_FALSE((*reader)->forEachEstimate(
        [&](const SessionEstimate &row) {
            if (row.hostUs >= fromUs)
                rows.push_back(formatEstimateCsv(row));
            return true;
        },
        "station"));
    return rows;
}

// A replay through the live pipeline: one link per recorded board.
struct Replay {
    explicit Replay(const QString &path)
    {
        Result<std::unique_ptr<ReplayClock>> opened = ReplayClock::open(path);
        EXPECT_TRUE(opened) << opened.error();
        if (!opened)
            return;
        clock = std::move(opened).value();
        for (const SessionBoard &board : clock->boards()) {
            std::unique_ptr<ReplayLink> link = clock->createLink(board.slot);
            links.push_back(link.get());
            pipeline.addBoard(std::move(link));
        }
        QObject::connect(&pipeline, &Pipeline::sampleAdded, [this](const NeighbourSample &sample) {
            samples.push_back(sample);
            const auto &info = pipeline.session(sample.slot).boardInfo();
            rows.push_back(formatEstimateCsv(stationEstimateOf(sample, info ? info->boardId : 0)));
        });
    }
    ~Replay() { pipeline.closeAll(); }

    bool linksOpen() const
    {
        return std::all_of(links.begin(), links.end(), [](const ReplayLink *link) { return link->isOpen(); });
    }
    bool runToEnd()
    {
        QSignalSpy finished(clock.get(), &ReplayClock::finished);
        clock->setAsFastAsPossible(true);
        clock->play();
        return waitFor([&] { return finished.count() > 0; }, kTimeoutMs);
    }

    std::unique_ptr<ReplayClock> clock;
    std::vector<ReplayLink *> links;
    StationState state;
    Pipeline pipeline{state};
    std::vector<NeighbourSample> samples;
    std::vector<std::string> rows;
};

std::string csvField(const std::string &line, int index)
{
    std::size_t start = 0;
    for (int i = 0; i < index; ++i)
        start = line.find(',', start) + 1;
    return line.substr(start, line.find(',', start) - start);
}

// Equal line lists, reporting the first line that differs.
void expectSameRows(const std::vector<std::string> &replayed, const std::vector<std::string> &recorded)
{
    ASSERT_EQ(replayed.size(), recorded.size());
    for (std::size_t i = 0; i < recorded.size(); ++i) {
        ASSERT_EQ(replayed[i], recorded[i]) << "row " << i;
    }
}

} // namespace

TEST(ReplayLink, TheReplayedStationEstimatesEqualTheRecordedOnesToTheLastDigit)
{
    SessionFixtureOptions options;
    options.durationS = 20.0;
    options.thresholdChangeS = 8.0; // the station follows the board's new threshold
    options.thresholdDeg = 110.0;
    const auto recording = record(options);
    const std::vector<std::string> recorded = recordedStationRows(recording->path);
    ASSERT_GT(recorded.size(), 500u);

    Replay replay(recording->path);
    ASSERT_TRUE(replay.clock);
    ASSERT_EQ(replay.links.size(), 3u);
    ASSERT_TRUE(replay.runToEnd());
    expectSameRows(replay.rows, recorded);
    EXPECT_EQ(static_cast<qint64>(replay.clock->framesDelivered()), recording->counts.frames);
    EXPECT_EQ(replay.clock->positionUs(), replay.clock->endUs());
    EXPECT_TRUE(replay.clock->atEnd());
    EXPECT_FALSE(replay.clock->isPlaying());

    // The threshold change shows: masks differ before and after it.
    const auto masked = [](const std::vector<std::string> &rows, std::size_t from, std::size_t to) {
        std::size_t count = 0;
        for (std::size_t i = from; i < to; ++i)
            count += csvField(rows[i], 10) != "111111";
        return count;
    };
    EXPECT_GT(masked(recorded, recorded.size() / 2, recorded.size()), masked(recorded, 0, recorded.size() / 3));

    // Each board went through its handshake on the recorded board_info, and
    // its session decoded exactly the recorded frames: nothing added, no
    // gap or reboot seen.
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(recording->path);
    ASSERT_TRUE(reader);
    for (int slot = 0; slot < 3; ++slot) {
        BoardSession &session = replay.pipeline.session(slot);
        EXPECT_EQ(session.state(), BoardState::Connected) << slot;
        ASSERT_TRUE(session.boardInfo()) << slot;
        EXPECT_EQ(session.boardInfo()->boardId, slot + 1);
        std::size_t frames = 0;
        FramePosition after = FramePosition::before(0);
        while (true) {
            auto chunk = (*reader)->readFrames(after, 1000, slot);
            ASSERT_TRUE(chunk);
            if (chunk->empty())
                break;
            frames += chunk->size();
            after = chunk->back().position();
        }
        EXPECT_EQ(session.counters().frames, frames) << slot;
        EXPECT_EQ(session.counters().seqGaps, 0u) << slot;
        EXPECT_EQ(session.counters().reboots, 0u) << slot;
    }
}

TEST(ReplayLink, SeveralBoardsReplayTogetherInHostTimeOrder)
{
    const auto recording = record(10.0);
    Replay replay(recording->path);
    ASSERT_TRUE(replay.clock);
    std::vector<std::pair<qint64, int>> deliveries;
    for (ReplayLink *link : replay.links)
        QObject::connect(link, &Link::bytesReceived, [&deliveries, link](const QByteArray &, qint64 hostUs) {
            deliveries.emplace_back(hostUs, link->slot());
        });
    ASSERT_TRUE(replay.runToEnd());

    ASSERT_GT(deliveries.size(), 300u);
    std::set<int> seenSlots;
    int switches = 0;
    for (std::size_t i = 0; i < deliveries.size(); ++i) {
        seenSlots.insert(deliveries[i].second);
        if (i > 0) {
            ASSERT_LE(deliveries[i - 1].first, deliveries[i].first) << "delivery " << i;
            switches += deliveries[i - 1].second != deliveries[i].second;
        }
    }
    EXPECT_EQ(seenSlots, (std::set<int>{0, 1, 2}));
    EXPECT_GT(switches, 200) << "the boards alternate as their frames came";
    // The samples follow the same order.
    for (std::size_t i = 1; i < replay.samples.size(); ++i) {
        ASSERT_LE(replay.samples[i - 1].hostTimeUs, replay.samples[i].hostTimeUs);
    }
}

TEST(ReplayLink, ASeekLandsOnTheFirstFrameAtTheTimeAndRestoresTheBoardsSettingsThere)
{
    SessionFixtureOptions options;
    options.durationS = 16.0;
    options.thresholdChangeS = 6.0;
    options.thresholdDeg = 100.0;
    const auto recording = record(options);
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(recording->path);
    ASSERT_TRUE(reader);

    Replay replay(recording->path);
    ASSERT_TRUE(replay.clock);
    const qint64 start = replay.clock->startUs();
    ASSERT_TRUE(waitFor([&] { return replay.linksOpen(); }, kTimeoutMs));

    // Into the middle of a fresh replay, past the threshold change: the
    // estimators get the board info and the changed threshold first.
    QSignalSpy positions(replay.clock.get(), &ReplayClock::positionChanged);
    const qint64 forward = start + 9'123'457;
    replay.clock->seek(forward);
    ASSERT_GE(positions.count(), 1);
    EXPECT_EQ(positions.last().at(0).toLongLong(), forward);
    EXPECT_EQ(replay.clock->positionUs(), forward);
    ASSERT_TRUE(replay.runToEnd());
    const std::vector<std::string> fromForward = recordedStationRows(recording->path, forward);
    expectSameRows(replay.rows, fromForward);

    // The first RPP replayed is the first one recorded at or after the time.
    FramePosition after = FramePosition::before(forward);
    qint64 firstRppUs = -1;
    while (firstRppUs < 0) {
        auto chunk = (*reader)->readFrames(after, 100);
        ASSERT_TRUE(chunk && !chunk->empty());
        for (const SessionFrame &frame : *chunk)
            if (firstRppUs < 0 && frame.type == static_cast<std::uint8_t>(proto::MessageType::RppReport))
                firstRppUs = frame.hostUs;
        after = chunk->back().position();
    }
    ASSERT_FALSE(replay.samples.empty());
    EXPECT_EQ(replay.samples.front().hostTimeUs, firstRppUs);

    // Back to before the change: the old threshold is restored, and the
    // jump back is a new stream, not a reboot.
    replay.samples.clear();
    replay.rows.clear();
    const qint64 backward = start + 2'000'000;
    replay.clock->seek(backward);
    ASSERT_TRUE(replay.runToEnd());
    expectSameRows(replay.rows, recordedStationRows(recording->path, backward));
    for (int slot = 0; slot < 3; ++slot) {
        EXPECT_EQ(replay.pipeline.session(slot).counters().reboots, 0u);
        EXPECT_EQ(replay.pipeline.session(slot).counters().seqGaps, 0u);
        EXPECT_EQ(replay.pipeline.session(slot).state(), BoardState::Connected);
    }

    // Seeks are clamped to the recording.
    replay.clock->seek(start - 5'000'000);
    EXPECT_EQ(replay.clock->positionUs(), start);
    replay.clock->seek(replay.clock->endUs() + 5'000'000);
    EXPECT_EQ(replay.clock->positionUs(), replay.clock->endUs());
}

// A recording started after the boards' handshake holds their board_info
// only in its rows: each board still handshakes as itself, at the start
// and after a seek, and the station estimates what was recorded.
TEST(ReplayLink, ABoardInfoOnlyInItsRowAnswersTheHandshake)
{
    SessionFixtureOptions options;
    options.durationS = 6.0;
    options.boardInfoFrames = false;
    const auto recording = record(options);
    ASSERT_EQ(recording->counts.framesByType.count("board_info"), 0u);
    Replay replay(recording->path);
    ASSERT_TRUE(replay.clock);
    ASSERT_EQ(replay.links.size(), 3u);
    const auto everyBoardIsItself = [&] {
        for (int slot = 0; slot < 3; ++slot) {
            const BoardSession &session = replay.pipeline.session(slot);
            if (session.state() != BoardState::Connected || !session.boardInfo() ||
                session.boardInfo()->boardId != slot + 1 || session.boardInfo()->usbSerial.empty())
                return false;
        }
        return true;
    };
    replay.clock->stepRpp();
    ASSERT_TRUE(waitFor(everyBoardIsItself, kTimeoutMs));
    replay.clock->seek(replay.clock->startUs() + 3'000'000);
    replay.rows.clear();
    ASSERT_TRUE(replay.runToEnd());
    EXPECT_TRUE(everyBoardIsItself());
    expectSameRows(replay.rows, recordedStationRows(recording->path, replay.clock->startUs() + 3'000'000));
}

// Markers are passed as the replay plays through them: a seek passes none
// on its way, and a loop plays to the end first.
TEST(ReplayLink, ASeekAndALoopSaySoBeforeTheirPosition)
{
    const auto recording = record(2.0);
    Replay replay(recording->path);
    ASSERT_TRUE(replay.clock);
    std::vector<std::pair<char, qint64>> events;
    QObject::connect(replay.clock.get(), &ReplayClock::sought, [&](qint64 us) { events.emplace_back('s', us); });
    QObject::connect(replay.clock.get(), &ReplayClock::positionChanged,
                     [&](qint64 us) { events.emplace_back('p', us); });
    const qint64 target = replay.clock->startUs() + 1'000'000;
    replay.clock->seek(target);
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[0], std::pair('s', target));
    EXPECT_EQ(events[1], std::pair('p', target));

    events.clear();
    replay.clock->setLoop(true);
    replay.clock->setAsFastAsPossible(true);
    replay.clock->play();
    ASSERT_TRUE(
        waitFor([&] { return std::count(events.begin(), events.end(), std::pair('s', replay.clock->startUs())) > 0; },
                kTimeoutMs));
    replay.clock->pause();
    const auto loop = std::find(events.begin(), events.end(), std::pair('s', replay.clock->startUs()));
    ASSERT_NE(loop, events.begin());
    EXPECT_EQ(*std::prev(loop), std::pair('p', replay.clock->endUs()));
}

TEST(ReplayLink, AStepDeliversOneRppReportAtATime)
{
    const auto recording = record(4.0);
    const std::vector<std::string> recorded = recordedStationRows(recording->path);
    Replay replay(recording->path);
    ASSERT_TRUE(replay.clock);
    QSignalSpy positions(replay.clock.get(), &ReplayClock::positionChanged);

    replay.clock->stepRpp(); // waits for the links to open
    ASSERT_TRUE(waitFor([&] { return !replay.samples.empty(); }, kTimeoutMs));
    EXPECT_EQ(replay.samples.size(), 1u);
    EXPECT_EQ(replay.clock->positionUs(), replay.samples.back().hostTimeUs);
    for (int step = 2; step <= 5; ++step) {
        replay.clock->stepRpp();
        ASSERT_EQ(replay.samples.size(), static_cast<std::size_t>(step));
        EXPECT_EQ(replay.clock->positionUs(), replay.samples.back().hostTimeUs);
        EXPECT_EQ(positions.last().at(0).toLongLong(), replay.samples.back().hostTimeUs);
    }
    EXPECT_FALSE(replay.clock->isPlaying());
    // Playing on from the steps loses nothing and repeats nothing.
    ASSERT_TRUE(replay.runToEnd());
    expectSameRows(replay.rows, recorded);
}

TEST(ReplayLink, PlaysInRealTimeTimesTheSpeedAndPausesWhereItStands)
{
    const auto recording = record(3.0);
    const std::vector<std::string> recorded = recordedStationRows(recording->path);
    Replay replay(recording->path);
    ASSERT_TRUE(replay.clock);

    replay.clock->setSpeed(100.0);
    EXPECT_EQ(replay.clock->speed(), ReplayClock::kMaxSpeed);
    replay.clock->setSpeed(0.001);
    EXPECT_EQ(replay.clock->speed(), ReplayClock::kMinSpeed);
    replay.clock->setSpeed(10.0);
    EXPECT_FALSE(replay.clock->asFastAsPossible());

    QSignalSpy positions(replay.clock.get(), &ReplayClock::positionChanged);
    QSignalSpy playing(replay.clock.get(), &ReplayClock::playingChanged);
    QSignalSpy finished(replay.clock.get(), &ReplayClock::finished);
    replay.clock->play();
    EXPECT_TRUE(replay.clock->isPlaying());
    ASSERT_TRUE(waitFor([&] { return replay.samples.size() >= 20; }, kTimeoutMs));
    replay.clock->pause();
    const std::size_t atPause = replay.samples.size();
    const qint64 pausedAt = replay.clock->positionUs();
    EXPECT_LT(pausedAt, replay.clock->endUs());
    ASSERT_FALSE(replay.samples.empty());
    EXPECT_GE(pausedAt, replay.samples.back().hostTimeUs);
    QCoreApplication::processEvents();
    EXPECT_EQ(replay.samples.size(), atPause);
    EXPECT_EQ(replay.clock->positionUs(), pausedAt);

    replay.clock->play();
    ASSERT_TRUE(waitFor([&] { return finished.count() > 0; }, kTimeoutMs));
    expectSameRows(replay.rows, recorded);
    for (qsizetype i = 1; i < positions.count(); ++i) {
        EXPECT_LE(positions.at(i - 1).at(0).toLongLong(), positions.at(i).at(0).toLongLong());
    }
    EXPECT_EQ(positions.last().at(0).toLongLong(), replay.clock->endUs());
    ASSERT_GE(playing.count(), 4);
    EXPECT_FALSE(playing.last().at(0).toBool());
}

TEST(ReplayLink, LoopsBackToTheStartUntilToldToStop)
{
    const auto recording = record(2.0);
    const std::vector<std::string> recorded = recordedStationRows(recording->path);
    Replay replay(recording->path);
    ASSERT_TRUE(replay.clock);
    QSignalSpy finished(replay.clock.get(), &ReplayClock::finished);
    replay.clock->setLoop(true);
    replay.clock->setAsFastAsPossible(true);
    replay.clock->play();
    ASSERT_TRUE(waitFor([&] { return replay.rows.size() > 2 * recorded.size(); }, kTimeoutMs));
    EXPECT_EQ(finished.count(), 0);
    replay.clock->setLoop(false);
    ASSERT_TRUE(waitFor([&] { return finished.count() > 0; }, kTimeoutMs));
    // The second pass gives the same estimates as the first.
    ASSERT_GE(replay.rows.size(), 2 * recorded.size());
    const std::vector<std::string> second(replay.rows.begin() + static_cast<std::ptrdiff_t>(recorded.size()),
                                          replay.rows.begin() + static_cast<std::ptrdiff_t>(2 * recorded.size()));
    expectSameRows(second, recorded);
    // Play at the end starts again from the beginning.
    replay.rows.clear();
    ASSERT_TRUE(replay.runToEnd());
    expectSameRows(replay.rows, recorded);
}

TEST(ReplayLink, AsFastAsPossibleGoesInChunksAndLetsOtherEventsThrough)
{
    const auto recording = record(60.0);
    Replay replay(recording->path);
    ASSERT_TRUE(replay.clock);
    int otherEvents = 0;
    QTimer other;
    other.setInterval(0);
    QObject::connect(&other, &QTimer::timeout, [&] { ++otherEvents; });
    other.start();
    ASSERT_TRUE(replay.runToEnd());
    other.stop();
    const int turns = static_cast<int>(recording->counts.frames / ReplayClock::kFramesPerTurn);
    EXPECT_GE(turns, 8);
    EXPECT_GE(otherEvents, turns / 2) << "the event loop ran between chunks";
}

TEST(ReplayLink, AnswersParameterReadsFromTheRecordingAndRefusesWrites)
{
    SessionFixtureOptions options;
    options.durationS = 4.0;
    options.thresholdChangeS = 2.0;
    options.thresholdDeg = 140.0;
    const auto recording = record(options);
    Replay replay(recording->path);
    ASSERT_TRUE(replay.clock);
    ASSERT_TRUE(replay.runToEnd());

    ParameterClient client(replay.pipeline.session(2));
    QSignalSpy set(&client, &ParameterClient::setFinished);
    client.set("pdoa.threshold_deg", 150.0);
    ASSERT_TRUE(waitFor([&] { return set.count() > 0; }, kTimeoutMs));
    EXPECT_FALSE(set.last().at(1).toBool());
    EXPECT_TRUE(set.last().at(2).toString().contains(QStringLiteral("cannot be changed")))
        << set.last().at(2).toString().toStdString();

    QSignalSpy read(&client, &ParameterClient::readAllFinished);
    client.readAll();
    ASSERT_TRUE(waitFor([&] { return read.count() > 0; }, kTimeoutMs));
    EXPECT_TRUE(read.last().at(0).toBool()) << read.last().at(1).toString().toStdString();
    EXPECT_EQ(client.values().size(), ParameterSchema::board().size());
    ASSERT_TRUE(client.values().count("pdoa.threshold_deg"));
    EXPECT_EQ(std::get<double>(client.values().at("pdoa.threshold_deg")), 140.0) << "the value as of the end";

    QSignalSpy command(&client, &ParameterClient::commandFinished);
    client.reboot();
    ASSERT_TRUE(waitFor([&] { return command.count() > 0; }, kTimeoutMs));
    EXPECT_FALSE(command.last().at(1).toBool());
    EXPECT_EQ(replay.pipeline.session(2).counters().reboots, 0u);
}

TEST(ReplayLink, ADamagedFileEndsTheReplayWithAnErrorAndNeverACrash)
{
    QTemporaryDir dir;
    const QString good = dir.filePath(QStringLiteral("good.db"));
    SessionFixtureOptions options;
    options.durationS = 10.0;
    ASSERT_EQ(writeSessionFixture(good, options), "");
    const QByteArray bytes = fileBytes(good);
    // Noise on the pages a replay reads (the frames and their time index),
    // at six places spread over them.
    const std::vector<qsizetype> pages =
        pageOffsetsOf(good, {QStringLiteral("frames"), QStringLiteral("frames_by_time")});
    ASSERT_GE(pages.size(), 12u);
    int errors = 0;
    for (int variant = 0; variant < 6; ++variant) {
        const qsizetype at = pages[pages.size() * static_cast<std::size_t>(variant + 1) / 7];
        const QString path = dir.filePath(QStringLiteral("damaged-%1.db").arg(variant));
        ASSERT_TRUE(writeBytes(path, withNoise(bytes, at, 4096, 7u + static_cast<std::uint32_t>(variant))));
        Result<std::unique_ptr<ReplayClock>> opened = ReplayClock::open(path);
        if (!opened) {
            EXPECT_EQ(opened.error().rfind(path.toStdString(), 0), 0u) << opened.error();
            ++errors;
            continue;
        }
        Replay replay(path);
        ASSERT_TRUE(replay.clock);
        QSignalSpy failed(replay.clock.get(), &ReplayClock::errorOccurred);
        QSignalSpy finished(replay.clock.get(), &ReplayClock::finished);
        replay.clock->setAsFastAsPossible(true);
        replay.clock->play();
        ASSERT_TRUE(waitFor([&] { return failed.count() + finished.count() > 0; }, kTimeoutMs));
        if (failed.count() > 0) {
            ++errors;
            EXPECT_TRUE(failed.last().at(0).toString().startsWith(path))
                << failed.last().at(0).toString().toStdString();
            EXPECT_FALSE(replay.clock->isPlaying());
        }
    }
    EXPECT_GE(errors, 3);
}

TEST(ReplayLink, AFileWhoseTimeIndexIsDamagedEndsWithAnErrorNotAnEndlessReplay)
{
    // A file fuzz_session_reader found: its frames' host times no longer
    // match their index, so reading on from the last frame read handed back
    // earlier frames again, forever (found by fuzz_replay_pacing).
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("damaged-index.db"));
    ASSERT_TRUE(QFile::copy(
        QStringLiteral(RELOKI_DOCS_DIR "/../tests/fuzz/corpus/session_reader/regression_host_time_overflow.db"), path));
    Replay replay(path);
    ASSERT_TRUE(replay.clock);
    QSignalSpy failed(replay.clock.get(), &ReplayClock::errorOccurred);
    QSignalSpy finished(replay.clock.get(), &ReplayClock::finished);
    replay.clock->setAsFastAsPossible(true);
    replay.clock->play();
    ASSERT_TRUE(waitFor([&] { return failed.count() + finished.count() > 0 || replay.clock->framesDelivered() > 600; },
                        kTimeoutMs));
    ASSERT_EQ(failed.count(), 1) << "delivered " << replay.clock->framesDelivered() << " frames of 60";
    const QString message = failed.at(0).at(0).toString();
    EXPECT_TRUE(message.startsWith(path)) << message.toStdString();
    EXPECT_TRUE(message.contains(QStringLiteral("out of host-time order"))) << message.toStdString();
    EXPECT_LE(replay.clock->framesDelivered(), 60u);
    EXPECT_FALSE(replay.clock->isPlaying());
}

TEST(ReplayLink, AFileWhoseLastFrameTimeComesBeforeItsFirstIsRefused)
{
    // Found by fuzz_replay_pacing: a damaged time index answered no last
    // time (so 0), before the first; the clock's range was reversed and a
    // seek clamped to it (std::clamp with lo > hi).
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("reversed.db"));
    ASSERT_TRUE(QFile::copy(
        QStringLiteral(RELOKI_DOCS_DIR "/../tests/fuzz/corpus/session_reader/regression_time_range_reversed.db"),
        path));
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    ASSERT_TRUE(reader) << reader.error();
    const auto range = (*reader)->frameTimeRange();
    ASSERT_FALSE(range);
    EXPECT_EQ(range.error().rfind(path.toStdString(), 0), 0u) << range.error();
    EXPECT_NE(range.error().find("the frames' host times are damaged"), std::string::npos) << range.error();
    const Result<std::unique_ptr<ReplayClock>> clock = ReplayClock::open(path);
    ASSERT_FALSE(clock);
    EXPECT_EQ(clock.error(), range.error());
}

// A slot the boards table does not list would still become a board session
// of its own: 20,000 of them cost hundreds of megabytes. The recording's
// bound on boards holds for them too.
TEST(ReplayLink, AFrameOfASlotBeyondTheBoardBoundIsRefused)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("many-slots.db"));
    SessionFixtureOptions options;
    options.durationS = 2.0;
    ASSERT_EQ(writeSessionFixture(path, options), "");
    ASSERT_EQ(execOnFile(path, {QStringLiteral("UPDATE frames SET slot = 20000 WHERE id = (SELECT MIN(id) FROM frames "
                                               "WHERE type = 1)")}),
              "");
    const Result<std::unique_ptr<ReplayClock>> clock = ReplayClock::open(path);
    ASSERT_FALSE(clock);
    EXPECT_NE(clock.error().find("is of slot 20000; a recording holds at most 64 boards"), std::string::npos)
        << clock.error();
}

TEST(ReplayLink, HostTimesAtTheEndsOfTheirRangeNeitherOverflowTheDurationNorThePacing)
{
    SessionFixtureOptions options;
    options.durationS = 1.0;
    const auto recording = record(options);
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("ends"));
        db.setDatabaseName(recording->path);
        ASSERT_TRUE(db.open());
        QSqlQuery query(db);
        ASSERT_TRUE(query.exec(QStringLiteral(
            "UPDATE frames SET host_us = -9221574811752483624 WHERE id = (SELECT MIN(id) FROM frames)")));
        ASSERT_TRUE(query.exec(
            QStringLiteral("UPDATE frames SET host_us = 9223372036854775807 WHERE id = (SELECT MAX(id) FROM frames)")));
    }
    QSqlDatabase::removeDatabase(QStringLiteral("ends"));
    Replay replay(recording->path);
    ASSERT_TRUE(replay.clock);
    EXPECT_EQ(replay.clock->durationUs(), std::numeric_limits<qint64>::max());
    // Paced from just before the last frame: the clock's target passes the
    // end of the range within the first tick.
    QSignalSpy finished(replay.clock.get(), &ReplayClock::finished);
    ASSERT_TRUE(waitFor([&] { return replay.linksOpen(); }, kTimeoutMs));
    replay.clock->seek(replay.clock->endUs() - 1);
    replay.clock->setSpeed(ReplayClock::kMaxSpeed);
    replay.clock->play();
    ASSERT_TRUE(waitFor([&] { return finished.count() > 0; }, kTimeoutMs));
    EXPECT_EQ(replay.clock->positionUs(), replay.clock->endUs());
}

TEST(ReplayLink, ParameterOverridesReestimateAndTheBoardsOwnValuesChangeNothing)
{
    SessionFixtureOptions options;
    options.durationS = 6.0;
    const auto recording = record(options);
    const std::vector<std::string> recorded = recordedStationRows(recording->path);

    // The values the boards run with (the schema's defaults in the simulator)
    // change nothing, to the last digit: the boards' reported arrays stay.
    const auto replayWith = [&](const ParameterValues &overrides) {
        Replay replay(recording->path);
        EXPECT_TRUE(replay.clock);
        for (int slot = 0; slot < replay.pipeline.boardCount(); ++slot)
            EXPECT_TRUE(replay.pipeline.setParameterOverrides(slot, overrides))
                << replay.pipeline.estimator(slot).lastError();
        EXPECT_TRUE(replay.runToEnd());
        return replay.rows;
    };
    ParameterValues same{
        {"pdoa.threshold_deg", 165.0}, {"array.kind", std::int32_t{0}}, {"array.spacing_factor", 0.95}};
    expectSameRows(replayWith(same), recorded);

    // Another threshold changes masks only; another spacing moves bearings.
    const std::vector<std::string> lower = replayWith({{"pdoa.threshold_deg", 100.0}});
    const std::vector<std::string> wider = replayWith({{"array.spacing_factor", 0.6}});
    ASSERT_EQ(lower.size(), recorded.size());
    ASSERT_EQ(wider.size(), recorded.size());
    std::size_t masksChanged = 0;
    std::size_t bearingsMoved = 0;
    for (std::size_t i = 0; i < recorded.size(); ++i) {
        EXPECT_EQ(csvField(lower[i], 4), csvField(recorded[i], 4)) << "the same range";
        masksChanged += csvField(lower[i], 10) != csvField(recorded[i], 10);
        bearingsMoved += csvField(wider[i], 8) != csvField(recorded[i], 8);
    }
    EXPECT_GT(masksChanged, recorded.size() / 10);
    EXPECT_GT(bearingsMoved, recorded.size() / 2);

    // A geometry the estimator cannot use is refused and changes nothing.
    Replay replay(recording->path);
    ASSERT_TRUE(replay.clock);
    ParameterValues flat{{"array.kind", std::int32_t{2}}};
    for (const char *name : {"array.a1_z_mm", "array.a2_z_mm", "array.a3_z_mm", "array.a4_z_mm"})
        flat[name] = 0.0;
    EXPECT_FALSE(replay.pipeline.setParameterOverrides(0, flat));
    EXPECT_FALSE(replay.pipeline.estimator(0).lastError().empty());
    ASSERT_TRUE(replay.runToEnd());
    expectSameRows(replay.rows, recorded);
}
