// Recorder: a session to one SQLite file on its own thread, fed by the
// pipeline's recording tap. Files are real, in a temporary folder, and are
// checked with a plain QSQLITE connection as any reader would open them.
#include "Angles.h"
#include "ConfigFile.h"
#include "FakeLink.h"
#include "VirtualBoard.h"
#include "FrameDecoder.h"
#include "HostClock.h"
#include "Pipeline.h"
#include "RecordedFile.h"
#include "Recorder.h"
#include "SessionFileName.h"
#include "SessionReader.h"
#include "SessionSchema.h"
#include "SimLink.h"
#include "SimulatedBoard.h"
#include "StationState.h"
#include "WaitFor.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSignalSpy>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <sys/stat.h>

using namespace reloki;
using reloki::test::bytesOf;
using reloki::test::FakeLink;
using reloki::test::RecordedFile;
using reloki::test::VirtualBoard;
using reloki::test::waitFor;

namespace {

std::vector<proto::DecodedFrame> decodeAll(const QByteArray &bytes)
{
    proto::FrameDecoder decoder;
    std::vector<proto::DecodedFrame> frames;
    decoder.feed(
        std::span(reinterpret_cast<const std::uint8_t *>(bytes.constData()), static_cast<std::size_t>(bytes.size())),
        [&](proto::DecodedFrame &&frame) { frames.push_back(std::move(frame)); });
    return frames;
}

struct RecordingFixture {
    RecordingFixture() { EXPECT_TRUE(folder.isValid()); }
    QString file(const QString &name = QStringLiteral("session.db")) const { return folder.filePath(name); }
    /// Starts recording `path` in 20 ms batches, fed by `board` for 2 s,
    /// and waits for the first batch; false when either failed.
    bool recordUntilTheFirstBatch(VirtualBoard &board, const QString &path, RecorderOptions options = {})
    {
        options.batchIntervalMs = 20;
        if (const std::optional<QString> problem = recorder.start(path, options)) {
            ADD_FAILURE() << problem->toStdString();
            return false;
        }
        pipeline.setRecorder(&recorder);
        board.runFor(2.0);
        return waitFor([&] { return recorder.stats().framesWritten > 0; }, 5'000);
    }

    QTemporaryDir folder;
    StationState state;
    Pipeline pipeline{state};
    Recorder recorder;
};

} // namespace

TEST(Recorder, KeepsEveryByteAndDecodedRowOfASimulatedBoard)
{
    RecordingFixture f;
    ASSERT_EQ(f.recorder.start(f.file()), std::nullopt);
    f.pipeline.setRecorder(&f.recorder);
    QSignalSpy samples(&f.pipeline, &Pipeline::sampleAdded);
    sim::ScenarioConfig scenario; // the paper's: board 3 is the static receiver
    VirtualBoard board(f.pipeline, scenario, scenario.defaultBoard());
    board.runFor(20.0);
    f.recorder.addMarker(QStringLiteral("start of the second lap"));
    ASSERT_TRUE(f.recorder.stop(QStringLiteral("duration")));
    ASSERT_GT(samples.count(), 50);

    RecordedFile file(f.file());
    ASSERT_TRUE(file.opened());
    EXPECT_EQ(file.integrity(), QStringLiteral("ok"));
    EXPECT_EQ(file.meta(session::kMetaSchemaVersion), QString::number(session::kSchemaVersion));
    EXPECT_FALSE(file.meta(session::kMetaApplication).isEmpty());
    EXPECT_FALSE(file.meta(session::kMetaCreatedUtc).isEmpty());
    EXPECT_FALSE(file.meta(session::kMetaClosedUtc).isEmpty());
    EXPECT_EQ(file.meta(session::kMetaStopReason), QStringLiteral("duration"));

    // The frames, in order, are the board's stream byte for byte, and each
    // decodes to its row's type, sequence number and device time.
    QByteArray recorded;
    qint64 rppFrames = 0;
    for (QSqlQuery q =
             file.query(QStringLiteral("SELECT bytes, type, seq, device_us, slot, host_us FROM frames ORDER BY id"));
         q.next();) {
        const QByteArray bytes = q.value(0).toByteArray();
        const std::vector<proto::DecodedFrame> decoded = decodeAll(bytes);
        ASSERT_EQ(decoded.size(), 1u);
        EXPECT_EQ(decoded[0].type, q.value(1).toInt());
        EXPECT_EQ(decoded[0].seq, q.value(2).toInt());
        EXPECT_EQ(static_cast<qint64>(decoded[0].deviceTimeUs), q.value(3).toLongLong());
        EXPECT_EQ(q.value(4).toInt(), board.slot());
        EXPECT_GE(q.value(5).toLongLong(), VirtualBoard::kHostStartUs);
        rppFrames += decoded[0].type == static_cast<int>(proto::MessageType::RppReport);
        recorded.append(bytes);
    }
    EXPECT_EQ(recorded, board.stream());
    EXPECT_EQ(rppFrames, samples.count());

    // Four measurement rows and two estimates (board, station) per RPP.
    EXPECT_EQ(file.count(QStringLiteral("measurements")), 4 * rppFrames);
    EXPECT_EQ(file.count(QStringLiteral("rpp_measurements")), rppFrames);
    EXPECT_EQ(file.count(QStringLiteral("estimates WHERE source = 'board'")), rppFrames);
    EXPECT_EQ(file.count(QStringLiteral("estimates WHERE source = 'station'")), rppFrames);
    EXPECT_EQ(file.count(QStringLiteral(
                  "estimates e LEFT JOIN frames f ON f.id = e.frame_id WHERE f.type != 2 OR f.id IS NULL")),
              0);

    // The station's rows are the pipeline's samples.
    std::vector<NeighbourSample> live;
    for (const QList<QVariant> &args : samples)
        live.push_back(args.at(0).value<NeighbourSample>());
    std::size_t index = 0;
    int withBearing = 0;
    for (QSqlQuery q =
             file.query(QStringLiteral("SELECT board_id, neighbour_id, range_m, az_deg, el_deg, x_m, mask, status, "
                                       "host_us FROM estimates WHERE source = 'station' ORDER BY frame_id"));
         q.next(); ++index) {
        ASSERT_LT(index, live.size());
        const NeighbourSample &s = live[index];
        EXPECT_EQ(q.value(0).toInt(), scenario.defaultBoard());
        EXPECT_EQ(q.value(1).toInt(), s.neighbourId);
        EXPECT_EQ(q.value(6).toInt(), s.station.mask);
        EXPECT_EQ(q.value(7).toString().toStdString(), bearingStatusName(s.station.status));
        EXPECT_EQ(q.value(8).toLongLong(), s.hostTimeUs);
        if (s.twrOk) {
            EXPECT_NEAR(q.value(2).toDouble(), s.rangeM, 1e-6);
        }
        EXPECT_EQ(q.value(3).isNull(), !s.station.hasBearing());
        EXPECT_EQ(q.value(5).isNull(), !s.hasBearing());
        if (s.hasBearing()) {
            ++withBearing;
            EXPECT_NEAR(q.value(3).toDouble(), radToDeg(s.station.azEl.azimuth), 1e-9);
            EXPECT_NEAR(q.value(4).toDouble(), radToDeg(s.station.azEl.elevation), 1e-9);
            EXPECT_NEAR(q.value(5).toDouble(), s.position.x(), 1e-9);
        }
    }
    EXPECT_EQ(index, live.size());
    EXPECT_GT(withBearing, 0);
    EXPECT_GT(file.count(QStringLiteral("estimates WHERE source = 'board' AND az_deg IS NOT NULL")), 0);
    EXPECT_EQ(file.count(QStringLiteral("estimates WHERE source = 'board' AND status = 'ok' AND az_deg IS NULL")), 0);

    // Measurements carry the raw I/Q and the phase the station used.
    for (QSqlQuery q = file.query(QStringLiteral("SELECT i, q, sfd_angle_rad, phase_rad FROM measurements LIMIT 40"));
         q.next();) {
        if (q.value(0).toInt() == 0 && q.value(1).toInt() == 0)
            continue;
        const double expected = phaseOfArrival(q.value(0).toDouble(), q.value(1).toDouble(), q.value(2).toDouble());
        EXPECT_NEAR(q.value(3).toDouble(), expected, 1e-6);
    }

    // The board as connected, its info once (the handshake repeats it
    // unchanged), and a parameter snapshot the config file reader accepts.
    EXPECT_EQ(file.count(QStringLiteral("boards")), 1);
    EXPECT_EQ(file.value(QStringLiteral("SELECT board_id FROM boards")).toInt(), scenario.defaultBoard());
    EXPECT_EQ(file.value(QStringLiteral("SELECT link FROM boards")).toString(), QStringLiteral("fake"));
    ASSERT_EQ(file.count(QStringLiteral("board_info")), 1);
    const QJsonObject info =
        QJsonDocument::fromJson(file.value(QStringLiteral("SELECT json FROM board_info")).toByteArray()).object();
    EXPECT_EQ(info.value(QStringLiteral("board_id")).toInt(), scenario.defaultBoard());
    EXPECT_EQ(info.value(QStringLiteral("array_kind")).toString(), QStringLiteral("rta"));
    ASSERT_EQ(file.count(QStringLiteral("parameters")), 1);
    const Result<ConfigFile> parameters =
        parseConfigJson(file.value(QStringLiteral("SELECT json FROM parameters")).toString().toStdString());
    ASSERT_TRUE(parameters) << parameters.error();
    EXPECT_EQ(parameters->boardId, std::optional<std::int32_t>(scenario.defaultBoard()));
    EXPECT_GT(parameters->parameters.size(), 5u);

    EXPECT_EQ(file.count(QStringLiteral("markers WHERE kind = 'user' AND note = 'start of the second lap'")), 1);
}

TEST(Recorder, ABurstOfFramesIsWrittenWhileItArrivesNotAfterTheBatchInterval)
{
    RecordingFixture f;
    RecorderOptions options;
    options.batchIntervalMs = 10 * 60 * 1000; // the timer alone would write nothing for ten minutes
    ASSERT_EQ(f.recorder.start(f.file(), options), std::nullopt);
    for (std::size_t i = 0; i < Recorder::kWakeItems; ++i) {
        proto::DecodedFrame frame;
        frame.message = proto::Health{static_cast<std::uint32_t>(i), 1000, 1, 2, 3, 4, 50, 0};
        frame.type = static_cast<std::uint8_t>(proto::messageType(frame.message));
        frame.seq = static_cast<std::uint16_t>(i);
        frame.deviceTimeUs = 1000 * i;
        f.recorder.recordFrame(0, BoardFrame{VirtualBoard::kHostStartUs + static_cast<qint64>(i), std::move(frame)});
    }
    EXPECT_TRUE(waitFor([&] { return f.recorder.stats().framesWritten == Recorder::kWakeItems; }, 20'000))
        << f.recorder.stats().framesWritten << " of " << Recorder::kWakeItems << " written";
    ASSERT_TRUE(f.recorder.stop(QStringLiteral("user")));
    EXPECT_EQ(RecordedFile(f.file()).count(QStringLiteral("frames")), static_cast<qint64>(Recorder::kWakeItems));
}

TEST(Recorder, SweepCellsBecomeMarkers)
{
    RecordingFixture f;
    ASSERT_EQ(f.recorder.start(f.file()), std::nullopt);
    f.pipeline.setRecorder(&f.recorder);
    sim::ScenarioConfig scenario;
    scenario.kind = sim::ScenarioKind::Sweep;
    scenario.sweep.readingsPerCell = 2;
    VirtualBoard board(f.pipeline, scenario, scenario.defaultBoard());
    board.runFor(10.0);
    ASSERT_TRUE(f.recorder.stop());

    RecordedFile file(f.file());
    const qint64 cells =
        file.count(QStringLiteral("frames WHERE type = %1").arg(static_cast<int>(proto::MessageType::CellMarker)));
    ASSERT_GT(cells, 2);
    EXPECT_EQ(file.count(QStringLiteral("markers WHERE kind = 'sweep_cell'")), cells);
    QSqlQuery q =
        file.query(QStringLiteral("SELECT cell_index, true_range_m, pan_deg, tilt_deg, note FROM markers ORDER BY id"));
    ASSERT_TRUE(q.next());
    const sim::SweepCell first = scenario.sweep.cell(0);
    EXPECT_EQ(q.value(0).toInt(), 0);
    EXPECT_NEAR(q.value(1).toDouble(), first.rangeM, 1e-5);
    EXPECT_NEAR(q.value(2).toDouble(), radToDeg(first.panRad), 1e-4);
    EXPECT_NEAR(q.value(3).toDouble(), radToDeg(first.tiltRad), 1e-4);
    EXPECT_TRUE(q.value(4).isNull());
}

TEST(Recorder, AnUnpluggedPortLeavesAGapBracketedByLinkLostAndLinkBack)
{
    RecordingFixture f;
    ASSERT_EQ(f.recorder.start(f.file()), std::nullopt);
    f.pipeline.setRecorder(&f.recorder);
    sim::ScenarioConfig scenario;
    VirtualBoard board(f.pipeline, scenario, scenario.defaultBoard(), VirtualBoard::HostTimes::Clock);
    BoardSession &session = f.pipeline.session(board.slot());
    for (int unplug = 0; unplug < 2; ++unplug) {
        board.runFor(2.0);
        ASSERT_EQ(session.state(), BoardState::Connected);
        board.link().unplug();
        ASSERT_EQ(session.state(), BoardState::Reconnecting);
        // The session reopens the port after its backoff.
        ASSERT_TRUE(waitFor([&] { return session.state() == BoardState::Handshaking; }, 5'000));
    }
    board.runFor(2.0);
    ASSERT_EQ(session.state(), BoardState::Connected);
    ASSERT_TRUE(f.recorder.stop());

    RecordedFile file(f.file());
    EXPECT_EQ(file.count(QStringLiteral("boards")), 1);
    std::vector<std::pair<qint64, qint64>> gaps;
    QSqlQuery q = file.query(QStringLiteral("SELECT kind, host_us, slot, note FROM markers ORDER BY host_us, id"));
    while (q.next()) {
        EXPECT_EQ(q.value(2).toInt(), board.slot());
        EXPECT_EQ(q.value(3).toString(), QStringLiteral("fake")); // the link's name
        const QString kind = q.value(0).toString();
        if (kind == QLatin1String(session::kMarkerLinkLost)) {
            gaps.push_back({q.value(1).toLongLong(), 0});
        } else {
            EXPECT_EQ(kind, QLatin1String(session::kMarkerLinkBack));
            ASSERT_FALSE(gaps.empty()) << "a link_back before any link_lost";
            gaps.back().second = q.value(1).toLongLong();
        }
    }
    ASSERT_EQ(gaps.size(), 2u);
    qint64 previousBackUs = 0;
    for (const auto &[lostUs, backUs] : gaps) {
        ASSERT_LT(lostUs, backUs);
        EXPECT_EQ(file.count(QStringLiteral("frames WHERE host_us > %1 AND host_us < %2").arg(lostUs).arg(backUs)), 0)
            << "no frame inside a gap";
        EXPECT_GT(
            file.count(QStringLiteral("frames WHERE host_us >= %1 AND host_us <= %2").arg(previousBackUs).arg(lostUs)),
            10)
            << "frames before the gap";
        previousBackUs = backUs;
    }
    EXPECT_GT(file.count(QStringLiteral("frames WHERE host_us >= %1").arg(previousBackUs)), 10)
        << "frames after the last gap";
}

TEST(Recorder, APortThatFailsToOpenAtTheStartLeavesNoGap)
{
    RecordingFixture f;
    ASSERT_EQ(f.recorder.start(f.file()), std::nullopt);
    f.pipeline.setRecorder(&f.recorder);
    auto owned = std::make_unique<FakeLink>();
    FakeLink *link = owned.get();
    link->failOpens = 2;
    const int slot = f.pipeline.addBoard(std::move(owned));
    ASSERT_TRUE(waitFor([&] { return f.pipeline.session(slot).state() == BoardState::Handshaking; }, 5'000));
    EXPECT_EQ(link->opens, 3);
    ASSERT_TRUE(f.recorder.stop());
    EXPECT_EQ(RecordedFile(f.file()).count(QStringLiteral("markers")), 0);
}

TEST(Recorder, RecordsEveryBoardOfTheInProcessSimulator)
{
    RecordingFixture f;
    // Boards first, then the recording: as when the user presses record.
    sim::SimLinkSettings settings;
    for (int id = 1; id <= settings.scenario.boardCount(); ++id) {
        settings.boardId = static_cast<std::uint16_t>(id);
        f.pipeline.addBoard(std::make_unique<sim::SimLink>(settings));
    }
    std::map<int, std::vector<proto::DecodedFrame>> delivered;
    for (int slot = 0; slot < f.pipeline.boardCount(); ++slot)
        QObject::connect(&f.pipeline.session(slot), &BoardSession::frameReceived, &f.recorder,
                         [&delivered, slot](const BoardFrame &frame) { delivered[slot].push_back(frame.frame); });
    ASSERT_TRUE(waitFor([&] { return f.pipeline.session(0).state() == BoardState::Connected; }, 10'000));

    ASSERT_EQ(f.recorder.start(f.file()), std::nullopt);
    for (auto &[slot, frames] : delivered)
        frames.clear();
    f.pipeline.setRecorder(&f.recorder);
    QSignalSpy statsChanged(&f.recorder, &Recorder::statsChanged);
    ASSERT_TRUE(waitFor([&] { return f.recorder.stats().framesWritten > 60; }, 20'000));
    ASSERT_TRUE(waitFor([&] { return statsChanged.count() >= 2; }, 5'000));
    const RecorderStats running = f.recorder.stats();
    EXPECT_TRUE(running.recording);
    EXPECT_GT(running.bytesOnDisk, 4096);
    EXPECT_GT(running.durationS, 0.0);
    EXPECT_GT(running.estimatesWritten, 0u);
    f.pipeline.setRecorder(nullptr);
    ASSERT_TRUE(f.recorder.stop());
    EXPECT_FALSE(f.recorder.isRecording());
    f.pipeline.closeAll();
    // The size is the file's own: while recording never more than it ends
    // at (the write-ahead log's reused pages are not counted), once closed
    // exactly it.
    const qint64 closedBytes = QFileInfo(f.file()).size();
    EXPECT_EQ(f.recorder.stats().bytesOnDisk, closedBytes);
    EXPECT_LE(running.bytesOnDisk, closedBytes);

    RecordedFile file(f.file());
    EXPECT_EQ(file.integrity(), QStringLiteral("ok"));
    EXPECT_EQ(file.count(QStringLiteral("boards")), settings.scenario.boardCount());
    EXPECT_EQ(file.count(QStringLiteral("board_info")), settings.scenario.boardCount());
    EXPECT_EQ(file.count(QStringLiteral("parameters")), settings.scenario.boardCount());
    for (int slot = 0; slot < f.pipeline.boardCount(); ++slot) {
        EXPECT_EQ(file.value(QStringLiteral("SELECT board_id FROM boards WHERE slot = %1").arg(slot)).toInt(),
                  slot + 1);
        const std::vector<proto::DecodedFrame> &sent = delivered[slot];
        std::size_t index = 0;
        for (QSqlQuery q = file.query(QStringLiteral("SELECT bytes FROM frames WHERE slot = %1 ORDER BY id").arg(slot));
             q.next(); ++index) {
            ASSERT_LT(index, sent.size());
            const std::vector<proto::DecodedFrame> decoded = decodeAll(q.value(0).toByteArray());
            ASSERT_EQ(decoded.size(), 1u);
            EXPECT_EQ(decoded[0].message, sent[index].message) << "slot " << slot << " frame " << index;
            EXPECT_EQ(decoded[0].seq, sent[index].seq);
        }
        // Frames delivered after the tap ended are not in the file.
        EXPECT_LE(index, sent.size());
        EXPECT_GT(index, 0u);
    }
    const qint64 rpp = file.count(QStringLiteral("frames WHERE type = 2"));
    EXPECT_EQ(file.count(QStringLiteral("estimates")), 2 * rpp);
    EXPECT_EQ(file.count(QStringLiteral("measurements")), 4 * rpp);
}

TEST(Recorder, AFullDiskStopsTheRecordingAndKeepsWhatWasCommitted)
{
    RecordingFixture f;
    RecorderOptions options;
    options.maxPageCount = 48; // 192 KiB: the size of a small full disk
    options.batchIntervalMs = 20;
    ASSERT_EQ(f.recorder.start(f.file(), options), std::nullopt);
    f.pipeline.setRecorder(&f.recorder);
    QSignalSpy failed(&f.recorder, &Recorder::failed);
    QSignalSpy samples(&f.pipeline, &Pipeline::sampleAdded);
    sim::ScenarioConfig scenario;
    VirtualBoard board(f.pipeline, scenario, scenario.defaultBoard());

    // Small steps, so batches commit before the file is full.
    for (int step = 0; step < 400 && failed.isEmpty(); ++step) {
        board.runFor(1.0);
        waitFor([&] { return !failed.isEmpty(); }, 25);
    }
    ASSERT_TRUE(waitFor([&] { return !failed.isEmpty(); }, 5'000));
    const QString message = failed.at(0).at(0).toString();
    EXPECT_TRUE(message.contains(f.file())) << message.toStdString();
    EXPECT_TRUE(message.contains(QStringLiteral("disk is full"))) << message.toStdString();
    EXPECT_FALSE(f.recorder.isRecording());
    EXPECT_FALSE(f.recorder.stats().recording);
    const quint64 written = f.recorder.stats().framesWritten;
    EXPECT_GT(written, 0u);

    // The live pipeline goes on; the recorder takes nothing more, reports once.
    const qsizetype before = samples.count();
    board.runFor(5.0);
    EXPECT_GT(samples.count(), before);
    EXPECT_FALSE(f.recorder.stop());
    waitFor([] { return false; }, 100);
    EXPECT_EQ(failed.count(), 1);
    EXPECT_EQ(f.recorder.stats().framesWritten, written);

    RecordedFile file(f.file());
    ASSERT_TRUE(file.opened());
    EXPECT_EQ(file.integrity(), QStringLiteral("ok"));
    EXPECT_EQ(file.count(QStringLiteral("frames")), static_cast<qint64>(written));
    EXPECT_FALSE(file.hasMeta(session::kMetaClosedUtc));
    EXPECT_EQ(file.meta(session::kMetaSchemaVersion), QString::number(session::kSchemaVersion));
}

TEST(Recorder, ARemovedFileStopsTheRecording)
{
    RecordingFixture f;
    sim::ScenarioConfig scenario;
    VirtualBoard board(f.pipeline, scenario, scenario.defaultBoard());
    ASSERT_TRUE(f.recordUntilTheFirstBatch(board, f.file()));
    QSignalSpy failed(&f.recorder, &Recorder::failed);

    ASSERT_TRUE(QFile::remove(f.file()));
    board.runFor(2.0);
    ASSERT_TRUE(waitFor([&] { return !failed.isEmpty(); }, 5'000));
    EXPECT_TRUE(failed.at(0).at(0).toString().contains(QStringLiteral("removed")))
        << failed.at(0).at(0).toString().toStdString();
    EXPECT_FALSE(f.recorder.isRecording());
}

TEST(Recorder, AFolderThatVanishesStopsTheRecordingAndTheLiveStateGoesOn)
{
    RecordingFixture f;
    const QString folder = f.file(QStringLiteral("field-day"));
    ASSERT_TRUE(QDir().mkpath(folder));
    const QString path = QDir(folder).filePath(QStringLiteral("session.db"));
    sim::ScenarioConfig scenario;
    VirtualBoard board(f.pipeline, scenario, scenario.defaultBoard());
    ASSERT_TRUE(f.recordUntilTheFirstBatch(board, path));
    QSignalSpy failed(&f.recorder, &Recorder::failed);

    // The folder goes (a USB stick pulled, a colleague's clean-up).
    ASSERT_TRUE(QDir(folder).removeRecursively());
    board.runFor(2.0);
    ASSERT_TRUE(waitFor([&] { return !failed.isEmpty(); }, 5'000));
    EXPECT_TRUE(failed.at(0).at(0).toString().contains(QStringLiteral("vanished")))
        << failed.at(0).at(0).toString().toStdString();
    EXPECT_FALSE(f.recorder.isRecording());
    // The pipeline keeps estimating for the live views.
    QSignalSpy samples(&f.pipeline, &Pipeline::sampleAdded);
    board.runFor(2.0);
    EXPECT_TRUE(waitFor([&] { return !samples.isEmpty(); }, 5'000));
}

TEST(Recorder, RefusesAnExistingFileUnlessToldToOverwrite)
{
    RecordingFixture f;
    {
        QFile existing(f.file());
        ASSERT_TRUE(existing.open(QIODevice::WriteOnly));
        existing.write("precious");
    }
    const std::optional<QString> refused = f.recorder.start(f.file());
    ASSERT_TRUE(refused);
    EXPECT_TRUE(refused->contains(QStringLiteral("exists already"))) << refused->toStdString();
    EXPECT_FALSE(f.recorder.isRecording());
    QFile kept(f.file());
    ASSERT_TRUE(kept.open(QIODevice::ReadOnly));
    EXPECT_EQ(kept.readAll(), QByteArray("precious"));
    kept.close();

    RecorderOptions options;
    options.overwrite = true;
    ASSERT_EQ(f.recorder.start(f.file(), options), std::nullopt);
    const std::optional<QString> twice = f.recorder.start(f.file(QStringLiteral("other.db")));
    ASSERT_TRUE(twice);
    EXPECT_TRUE(twice->contains(QStringLiteral("already recording"))) << twice->toStdString();
    ASSERT_TRUE(f.recorder.stop());
    RecordedFile file(f.file());
    EXPECT_EQ(file.integrity(), QStringLiteral("ok"));
    EXPECT_EQ(file.count(QStringLiteral("frames")), 0);
    EXPECT_TRUE(file.hasMeta(session::kMetaClosedUtc));
}

TEST(Recorder, AMissingFolderIsAClearErrorAndCreatesNothing)
{
    RecordingFixture f;
    const QString path = f.folder.filePath(QStringLiteral("no-such-folder/session.db"));
    const std::optional<QString> refused = f.recorder.start(path);
    ASSERT_TRUE(refused);
    EXPECT_TRUE(refused->contains(QStringLiteral("does not exist"))) << refused->toStdString();
    EXPECT_TRUE(refused->contains(path)) << refused->toStdString();
    EXPECT_FALSE(QFileInfo::exists(path));
    EXPECT_FALSE(f.recorder.stop());
}

TEST(Recorder, AFolderInTheFilesPlaceIsRefusedAndLeftAlone)
{
    RecordingFixture f;
    // A folder where the file should be.
    ASSERT_TRUE(QDir(f.folder.path()).mkdir(QStringLiteral("session.db")));
    const std::optional<QString> refused = f.recorder.start(f.file());
    ASSERT_TRUE(refused);
    EXPECT_TRUE(refused->contains(QStringLiteral("is a folder"))) << refused->toStdString();
    EXPECT_TRUE(QFileInfo(f.file()).isDir());
}

TEST(Recorder, ASecondRecorderOfAFileBeingRecordedIsRefusedAndTheFirstGoesOn)
{
    RecordingFixture f;
    sim::ScenarioConfig scenario;
    VirtualBoard board(f.pipeline, scenario, scenario.defaultBoard());
    ASSERT_TRUE(f.recordUntilTheFirstBatch(board, f.file()));

    // Replacing it (or continuing it) would lose what the first one writes.
    const QString holder = QStringLiteral("is being recorded by process %1").arg(QCoreApplication::applicationPid());
    for (const auto &[overwrite, append] : {std::pair{false, false}, std::pair{true, false}, std::pair{false, true}}) {
        Recorder second;
        RecorderOptions secondOptions;
        secondOptions.overwrite = overwrite;
        secondOptions.append = append;
        const std::optional<QString> refused = second.start(f.file(), secondOptions);
        ASSERT_TRUE(refused) << "overwrite " << overwrite << ", append " << append;
        EXPECT_TRUE(refused->contains(holder)) << refused->toStdString();
        EXPECT_FALSE(second.isRecording());
        EXPECT_FALSE(Recorder::canReplace(f.file()));
    }
    board.runFor(2.0);
    ASSERT_TRUE(f.recorder.stop(QStringLiteral("user")));
    RecordedFile file(f.file());
    EXPECT_EQ(file.count(QStringLiteral("frames")), static_cast<qint64>(f.recorder.stats().framesWritten));
    EXPECT_TRUE(file.hasMeta(session::kMetaClosedUtc));

    // Once stopped the file is free again.
    EXPECT_TRUE(Recorder::canReplace(f.file()));
    Recorder next;
    RecorderOptions appending;
    appending.append = true;
    EXPECT_EQ(next.start(f.file(), appending), std::nullopt);
    EXPECT_TRUE(next.stop(QStringLiteral("user")));
}

TEST(Recorder, AFileReplacedUnderTheRecorderStopsTheRecordingAndTheNewFileIsLeftAlone)
{
    RecordingFixture f;
    sim::ScenarioConfig scenario;
    VirtualBoard board(f.pipeline, scenario, scenario.defaultBoard());
    ASSERT_TRUE(f.recordUntilTheFirstBatch(board, f.file()));
    QSignalSpy failed(&f.recorder, &Recorder::failed);

    // Someone moves the recording aside and puts another file in its place.
    ASSERT_TRUE(QFile::rename(f.file(), f.file(QStringLiteral("moved.db"))));
    {
        QFile other(f.file());
        ASSERT_TRUE(other.open(QIODevice::WriteOnly));
        other.write("someone else's notes");
    }
    board.runFor(2.0);
    ASSERT_TRUE(waitFor([&] { return !failed.isEmpty(); }, 5'000));
    EXPECT_TRUE(failed.at(0).at(0).toString().contains(QStringLiteral("replaced")))
        << failed.at(0).at(0).toString().toStdString();
    EXPECT_FALSE(f.recorder.isRecording());
    QFile other(f.file());
    ASSERT_TRUE(other.open(QIODevice::ReadOnly));
    EXPECT_EQ(other.readAll(), QByteArray("someone else's notes"));
}

TEST(Recorder, ADamagedLogCostsOnlyWhatCameSinceTheLastCheckpoint)
{
    RecordingFixture f;
    RecorderOptions options;
    options.checkpointIntervalMs = 100;
    sim::ScenarioConfig scenario;
    VirtualBoard board(f.pipeline, scenario, scenario.defaultBoard());
    ASSERT_TRUE(f.recordUntilTheFirstBatch(board, f.file(), options));
    board.runFor(8.0);

    // What a crash leaves (the database and its log; the first reader
    // rebuilds the shared-memory index), with 20 bytes of the log's header
    // flipped: SQLite then drops the whole log.
    const QString crashed = f.file(QStringLiteral("crashed.db"));
    const QString wal = QStringLiteral("-wal");
    const auto framesLeftByACrashWithADamagedLog = [&]() -> qint64 {
        for (const QString &suffix : {QString(), wal, QStringLiteral("-shm")})
            QFile::remove(crashed + suffix);
        if (!QFile::copy(f.file(), crashed) || !QFile::copy(f.file() + wal, crashed + wal))
            return -1;
        QFile log(crashed + wal);
        if (!log.open(QIODevice::ReadWrite))
            return -1;
        QByteArray header = log.read(28);
        for (qsizetype at = 8; at < header.size(); ++at)
            header[at] = static_cast<char>(~header[at]);
        log.seek(0);
        log.write(header);
        log.close();
        Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(crashed);
        if (!reader)
            return -1;
        Result<SessionSummary> summary = (*reader)->summary();
        return summary ? summary->frames : -1;
    };
    // Once the frames stop coming, within a checkpoint interval every one
    // of them is in the file itself.
    qint64 kept = -1;
    EXPECT_TRUE(waitFor(
        [&] {
            kept = framesLeftByACrashWithADamagedLog();
            return kept > 0 && kept == static_cast<qint64>(f.recorder.stats().framesWritten);
        },
        10'000))
        << kept << " of " << f.recorder.stats().framesWritten << " frames left";
    ASSERT_TRUE(f.recorder.stop(QStringLiteral("user")));
}

TEST(Recorder, ACleanCloseLeavesNoLogSoTheFileOpensInAFolderNoOneMayWriteAndCanBeContinued)
{
    RecordingFixture f;
    const QString folder = f.file(QStringLiteral("card"));
    ASSERT_TRUE(QDir().mkpath(folder));
    const QString path = QDir(folder).filePath(QStringLiteral("session.db"));
    ASSERT_EQ(f.recorder.start(path), std::nullopt);
    f.pipeline.setRecorder(&f.recorder);
    sim::ScenarioConfig scenario;
    VirtualBoard board(f.pipeline, scenario, scenario.defaultBoard());
    board.runFor(3.0);
    ASSERT_TRUE(f.recorder.stop(QStringLiteral("user")));
    f.pipeline.setRecorder(nullptr);
    const auto written = static_cast<qint64>(f.recorder.stats().framesWritten);
    ASSERT_GT(written, 0);

    EXPECT_FALSE(QFileInfo::exists(path + QStringLiteral("-wal")));
    EXPECT_FALSE(QFileInfo::exists(path + QStringLiteral("-shm")));
    // The header's read and write versions: 1 is a rollback journal, 2 WAL.
    QFile header(path);
    ASSERT_TRUE(header.open(QIODevice::ReadOnly));
    const QByteArray bytes = header.read(20);
    header.close();
    ASSERT_EQ(bytes.size(), 20);
    EXPECT_EQ(bytes[18], 1);
    EXPECT_EQ(bytes[19], 1);

    // A folder without write permission (root ignores it: RecordCli's
    // read-only mount is the real check).
    ASSERT_TRUE(QFile::setPermissions(folder, QFile::ReadOwner | QFile::ExeOwner | QFile::ReadGroup | QFile::ExeGroup |
                                                  QFile::ReadOther | QFile::ExeOther));
    {
        Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
        ASSERT_TRUE(reader) << reader.error();
        Result<SessionSummary> summary = (*reader)->summary();
        ASSERT_TRUE(summary) << summary.error();
        EXPECT_EQ(summary->frames, written);
        EXPECT_EQ((*reader)->checkIntegrity(), std::nullopt);
    }
    EXPECT_FALSE(QFileInfo::exists(path + QStringLiteral("-shm")));
    ASSERT_TRUE(QFile::setPermissions(folder, QFile::ReadOwner | QFile::WriteOwner | QFile::ExeOwner));

    // Continuing it (a sweep's resume) writes in WAL mode again.
    Recorder resumed;
    RecorderOptions appending;
    appending.append = true;
    ASSERT_EQ(resumed.start(path, appending), std::nullopt);
    f.pipeline.setRecorder(&resumed);
    board.runFor(2.0);
    ASSERT_TRUE(resumed.stop(QStringLiteral("user")));
    f.pipeline.setRecorder(nullptr);
    RecordedFile file(path);
    EXPECT_EQ(file.count(QStringLiteral("frames")), written + static_cast<qint64>(resumed.stats().framesWritten));
    EXPECT_GT(resumed.stats().framesWritten, 0u);
    EXPECT_TRUE(file.hasMeta(session::kMetaClosedUtc));
    EXPECT_EQ(file.integrity(), QStringLiteral("ok"));
}

TEST(Recorder, ATargetThatIsNotARegularFileIsRefusedAndLeftAlone)
{
    RecordingFixture f;
    const QString fifo = f.file(QStringLiteral("pipe.db"));
    ASSERT_EQ(mkfifo(QFile::encodeName(fifo).constData(), 0600), 0);
    for (const bool overwrite : {false, true}) {
        RecorderOptions options;
        options.overwrite = overwrite;
        const std::optional<QString> device = f.recorder.start(QStringLiteral("/dev/null"), options);
        ASSERT_TRUE(device);
        EXPECT_TRUE(device->contains(
            QStringLiteral("/dev/null is a character device, not a file: a recording must be a regular file")))
            << device->toStdString();
        const std::optional<QString> pipe = f.recorder.start(fifo, options);
        ASSERT_TRUE(pipe);
        EXPECT_TRUE(pipe->contains(QStringLiteral("is a FIFO"))) << pipe->toStdString();
    }
    EXPECT_FALSE(Recorder::canReplace(QStringLiteral("/dev/null")));
    EXPECT_FALSE(Recorder::canReplace(fifo));
    struct stat status {};
    ASSERT_EQ(::stat(QFile::encodeName(fifo).constData(), &status), 0);
    EXPECT_TRUE(S_ISFIFO(status.st_mode));
    ASSERT_EQ(::stat("/dev/null", &status), 0);
    EXPECT_TRUE(S_ISCHR(status.st_mode));

    // A symlink to a FIFO is refused as well; one to a regular file is
    // followed: its target is replaced and the link kept.
    const QString linkToFifo = f.file(QStringLiteral("to-pipe.db"));
    ASSERT_TRUE(QFile::link(fifo, linkToFifo));
    RecorderOptions overwrite;
    overwrite.overwrite = true;
    EXPECT_TRUE(f.recorder.start(linkToFifo, overwrite));
    const QString target = f.file(QStringLiteral("earlier.db"));
    {
        QFile earlier(target);
        ASSERT_TRUE(earlier.open(QIODevice::WriteOnly));
        earlier.write("an earlier field day");
    }
    const QString link = f.file(QStringLiteral("latest.db"));
    ASSERT_TRUE(QFile::link(target, link));
    ASSERT_EQ(f.recorder.start(link, overwrite), std::nullopt);
    ASSERT_TRUE(f.recorder.stop(QStringLiteral("user")));
    EXPECT_TRUE(QFileInfo(link).isSymLink());
    EXPECT_EQ(QFileInfo(link).symLinkTarget(), QFileInfo(target).absoluteFilePath());
    RecordedFile file(target);
    ASSERT_TRUE(file.opened());
    EXPECT_TRUE(file.hasMeta(session::kMetaClosedUtc));
}

TEST(Recorder, ABoardBeyondTheLimitStopsTheRecordingWithAClearError)
{
    RecordingFixture f;
    RecorderOptions options;
    options.batchIntervalMs = 20;
    ASSERT_EQ(f.recorder.start(f.file(), options), std::nullopt);
    QSignalSpy failed(&f.recorder, &Recorder::failed);
    for (int slot = 0; slot < session::kMaxBoards; ++slot)
        f.recorder.recordBoard(slot, QStringLiteral("fake"), std::nullopt);
    ASSERT_TRUE(
        waitFor([&] { return RecordedFile(f.file()).count(QStringLiteral("boards")) == session::kMaxBoards; }, 5'000));
    EXPECT_TRUE(failed.isEmpty());
    f.recorder.recordBoard(session::kMaxBoards, QStringLiteral("fake"), std::nullopt);
    ASSERT_TRUE(waitFor([&] { return !failed.isEmpty(); }, 5'000));
    const QString message = failed.at(0).at(0).toString();
    EXPECT_TRUE(message.contains(QStringLiteral("at most %1 boards").arg(session::kMaxBoards)))
        << message.toStdString();
    EXPECT_EQ(RecordedFile(f.file()).count(QStringLiteral("boards")), session::kMaxBoards);
}

TEST(SessionFileName, NamesTheBoardsAndTheLocalTimeAndNeverAnExistingFile)
{
    QTemporaryDir folder;
    const QDateTime when(QDate(2026, 3, 7), QTime(14, 5, 9));
    const QString name = sessionFileName(folder.path(), {3, 1, 2, 3}, when);
    EXPECT_EQ(QFileInfo(name).fileName(), QStringLiteral("reloki-1-2-3-20260307-140509.db"));
    EXPECT_EQ(QFileInfo(name).absolutePath(), QFileInfo(folder.path()).absoluteFilePath());
    EXPECT_EQ(QFileInfo(sessionFileName(folder.path(), {}, when)).fileName(),
              QStringLiteral("reloki-20260307-140509.db"));

    QFile taken(name);
    ASSERT_TRUE(taken.open(QIODevice::WriteOnly));
    taken.close();
    EXPECT_EQ(QFileInfo(sessionFileName(folder.path(), {1, 2, 3}, when)).fileName(),
              QStringLiteral("reloki-1-2-3-20260307-140509-2.db"));
}
