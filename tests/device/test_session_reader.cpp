// SessionReader: recordings written by tests/support/SessionFixture.h (the
// simulator's real frames in the recorder's layout, and in version 1's), read back whole, in
// chunks, from a seek point; and every kind of file that is not a readable
// recording, refused with a message naming the file and the problem.
#include "Frame.h"
#include "FrameDecoder.h"
#include "RecorderFileLock.h"
#include "SessionFixture.h"
#include "SessionReader.h"
#include "SessionReaderCsv.h"
#include "SessionSweep.h"
#include "WaitFor.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>

using namespace reloki;
using namespace reloki::test;

namespace {

struct Recording {
    QTemporaryDir dir;
    QString path;
    SessionFixtureCounts counts;
};

std::unique_ptr<Recording> record(SessionFixtureOptions options = {})
{
    auto recording = std::make_unique<Recording>();
    recording->path = recording->dir.filePath(QStringLiteral("session.db"));
    const std::string error = writeSessionFixture(recording->path, options, &recording->counts);
    EXPECT_EQ(error, "");
    return recording;
}

std::unique_ptr<SessionReader> openOrFail(const QString &path)
{
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    EXPECT_TRUE(reader) << reader.error();
    return reader ? std::move(reader).value() : nullptr;
}

std::vector<SessionFrame> allFrames(SessionReader &reader, int chunk, std::optional<int> slot = {})
{
    std::vector<SessionFrame> frames;
    FramePosition after = FramePosition::before(0);
    while (true) {
        Result<std::vector<SessionFrame>> next = reader.readFrames(after, chunk, slot);
        EXPECT_TRUE(next) << next.error();
        if (!next || next->empty())
            return frames;
        EXPECT_LE(next->size(), static_cast<std::size_t>(chunk));
        after = next->back().position();
        frames.insert(frames.end(), next->begin(), next->end());
    }
}

} // namespace

TEST(SessionReader, SummarisesWhatTheFileHolds)
{
    SessionFixtureOptions options;
    options.durationS = 12.0;
    options.userMarkers = {{3.0, "start of the circle"}, {9.0, "someone walked by"}};
    const auto recording = record(options);
    auto reader = openOrFail(recording->path);
    ASSERT_TRUE(reader);
    Result<SessionSummary> summary = reader->summary();
    ASSERT_TRUE(summary) << summary.error();

    EXPECT_EQ(summary->schemaVersion, session::kSchemaVersion);
    EXPECT_TRUE(summary->complete());
    EXPECT_EQ(summary->stopReason, QStringLiteral("user"));
    EXPECT_EQ(summary->application, QStringLiteral("reloki test fixture"));
    ASSERT_EQ(summary->boards.size(), 3u);
    for (int slot = 0; slot < 3; ++slot) {
        EXPECT_EQ(summary->boards[static_cast<std::size_t>(slot)].slot, slot);
        EXPECT_EQ(summary->boards[static_cast<std::size_t>(slot)].boardId, slot + 1);
    }
    EXPECT_EQ(summary->frames, recording->counts.frames);
    EXPECT_EQ(summary->framesByType, recording->counts.framesByType);
    EXPECT_GT(summary->framesByType.at("rpp_report"), 300);
    EXPECT_EQ(summary->framesByType.at("board_info"), 3);
    EXPECT_GT(summary->framesByType.at("param_value"), 3 * 30);
    EXPECT_EQ(summary->estimates, recording->counts.estimates);
    EXPECT_EQ(summary->estimatesBySource.at("board"), summary->framesByType.at("rpp_report"));
    EXPECT_EQ(summary->estimatesBySource.at("station"), summary->framesByType.at("rpp_report"));
    EXPECT_EQ(summary->measurements, 4 * summary->framesByType.at("rpp_report"));
    EXPECT_EQ(summary->markers, 2);
    EXPECT_EQ(summary->markersByKind.at("user"), 2);
    EXPECT_EQ(summary->firstHostUs, recording->counts.firstHostUs);
    EXPECT_EQ(summary->lastHostUs, recording->counts.lastHostUs);
    EXPECT_NEAR(summary->durationS, 11.75, 0.1); // boot takes the first 250 ms
}

TEST(SessionReader, AFileNotClosedCleanlyIsReadableAndIncomplete)
{
    SessionFixtureOptions options;
    options.durationS = 3.0;
    options.closed = false;
    const auto recording = record(options);
    auto reader = openOrFail(recording->path);
    ASSERT_TRUE(reader);
    Result<SessionSummary> summary = reader->summary();
    ASSERT_TRUE(summary) << summary.error();
    EXPECT_FALSE(summary->complete());
    EXPECT_EQ(summary->frames, recording->counts.frames);
}

// Found by fuzzing (tests/fuzz): a damaged file's host times may be any
// 64-bit values; the duration from the first to the last overflowed.
TEST(SessionReader, HostTimesAtTheEndsOfTheirRangeGiveADurationNotAnOverflow)
{
    SessionFixtureOptions options;
    options.durationS = 1.0;
    const auto recording = record(options);
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("damage"));
        db.setDatabaseName(recording->path);
        ASSERT_TRUE(db.open());
        QSqlQuery query(db);
        ASSERT_TRUE(query.exec(QStringLiteral(
            "UPDATE frames SET host_us = -9221574811752483624 WHERE id = (SELECT MIN(id) FROM frames)")));
        ASSERT_TRUE(query.exec(
            QStringLiteral("UPDATE frames SET host_us = 9223372036854775807 WHERE id = (SELECT MAX(id) FROM frames)")));
    }
    QSqlDatabase::removeDatabase(QStringLiteral("damage"));
    auto reader = openOrFail(recording->path);
    ASSERT_TRUE(reader);
    const Result<SessionSummary> summary = reader->summary();
    ASSERT_TRUE(summary) << summary.error();
    EXPECT_GT(summary->durationS, 1.8e13);
    EXPECT_TRUE(std::isfinite(summary->durationS));
}

TEST(SessionReader, LinkMarkersPairIntoGapsPerBoardWithEitherEndMissing)
{
    SessionFixtureOptions options;
    options.durationS = 2.0;
    const auto recording = record(options);
    const qint64 t0 = options.startHostUs;
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("gaps"));
        db.setDatabaseName(recording->path);
        ASSERT_TRUE(db.open());
        QSqlQuery query(db);
        ASSERT_TRUE(
            query.prepare(QStringLiteral("INSERT INTO markers (host_us, slot, kind, note) VALUES (?, ?, ?, 'port')")));
        // slot 0: back (lost before the recording), then lost and back;
        // slot 1: lost twice, then back; slot 2: lost until the end; a
        // link marker without a slot is not a board's gap.
        const std::vector<std::tuple<qint64, QVariant, const char *>> rows{
            {100, 0, session::kMarkerLinkBack}, {200, 0, session::kMarkerLinkLost},
            {300, 1, session::kMarkerLinkLost}, {400, 0, session::kMarkerLinkBack},
            {450, 1, session::kMarkerLinkLost}, {500, 1, session::kMarkerLinkBack},
            {600, 2, session::kMarkerLinkLost}, {700, QVariant(QMetaType::fromType<int>()), session::kMarkerLinkLost},
        };
        for (const auto &[offsetUs, slot, kind] : rows) {
            query.bindValue(0, t0 + offsetUs);
            query.bindValue(1, slot);
            query.bindValue(2, QString::fromLatin1(kind));
            ASSERT_TRUE(query.exec()) << query.lastError().text().toStdString();
        }
    }
    QSqlDatabase::removeDatabase(QStringLiteral("gaps"));
    auto reader = openOrFail(recording->path);
    ASSERT_TRUE(reader);
    const Result<std::vector<SessionLinkGap>> gaps = reader->linkGaps();
    ASSERT_TRUE(gaps) << gaps.error();
    const std::vector<std::tuple<int, std::optional<qint64>, std::optional<qint64>>> expected{
        {0, std::nullopt, t0 + 100}, {0, t0 + 200, t0 + 400},     {1, t0 + 300, std::nullopt},
        {1, t0 + 450, t0 + 500},     {2, t0 + 600, std::nullopt},
    };
    ASSERT_EQ(gaps->size(), expected.size());
    for (std::size_t n = 0; n < expected.size(); ++n) {
        EXPECT_EQ((*gaps)[n].slot, std::get<0>(expected[n])) << n;
        EXPECT_EQ((*gaps)[n].lostUs, std::get<1>(expected[n])) << n;
        EXPECT_EQ((*gaps)[n].backUs, std::get<2>(expected[n])) << n;
    }
    EXPECT_EQ((*gaps)[0].boardId, reader->boards()->front().boardId);
    EXPECT_DOUBLE_EQ(*(*gaps)[1].durationS(), 200e-6);
    EXPECT_FALSE((*gaps)[2].durationS());
    // The summary lists them by kind, as any marker.
    const Result<SessionSummary> summary = reader->summary();
    ASSERT_TRUE(summary) << summary.error();
    EXPECT_EQ(summary->markersByKind.at(session::kMarkerLinkLost), 5);
    EXPECT_EQ(summary->markersByKind.at(session::kMarkerLinkBack), 3);
}

TEST(SessionReader, AHostTimeThatIsNotAnIntegerIsDamageNotAnotherOrder)
{
    // SQLite sorts text after every integer: such a frame came last, and
    // reading on from its (converted) time went back to earlier frames.
    SessionFixtureOptions options;
    options.durationS = 1.0;
    const auto recording = record(options);
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("text-time"));
        db.setDatabaseName(recording->path);
        ASSERT_TRUE(db.open());
        QSqlQuery query(db);
        ASSERT_TRUE(query.exec(QStringLiteral("UPDATE frames SET host_us = '17x' WHERE id = 5")));
    }
    QSqlDatabase::removeDatabase(QStringLiteral("text-time"));
    auto reader = openOrFail(recording->path);
    ASSERT_TRUE(reader);
    const Result<std::vector<SessionFrame>> frames =
        reader->readFrames(FramePosition::before(std::numeric_limits<qint64>::min()), 100'000);
    ASSERT_FALSE(frames);
    EXPECT_EQ(frames.error().rfind(recording->path.toStdString(), 0), 0u) << frames.error();
    EXPECT_NE(frames.error().find("frame 5 has a host time that is not an integer (17x)"), std::string::npos)
        << frames.error();
}

TEST(SessionReader, FramesComeInHostTimeOrderAcrossBoardsInChunks)
{
    SessionFixtureOptions options;
    options.durationS = 10.0;
    const auto recording = record(options);
    auto reader = openOrFail(recording->path);
    ASSERT_TRUE(reader);

    const std::vector<SessionFrame> frames = allFrames(*reader, 97);
    ASSERT_EQ(static_cast<qint64>(frames.size()), recording->counts.frames);
    std::set<int> seenSlots;
    std::vector<int> slotSequence;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        if (i > 0) {
            ASSERT_LT(frames[i - 1].position(), frames[i].position()) << "frame " << i;
        }
        seenSlots.insert(frames[i].slot);
        if (slotSequence.empty() || slotSequence.back() != frames[i].slot)
            slotSequence.push_back(frames[i].slot);
    }
    EXPECT_EQ(seenSlots, (std::set<int>{0, 1, 2}));
    EXPECT_GT(slotSequence.size(), 100u) << "the boards' frames interleave";

    // Each frame's bytes are one valid frame of the recorded type and sequence.
    proto::FrameDecoder decoder;
    for (const SessionFrame &frame : frames) {
        int decoded = 0;
        decoder.resetStream();
        decoder.feed(std::span(reinterpret_cast<const std::uint8_t *>(frame.bytes.constData()),
                               static_cast<std::size_t>(frame.bytes.size())),
                     [&](proto::DecodedFrame &&d) {
                         ++decoded;
                         EXPECT_EQ(d.type, frame.type);
                         EXPECT_EQ(d.seq, frame.seq);
                         EXPECT_EQ(static_cast<qint64>(d.deviceTimeUs), frame.deviceUs);
                     });
        ASSERT_EQ(decoded, 1);
    }

    // One board's frames alone: the same frames, filtered.
    const std::vector<SessionFrame> board2 = allFrames(*reader, 50, 1);
    std::vector<qint64> expected;
    for (const SessionFrame &frame : frames)
        if (frame.slot == 1)
            expected.push_back(frame.id);
    std::vector<qint64> ids;
    for (const SessionFrame &frame : board2)
        ids.push_back(frame.id);
    EXPECT_EQ(ids, expected);
}

TEST(SessionReader, ASeekLandsOnTheFirstFrameAtOrAfterTheTime)
{
    SessionFixtureOptions options;
    options.durationS = 8.0;
    const auto recording = record(options);
    auto reader = openOrFail(recording->path);
    ASSERT_TRUE(reader);
    const std::vector<SessionFrame> frames = allFrames(*reader, 1000);
    ASSERT_FALSE(frames.empty());

    const qint64 first = frames.front().hostUs;
    const qint64 last = frames.back().hostUs;
    for (const qint64 t : {first - 1000, first, first + 1, first + 2'345'678, frames[frames.size() / 2].hostUs,
                           frames[frames.size() / 2].hostUs + 1, last, last + 1}) {
        const auto expected =
            std::find_if(frames.begin(), frames.end(), [&](const SessionFrame &f) { return f.hostUs >= t; });
        Result<std::vector<SessionFrame>> found = reader->readFrames(FramePosition::before(t), 1);
        ASSERT_TRUE(found) << found.error();
        if (expected == frames.end()) {
            EXPECT_TRUE(found->empty()) << t;
        } else {
            ASSERT_EQ(found->size(), 1u) << t;
            EXPECT_EQ(found->front().id, expected->id) << t;
        }
    }
}

TEST(SessionReader, EstimatesMeasurementsAndMarkersComeInFrameOrder)
{
    SessionFixtureOptions options;
    options.durationS = 6.0;
    options.userMarkers = {{2.0, "a note, with a comma"}};
    const auto recording = record(options);
    auto reader = openOrFail(recording->path);
    ASSERT_TRUE(reader);

    std::vector<SessionEstimate> estimates;
    ASSERT_FALSE(reader->forEachEstimate([&](const SessionEstimate &row) {
        estimates.push_back(row);
        return true;
    }));
    ASSERT_EQ(static_cast<qint64>(estimates.size()), recording->counts.estimates);
    for (std::size_t i = 0; i + 1 < estimates.size(); i += 2) {
        // The board's estimate, then the station's, of each RPP.
        EXPECT_EQ(estimates[i].frameId, estimates[i + 1].frameId);
        EXPECT_EQ(estimates[i].source, "board");
        EXPECT_EQ(estimates[i + 1].source, "station");
        if (i >= 2) {
            EXPECT_LE(estimates[i - 2].hostUs, estimates[i].hostUs);
        }
        for (const SessionEstimate &row : {estimates[i], estimates[i + 1]}) {
            EXPECT_EQ(row.xM.has_value(), row.azDeg.has_value() && row.rangeM.has_value());
            EXPECT_EQ(row.azDeg.has_value(), row.status == "ok");
        }
    }
    std::size_t stationRows = 0;
    ASSERT_FALSE(reader->forEachEstimate(
        [&](const SessionEstimate &row) {
            EXPECT_EQ(row.source, "station");
            ++stationRows;
            return true;
        },
        "station"));
    EXPECT_EQ(stationRows, estimates.size() / 2);

    std::size_t rpps = 0;
    ASSERT_FALSE(reader->forEachMeasurement([&](const SessionMeasurement &m) {
        EXPECT_EQ(m.antennas.size(), 4u);
        EXPECT_EQ(m.frameId, estimates[2 * rpps].frameId);
        EXPECT_EQ(m.neighbourId, estimates[2 * rpps].neighbourId);
        EXPECT_TRUE(m.antennas[0].phaseRad.has_value());
        ++rpps;
        return true;
    }));
    EXPECT_EQ(rpps, estimates.size() / 2);

    std::vector<SessionMarker> markers;
    ASSERT_FALSE(reader->forEachMarker([&](const SessionMarker &m) {
        markers.push_back(m);
        return true;
    }));
    ASSERT_EQ(markers.size(), 1u);
    EXPECT_EQ(markers[0].kind, "user");
    EXPECT_EQ(markers[0].note, "a note, with a comma");
    EXPECT_FALSE(markers[0].slot.has_value());

    // A visitor may stop early.
    int seen = 0;
    ASSERT_FALSE(reader->forEachEstimate([&](const SessionEstimate &) { return ++seen < 5; }));
    EXPECT_EQ(seen, 5);
}

TEST(SessionReader, SweepCellsAreMarkers)
{
    SessionFixtureOptions options;
    options.scenario.kind = sim::ScenarioKind::Sweep;
    options.scenario.sweep.readingsPerCell = 3;
    options.durationS = 6.0;
    const auto recording = record(options);
    auto reader = openOrFail(recording->path);
    ASSERT_TRUE(reader);
    std::vector<SessionMarker> cells;
    ASSERT_FALSE(reader->forEachMarker(
        [&](const SessionMarker &m) {
            cells.push_back(m);
            return true;
        },
        "sweep_cell"));
    ASSERT_EQ(static_cast<qint64>(cells.size()), recording->counts.markers);
    ASSERT_GE(cells.size(), 3u);
    for (std::size_t i = 0; i < cells.size(); ++i) {
        EXPECT_EQ(cells[i].cellIndex, static_cast<qint64>(i));
        EXPECT_EQ(cells[i].boardId, 1);
        EXPECT_TRUE(cells[i].panDeg && cells[i].tiltDeg && cells[i].trueRangeM);
    }
    const std::string line = formatSweepCsv(cells[0]);
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 5);
    EXPECT_NE(line.find(",1,0,1.5,-180"), std::string::npos) << line; // board 1, cell 0, the paper's first cell
}

TEST(SessionReaderCsv, EachExportIsItsHeaderThenOneLinePerRowInRecordingOrder)
{
    SessionFixtureOptions options;
    options.durationS = 4.0;
    const auto recording = record(options);
    auto reader = openOrFail(recording->path);
    ASSERT_TRUE(reader);
    const auto exported = [&](SessionCsvExport kind) {
        std::vector<std::string> lines;
        const Result<qint64> rows =
            exportSessionCsv(*reader, kind, [&lines](const std::string &line) { lines.push_back(line); });
        EXPECT_TRUE(rows) << rows.error();
        EXPECT_EQ(rows ? *rows + 1 : 0, static_cast<qint64>(lines.size()));
        return lines;
    };

    const std::vector<std::string> estimates = exported(SessionCsvExport::Estimates);
    ASSERT_EQ(static_cast<qint64>(estimates.size()), recording->counts.estimates + 1);
    EXPECT_EQ(estimates.front(), kEstimateExportHeader);
    const std::vector<std::string> measurements = exported(SessionCsvExport::Measurements);
    EXPECT_EQ(measurements.front(), measurementExportHeader());
    // One RPP report, two estimates of it (the board's and the station's).
    EXPECT_EQ(2 * (measurements.size() - 1), estimates.size() - 1);
    // Not a sweep: the header and no reading.
    const std::vector<std::string> sweep = exported(SessionCsvExport::SweepReadings);
    EXPECT_EQ(sweep, std::vector<std::string>{std::string(kSweepReadingExportHeader)});

    EXPECT_EQ(sessionCsvExportFromName("estimates"), SessionCsvExport::Estimates);
    EXPECT_EQ(sessionCsvExportFromName("measurements"), SessionCsvExport::Measurements);
    EXPECT_EQ(sessionCsvExportFromName("sweep"), SessionCsvExport::SweepReadings);
    EXPECT_FALSE(sessionCsvExportFromName("frames"));
    EXPECT_EQ(sessionCsvRowsName(SessionCsvExport::Measurements), "RPP measurements");
}

TEST(SessionReader, AVersionOneFileReadsLikeTheRecordersOwn)
{
    // Version 1 kept one measurements row per antenna; the same session in
    // either layout reads back the same, row for row.
    SessionFixtureOptions options;
    options.durationS = 6.0;
    const auto current = record(options);
    options.schemaVersion = 1;
    const auto version1 = record(options);
    auto currentReader = openOrFail(current->path);
    auto version1Reader = openOrFail(version1->path);
    ASSERT_TRUE(currentReader && version1Reader);
    EXPECT_EQ(currentReader->schemaVersion(), session::kSchemaVersion);
    EXPECT_EQ(version1Reader->schemaVersion(), 1);

    Result<SessionSummary> currentSummary = currentReader->summary();
    Result<SessionSummary> version1Summary = version1Reader->summary();
    ASSERT_TRUE(currentSummary && version1Summary);
    EXPECT_EQ(version1Summary->frames, currentSummary->frames);
    EXPECT_EQ(version1Summary->estimates, currentSummary->estimates);
    EXPECT_EQ(version1Summary->measurements, currentSummary->measurements);
    EXPECT_EQ(version1Summary->measurements, version1->counts.measurements);

    const auto measurementLines = [](SessionReader &reader) {
        std::vector<std::string> lines;
        EXPECT_FALSE(reader.forEachMeasurement([&](const SessionMeasurement &row) {
            lines.push_back(formatMeasurementCsv(row));
            return true;
        }));
        return lines;
    };
    const std::vector<std::string> lines = measurementLines(*currentReader);
    ASSERT_EQ(static_cast<qint64>(lines.size()) * 4, current->counts.measurements);
    EXPECT_EQ(measurementLines(*version1Reader), lines);
}

TEST(SessionReaderCsv, FormatsTimesExactlyAndNumbersShortest)
{
    EXPECT_EQ(formatHostTimeS(1'750'000'000'123'456), "1750000000.123456");
    EXPECT_EQ(formatHostTimeS(1'750'000'000'500'000), "1750000000.5");
    EXPECT_EQ(formatHostTimeS(1'750'000'000'000'000), "1750000000");
    EXPECT_EQ(formatHostTimeS(1'000'001), "1.000001");
    EXPECT_EQ(formatHostTimeS(-1'500'000), "-1.5");

    SessionEstimate row;
    row.hostUs = 1'750'000'000'000'010;
    row.deviceUs = 1234;
    row.boardId = 3;
    row.neighbourId = 1;
    row.rangeM = 2.5;
    row.azDeg = 0.1;
    row.elDeg = -45.0;
    row.xM = 1.0 / 3.0;
    row.yM = 0.0;
    row.zM = -1.5;
    row.mask = 0b101101;
    row.status = "ok";
    row.source = "station";
    EXPECT_EQ(formatEstimateCsv(row),
              "1750000000.00001,1234,3,1,2.5,0.3333333333333333,0,-1.5,0.1,-45,101101,ok,station");
    row.xM = row.yM = row.zM = row.azDeg = row.elDeg = std::nullopt;
    row.rangeM = std::nullopt;
    row.status = "too_few_rows";
    row.mask = 0b11;
    EXPECT_EQ(formatEstimateCsv(row), "1750000000.00001,1234,3,1,,,,,,,110000,too_few_rows,station");
    const std::string empty = formatEstimateCsv(row);
    EXPECT_EQ(std::count(kEstimateExportHeader.begin(), kEstimateExportHeader.end(), ','),
              std::count(empty.begin(), empty.end(), ','));

    const std::string header = measurementExportHeader();
    EXPECT_EQ(header.substr(0, 60), "host_time_s,device_time_us,board_id,neighbour_id,range_m,a1_");
    EXPECT_NE(header.find(",phi4_deg,"), std::string::npos);
    SessionMeasurement m;
    m.antennas.resize(2);
    const std::string partial = formatMeasurementCsv(m);
    EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(partial.begin(), partial.end(), ','));
}

// ---- files that are not readable recordings ------------------------------

namespace {

struct BadFile {
    const char *name;
    std::function<void(const QString &path, const QString &good)> make;
    const char *expected; ///< in the error (after the path)
};

} // namespace

TEST(SessionReader, RefusesEveryFileThatIsNotAReadableRecordingNamingTheFileAndTheProblem)
{
    QTemporaryDir dir;
    const QString good = dir.filePath(QStringLiteral("good.db"));
    SessionFixtureOptions options;
    options.durationS = 8.0;
    ASSERT_EQ(writeSessionFixture(good, options), "");
    const QByteArray goodBytes = fileBytes(good);
    ASSERT_GT(goodBytes.size(), 64 * 1024);

    // The good file changed by one statement.
    const auto edited = [&](const char *statement) {
        return [&goodBytes, statement](const QString &path, const QString &) {
            writeBytes(path, goodBytes);
            execOnFile(path, {QString::fromLatin1(statement)});
        };
    };
    const std::vector<BadFile> cases{
        {"missing", [](const QString &, const QString &) {}, "no such file"},
        {"folder", [](const QString &path, const QString &) { QDir().mkpath(path); }, "is a folder"},
        {"empty", [](const QString &path, const QString &) { writeBytes(path, {}); }, "empty"},
        {"random-small", [](const QString &path, const QString &) { writeBytes(path, randomBytes(37, 1)); },
         "not an SQLite database"},
        {"random-large", [](const QString &path, const QString &) { writeBytes(path, randomBytes(300'000, 2)); },
         "not an SQLite database"},
        {"text",
         [](const QString &path, const QString &) {
             writeBytes(path, QByteArrayLiteral("host_time_s,board_id\n1,2\n"));
         },
         "not an SQLite database"},
        {"header-only", [&](const QString &path, const QString &) { writeBytes(path, goodBytes.left(16)); },
         "truncated"},
        {"truncated-header", [&](const QString &path, const QString &) { writeBytes(path, goodBytes.left(60)); },
         "truncated"},
        {"truncated-half",
         [&](const QString &path, const QString &) { writeBytes(path, goodBytes.left(goodBytes.size() / 2)); },
         "truncated"},
        {"truncated-one-page", [&](const QString &path, const QString &) { writeBytes(path, goodBytes.left(4096)); },
         "truncated"},
        {"truncated-last-byte",
         [&](const QString &path, const QString &) { writeBytes(path, goodBytes.left(goodBytes.size() - 1)); },
         "truncated"},
        {"foreign", [](const QString &path, const QString &) { writeForeignDatabase(path); },
         "not a ReLoki session recording: it lacks the tables"},
        {"no-tables",
         [](const QString &path, const QString &) { execOnFile(path, {QStringLiteral("PRAGMA user_version = 7")}); },
         "it has no tables"},
        {"newer-schema", edited("UPDATE meta SET value = '4' WHERE key = 'schema_version'"),
         "session schema version 4; this station reads versions 1 to 3"},
        // A version-1 reading of a newer file: its measurements is a view.
        {"older-version-newer-tables", edited("UPDATE meta SET value = '1' WHERE key = 'schema_version'"),
         "lacks the table measurements"},
        {"newer-schema-other-tables",
         [&](const QString &path, const QString &) {
             execOnFile(path, {QStringLiteral("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT)"),
                               QStringLiteral("INSERT INTO meta VALUES ('schema_version', '4')")});
         },
         "session schema version 4; this station reads versions 1 to 3"},
        {"version-not-a-number", edited("UPDATE meta SET value = 'one' WHERE key = 'schema_version'"),
         "schema_version 'one' is not a number"},
        {"no-version", edited("DELETE FROM meta WHERE key = 'schema_version'"), "no schema_version"},
        {"table-dropped", edited("DROP TABLE markers"), "lacks the table markers"},
        {"column-missing", edited("ALTER TABLE markers DROP COLUMN note"), "lacks the column markers.note"},
    };
    for (const BadFile &bad : cases) {
        const QString path = dir.filePath(QString::fromLatin1(bad.name) + QStringLiteral(".db"));
        bad.make(path, good);
        Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
        ASSERT_FALSE(reader) << bad.name;
        EXPECT_EQ(reader.error().rfind(path.toStdString() + ": ", 0), 0u) << bad.name << ": " << reader.error();
        EXPECT_NE(reader.error().find(bad.expected), std::string::npos) << bad.name << ": " << reader.error();
    }
}

TEST(SessionReader, DamageInsideTheFileIsAnErrorAndNeverACrash)
{
    QTemporaryDir dir;
    const QString good = dir.filePath(QStringLiteral("good.db"));
    SessionFixtureOptions options;
    options.durationS = 8.0;
    ASSERT_EQ(writeSessionFixture(good, options), "");
    const QByteArray goodBytes = fileBytes(good);

    // Pages overwritten with noise at several places: wherever it hits, the
    // file is refused, or a read reports the damage, or (noise inside a
    // frame's bytes) the frames no longer decode; nothing crashes.
    int reported = 0;
    for (int variant = 0; variant < 8; ++variant) {
        const qsizetype at = 4096 * (1 + variant * (goodBytes.size() / 4096 - 2) / 8);
        const QString path = dir.filePath(QStringLiteral("damaged-%1.db").arg(variant));
        ASSERT_TRUE(writeBytes(path, withNoise(goodBytes, at, 4096, 100u + static_cast<std::uint32_t>(variant))));
        Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
        if (!reader) {
            ++reported;
            EXPECT_EQ(reader.error().rfind(path.toStdString(), 0), 0u) << reader.error();
            continue;
        }
        const bool summaryFailed = !(*reader)->summary();
        const bool integrityFailed = (*reader)->checkIntegrity().has_value();
        bool readFailed = false;
        FramePosition after = FramePosition::before(0);
        for (int chunks = 0; chunks < 10'000; ++chunks) {
            Result<std::vector<SessionFrame>> frames = (*reader)->readFrames(after, 500);
            if (!frames) {
                readFailed = true;
                EXPECT_NE(frames.error().find("damaged or truncated"), std::string::npos) << frames.error();
                break;
            }
            if (frames->empty())
                break;
            after = frames->back().position();
        }
        const bool estimatesFailed =
            (*reader)->forEachEstimate([](const SessionEstimate &) { return true; }).has_value();
        if (summaryFailed || integrityFailed || readFailed || estimatesFailed)
            ++reported;
    }
    EXPECT_GE(reported, 6) << "quick_check finds damaged b-tree pages";
}

TEST(SessionReader, ReadsARecordingWhileItIsStillBeingWritten)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("live.db"));
    SessionFixtureOptions options;
    options.durationS = 3.0;
    options.closed = false;
    ASSERT_EQ(writeSessionFixture(path, options), "");
    // A writer holds the file open in WAL mode with an uncommitted batch.
    const QString connection = QStringLiteral("writer");
    {
        QSqlDatabase writer = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection);
        writer.setDatabaseName(path);
        ASSERT_TRUE(writer.open());
        QSqlQuery query(writer);
        ASSERT_TRUE(query.exec(QStringLiteral("PRAGMA journal_mode=WAL")));
        ASSERT_TRUE(writer.transaction());
        ASSERT_TRUE(
            query.exec(QStringLiteral("INSERT INTO markers (host_us, kind, note) VALUES (1, 'user', 'pending')")));

        auto reader = openOrFail(path);
        ASSERT_TRUE(reader);
        Result<SessionSummary> summary = reader->summary();
        ASSERT_TRUE(summary) << summary.error();
        EXPECT_EQ(summary->markers, 0) << "the open batch is not visible";
        EXPECT_FALSE(summary->complete());
        writer.rollback();
        query = QSqlQuery();
        writer.close();
    }
    QSqlDatabase::removeDatabase(connection);
}

TEST(SessionReader, AFileWithMoreBoardsThanARecordingHoldsIsRefusedNamingBoth)
{
    SessionFixtureOptions options;
    options.durationS = 2.0;
    auto recording = record(options);
    // 20,000 boards rows would make a replay build a board session each.
    ASSERT_EQ(execOnFile(recording->path,
                         {QStringLiteral("WITH RECURSIVE n(slot) AS (SELECT 3 UNION ALL SELECT slot + 1 FROM n"
                                         " WHERE slot < 19999) INSERT INTO boards (slot, link, first_host_us)"
                                         " SELECT slot, 'forged', 0 FROM n")}),
              "");
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(recording->path);
    ASSERT_FALSE(reader);
    EXPECT_NE(reader.error().find(recording->path.toStdString() + ": it has 20000 boards"), std::string::npos)
        << reader.error();
    EXPECT_NE(reader.error().find("at most " + std::to_string(session::kMaxBoards)), std::string::npos)
        << reader.error();

    // As many as the limit is a recording like any other.
    ASSERT_EQ(
        execOnFile(recording->path, {QStringLiteral("DELETE FROM boards WHERE slot >= %1").arg(session::kMaxBoards)}),
        "");
    EXPECT_TRUE(openOrFail(recording->path));
}

TEST(SessionReader, AFileLockedByAnotherProcessIsSaidToBeLockedByItNotDamaged)
{
    SessionFixtureOptions options;
    options.durationS = 2.0;
    auto recording = record(options);
    // As the recorder leaves a file it closed: a rollback journal, where a
    // writer's exclusive lock keeps readers out.
    ASSERT_EQ(execOnFile(recording->path, {QStringLiteral("PRAGMA journal_mode=DELETE")}), "");
    auto reader = openOrFail(recording->path);
    ASSERT_TRUE(reader);

    QProcess sqlite;
    sqlite.start(QStringLiteral("sqlite3"), {recording->path});
    if (!sqlite.waitForStarted(5'000))
        GTEST_SKIP() << "no sqlite3 program to hold the lock";
    sqlite.write("BEGIN EXCLUSIVE;\n");
    ASSERT_TRUE(waitFor([&] { return fileLockHolder(recording->path, "POSIX").has_value(); }, 5'000));

    Result<SessionSummary> summary = reader->summary();
    const std::string holder = QStringLiteral("locked by process %1 (sqlite3)").arg(sqlite.processId()).toStdString();
    sqlite.closeWriteChannel();
    sqlite.waitForFinished(5'000);
    ASSERT_FALSE(summary);
    EXPECT_NE(summary.error().find(recording->path.toStdString() + ": cannot read"), std::string::npos)
        << summary.error();
    EXPECT_NE(summary.error().find(holder), std::string::npos) << summary.error();
    EXPECT_EQ(summary.error().find("damaged"), std::string::npos) << summary.error();
}
