// Recording and replay from the station window, on a real X server (label
// gl) with the in-process simulated boards: Record/Stop and Add marker
// through the window's actions write a complete file; a write error (a
// full disk) or a folder that cannot be made is shown, stops the recording
// and leaves the live views running; a window started on that file replays
// the same neighbours into the table and the 3D view, and its replay bar
// pauses, seeks and steps one RPP at a time.

#include "Angles.h"
#include "MainWindow.h"
#include "Messages.h"
#include "NeighbourTable.h"
#include "NeighbourTableModel.h"
#include "PipelineHost.h"
#include "RecordingController.h"
#include "ReplayController.h"
#include "SceneView.h"
#include "SessionReader.h"
#include "SimLink.h"
#include "StationState.h"

#include <QAction>
#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QLabel>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QSlider>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

using namespace reloki;

namespace {

constexpr int kStartTimeoutMs = 20000;

int neighboursOf(const StationSnapshot &snapshot, int slot)
{
    int count = 0;
    for (const NeighbourView &view : snapshot.neighbours)
        count += view.slot == slot;
    return count;
}

std::set<std::pair<int, int>> neighbourKeys(const StationSnapshot &snapshot)
{
    std::set<std::pair<int, int>> keys;
    for (const NeighbourView &view : snapshot.neighbours)
        keys.insert({view.slot, view.neighbourId});
    return keys;
}

/// A window with its own state and pipeline, as station_main composes them:
/// the paper boards live, or the recording of `options.replayFile`.
struct Station {
    StationState state;
    PipelineHost pipeline{state};
    std::unique_ptr<MainWindow> window;

    explicit Station(const StationOptions &options = {}, const ParameterValues &replayOverrides = {})
    {
        pipeline.setReplayOverrides(replayOverrides);
        if (!options.replaying()) {
            sim::SimLinkSettings settings;
            for (std::uint16_t id : {3, 1, 2}) {
                settings.boardId = id;
                pipeline.addSimulatedBoard(settings);
            }
        }
        window = std::make_unique<MainWindow>(options, state, pipeline, SceneBackend::OpenGl);
        window->show();
    }
    ~Station()
    {
        window.reset();
        pipeline.shutdown();
    }
    RecordingController &recording() { return *window->recordingController(); }
};

/// The host times of every RPP report in the file, in replay order.
std::vector<qint64> rppTimes(const QString &path)
{
    std::vector<qint64> times;
    auto reader = SessionReader::open(path);
    if (!reader)
        return times;
    FramePosition after = FramePosition::before(0);
    for (;;) {
        auto frames = (*reader)->readFrames(after, 4096);
        if (!frames || frames->empty())
            break;
        for (const SessionFrame &frame : *frames) {
            if (frame.type == static_cast<std::uint8_t>(proto::MessageType::RppReport))
                times.push_back(frame.hostUs);
        }
        after = frames->back().position();
    }
    return times;
}

} // namespace

class TestStationRecording : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void recordsThroughTheWindowWithAMarker();
    void aFullDiskStopsTheRecordingAndTheLiveViewGoesOn();
    void aFolderThatCannotBeMadeIsShownAndNothingRecords();
    void replayShowsTheRecordedNeighbours();
    void replayPausesSeeksAndStepsOneRpp();
    void replayReestimatesBesideTheRecordedBoardEstimates();

private:
    QTemporaryDir m_dir;
    QString m_recorded; ///< the file the first case wrote, replayed by the last ones
};

void TestStationRecording::initTestCase()
{
    QString reason;
    QVERIFY2(SceneView::isSupported(&reason), qPrintable(reason));
    QVERIFY(m_dir.isValid());
}

void TestStationRecording::recordsThroughTheWindowWithAMarker()
{
    Station station;
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY_WITH_TIMEOUT(neighboursOf(window.lastSnapshot(), 0) == 2, kStartTimeoutMs);

    RecordingController &recording = station.recording();
    const QString folder = m_dir.filePath(QStringLiteral("sessions"));
    recording.setFolder(folder);
    QCOMPARE(recording.folder(), folder);
    QCOMPARE(recording.recordAction()->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_R));
    QCOMPARE(recording.markerAction()->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_M));
    QVERIFY(!recording.markerAction()->isEnabled());

    QSignalSpy stopped(&recording, &RecordingController::stopped);
    // The largest size the indicator shows while recording, in bytes.
    double largestShownBytes = 0.0;
    QTimer watchIndicator;
    connect(&watchIndicator, &QTimer::timeout, this, [&recording, &largestShownBytes] {
        const QRegularExpressionMatch shown =
            QRegularExpression(QStringLiteral("(\\d+(?:\\.\\d)?) ([kM])B$")).match(recording.indicator()->text());
        if (shown.hasMatch())
            largestShownBytes =
                std::max(largestShownBytes,
                         shown.captured(1).toDouble() * (shown.captured(2) == QLatin1String("M") ? 1048576.0 : 1024.0));
    });
    watchIndicator.start(20);
    recording.recordAction()->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(recording.isRecording(), kStartTimeoutMs);
    QVERIFY2(recording.path().startsWith(folder + QLatin1Char('/')), qPrintable(recording.path()));
    QVERIFY2(QFileInfo(recording.path()).fileName().startsWith(QStringLiteral("reloki-")),
             qPrintable(recording.path()));
    QVERIFY(recording.indicator()->isVisible());
    QVERIFY(recording.markerAction()->isEnabled());

    QTest::qWait(1000);
    recording.setNotePrompt([] { return std::optional<QString>(QStringLiteral("turned the board by 90 deg")); });
    recording.markerAction()->trigger();
    QTest::qWait(1000);
    // The indicator shows the file, its duration and its size on disk.
    QTRY_VERIFY_WITH_TIMEOUT(recording.lastStats().framesWritten > 0, 10000);
    const QRegularExpression size(QStringLiteral("\\d+(\\.\\d)? [kM]B"));
    QTRY_VERIFY2_WITH_TIMEOUT(recording.indicator()->text().contains(size), qPrintable(recording.indicator()->text()),
                              10000);
    QVERIFY2(recording.indicator()->text().contains(QFileInfo(recording.path()).fileName()),
             qPrintable(recording.indicator()->text()));

    recording.recordAction()->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(stopped.count(), 1, 10000);
    QVERIFY2(stopped.at(0).at(1).toString().isEmpty(), qPrintable(stopped.at(0).at(1).toString()));
    QVERIFY(!recording.isRecording());
    QVERIFY(!recording.indicator()->isVisible());
    m_recorded = recording.path();
    watchIndicator.stop();
    // What the indicator and the status bar say is the file's real size:
    // never more than the closed file (a write-ahead log's reused pages are
    // not the file), and once closed exactly it.
    const qint64 fileBytes = QFileInfo(m_recorded).size();
    QCOMPARE(recording.lastStats().bytesOnDisk, fileBytes);
    QVERIFY2(largestShownBytes > 0.0 && largestShownBytes <= double(fileBytes) * 1.05 + 1024.0,
             qPrintable(QStringLiteral("shown %1 bytes, the file has %2").arg(largestShownBytes).arg(fileBytes)));
    const QString closedSize = fileBytes < 1048576
                                   ? QStringLiteral("%1 kB").arg(double(fileBytes) / 1024.0, 0, 'f', 0)
                                   : QStringLiteral("%1 MB").arg(double(fileBytes) / 1048576.0, 0, 'f', 1);
    QVERIFY2(window.statusBar()->currentMessage().contains(closedSize),
             qPrintable(window.statusBar()->currentMessage()));

    auto reader = SessionReader::open(m_recorded);
    QVERIFY2(reader, reader ? "" : reader.error().c_str());
    const auto summary = (*reader)->summary();
    QVERIFY(summary);
    QVERIFY(summary->complete());
    QCOMPARE(summary->stopReason, QStringLiteral("user"));
    QCOMPARE(int(summary->boards.size()), 3);
    QVERIFY(summary->frames > 0);
    QVERIFY(summary->framesByType.count("rpp_report") == 1 && summary->framesByType.at("rpp_report") > 0);
    QVERIFY(summary->estimatesBySource.count("board") == 1 && summary->estimatesBySource.at("board") > 0);
    QVERIFY(summary->estimatesBySource.count("station") == 1 && summary->estimatesBySource.at("station") > 0);
    QCOMPARE(summary->markers, 1);
    std::vector<SessionMarker> markers;
    QVERIFY(!(*reader)->forEachMarker([&markers](const SessionMarker &marker) {
        markers.push_back(marker);
        return true;
    }));
    QCOMPARE(int(markers.size()), 1);
    QCOMPARE(markers[0].kind, std::string("user"));
    QCOMPARE(markers[0].note, std::string("turned the board by 90 deg"));
}

void TestStationRecording::aFullDiskStopsTheRecordingAndTheLiveViewGoesOn()
{
    Station station;
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY_WITH_TIMEOUT(neighboursOf(window.lastSnapshot(), 0) == 2, kStartTimeoutMs);

    RecordingController &recording = station.recording();
    recording.setFolder(m_dir.filePath(QStringLiteral("full")));
    RecorderOptions small;
    small.maxPageCount = 48; // 192 KiB: a small disk that fills in seconds
    recording.setRecorderOptions(small);
    QSignalSpy stopped(&recording, &RecordingController::stopped);
    recording.recordAction()->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(recording.isRecording(), kStartTimeoutMs);
    QTRY_COMPARE_WITH_TIMEOUT(stopped.count(), 1, 60000);

    const QString error = stopped.at(0).at(1).toString();
    QVERIFY(!error.isEmpty());
    QVERIFY2(error.contains(QFileInfo(recording.path()).fileName()), qPrintable(error));
    QVERIFY(!recording.isRecording());
    QVERIFY(!recording.indicator()->isVisible());
    QVERIFY(recording.recordAction()->isEnabled());
    QVERIFY2(window.statusBar()->currentMessage().contains(QStringLiteral("Recording stopped")),
             qPrintable(window.statusBar()->currentMessage()));
    // The log panel has it too (from the state the views read), in the
    // first snapshot taken after the stop: waited for, not looked for in
    // the one at hand.
    auto logged = [&window] {
        for (const StationLogEntry &entry : window.lastSnapshot().logs) {
            if (entry.severity == proto::Severity::Error && entry.text.contains(QStringLiteral("recording")))
                return true;
        }
        return false;
    };
    QTRY_VERIFY_WITH_TIMEOUT(logged(), 10000);

    // The live view goes on, and what was written still opens.
    const qint64 before = window.lastSnapshot().takenHostUs;
    QTRY_VERIFY_WITH_TIMEOUT(window.lastSnapshot().takenHostUs > before + 500'000, 10000);
    QCOMPARE(neighboursOf(window.lastSnapshot(), 0), 2);
    auto reader = SessionReader::open(recording.path());
    QVERIFY2(reader, reader ? "" : reader.error().c_str());
    const auto summary = (*reader)->summary();
    QVERIFY(summary);
    QVERIFY(summary->frames > 0);
}

void TestStationRecording::aFolderThatCannotBeMadeIsShownAndNothingRecords()
{
    Station station;
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY_WITH_TIMEOUT(neighboursOf(window.lastSnapshot(), 0) == 2, kStartTimeoutMs);

    // A regular file where the folder should be: no folder can be made under it.
    QFile blocker(m_dir.filePath(QStringLiteral("blocker")));
    QVERIFY(blocker.open(QIODevice::WriteOnly));
    blocker.close();
    RecordingController &recording = station.recording();
    const QString folder = blocker.fileName() + QStringLiteral("/sessions");
    recording.setFolder(folder);
    QSignalSpy stopped(&recording, &RecordingController::stopped);
    recording.recordAction()->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(stopped.count(), 1, 10000);
    QVERIFY2(stopped.at(0).at(1).toString().contains(folder), qPrintable(stopped.at(0).at(1).toString()));
    QVERIFY(!recording.isRecording());
    QVERIFY(recording.recordAction()->isEnabled());
    QVERIFY2(window.statusBar()->currentMessage().contains(folder), qPrintable(window.statusBar()->currentMessage()));
    QCOMPARE(neighboursOf(window.lastSnapshot(), 0), 2);
}

void TestStationRecording::replayShowsTheRecordedNeighbours()
{
    QVERIFY2(!m_recorded.isEmpty(), "the recording case did not run");
    std::set<std::pair<int, int>> recordedKeys;
    {
        auto reader = SessionReader::open(m_recorded);
        QVERIFY(reader);
        QVERIFY(!(*reader)->forEachEstimate(
            [&recordedKeys](const SessionEstimate &estimate) {
                recordedKeys.insert({estimate.slot, estimate.neighbourId});
                return true;
            },
            std::string("station")));
    }

    StationOptions options;
    options.replayFile = m_recorded;
    Station station(options);
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ReplayController *replay = window.replayController();
    QVERIFY(replay);
    QTRY_VERIFY_WITH_TIMEOUT(replay->isOpen(), kStartTimeoutMs);
    QVERIFY(window.windowTitle().contains(QStringLiteral("replay of %1").arg(QFileInfo(m_recorded).fileName())));
    QVERIFY2(window.connectionStatusText().contains(QStringLiteral("Replay of %1").arg(m_recorded)),
             qPrintable(window.connectionStatusText()));
    QVERIFY(!station.recording().recordAction()->isEnabled());

    // Every neighbour the live station estimated comes back, in the table
    // and in the 3D view of board 3 (slot 0).
    QTRY_VERIFY_WITH_TIMEOUT(neighbourKeys(window.lastSnapshot()) == recordedKeys, kStartTimeoutMs);
    QTRY_VERIFY_WITH_TIMEOUT(window.sceneView()->neighbourPosition(0, 1).has_value() &&
                                 window.sceneView()->neighbourPosition(0, 2).has_value(),
                             10000);
    auto *table = window.findChild<NeighbourTable *>(QStringLiteral("neighbourTable"));
    QVERIFY(table);
    for (const auto &[slot, id] : recordedKeys)
        QVERIFY(table->model()->rowOf(NeighbourKey{slot, static_cast<std::uint16_t>(id)}) >= 0);
}

void TestStationRecording::replayPausesSeeksAndStepsOneRpp()
{
    QVERIFY2(!m_recorded.isEmpty(), "the recording case did not run");
    const std::vector<qint64> rpps = rppTimes(m_recorded);
    QVERIFY(rpps.size() > 10);

    StationOptions options;
    options.replayFile = m_recorded;
    Station station(options);
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ReplayController &replay = *window.replayController();
    QTRY_VERIFY_WITH_TIMEOUT(replay.isOpen() && replay.isPlaying(), kStartTimeoutMs);
    QCOMPARE(replay.playAction()->shortcut(), QKeySequence(Qt::Key_Space));

    // Pause: the position stays.
    replay.playAction()->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(!replay.isPlaying(), 10000);
    QTest::qWait(300);
    const qint64 paused = replay.positionUs();
    QTest::qWait(700);
    QCOMPARE(replay.positionUs(), paused);

    // Seek with the slider: the position goes exactly there. The target is
    // far from where the pause left it (a slow machine may have played past
    // the middle), and the wait is for the seek's own report.
    const qint64 spanUs = replay.endUs() - replay.startUs();
    const bool pausedEarly = paused - replay.startUs() < spanUs / 2;
    const int targetMs = static_cast<int>((pausedEarly ? spanUs * 3 / 4 : spanUs / 4) / 1000);
    const qint64 target = replay.startUs() + qint64(targetMs) * 1000;
    QSignalSpy seeked(&replay, &ReplayController::positionChanged);
    replay.slider()->setValue(targetMs);
    QTRY_VERIFY_WITH_TIMEOUT(
        std::any_of(seeked.begin(), seeked.end(),
                    [target](const QList<QVariant> &args) { return args.at(0).toLongLong() == target; }),
        10000);
    QCOMPARE(replay.positionUs(), target);
    QVERIFY(!replay.isPlaying());

    // Step: up to the next RPP report, each time one more, and paused.
    QSignalSpy moved(&replay, &ReplayController::positionChanged);
    qint64 previous = replay.positionUs();
    for (int step = 0; step < 3; ++step) {
        moved.clear();
        replay.stepAction()->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(replay.positionUs() > previous, 10000);
        const qint64 now = replay.positionUs();
        QVERIFY2(std::find(rpps.begin(), rpps.end(), now) != rpps.end(), "a step ends on an RPP report");
        for (const qint64 t : rpps)
            QVERIFY2(!(t > previous && t < now), "a step skipped an RPP report");
        QVERIFY(!replay.isPlaying());
        previous = now;
    }

    // The speed keys walk the choices; max is the last one.
    replay.speedCombo()->setCurrentIndex(replay.speedCombo()->count() - 1);
    QCOMPARE(replay.speedCombo()->currentText(), QStringLiteral("max"));
    replay.changeSpeed(-100);
    QCOMPARE(replay.speedCombo()->currentText(), QStringLiteral("0.1x"));
}

void TestStationRecording::replayReestimatesBesideTheRecordedBoardEstimates()
{
    QVERIFY2(!m_recorded.isEmpty(), "the recording case did not run");
    // The recorded boards masked with their own threshold (165 deg); the
    // station re-estimates with 100 deg, so rows between the two are used
    // by the board and masked by the station: the views show both.
    StationOptions options;
    options.replayFile = m_recorded;
    Station station(options, ParameterValues{{"pdoa.threshold_deg", 100.0}});
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY_WITH_TIMEOUT(window.replayController()->isOpen(), kStartTimeoutMs);
    bool sawDisagreement = false;
    bool sawMaskedBetween = false;
    const auto countSamples = [&] {
        for (const NeighbourView &view : window.lastSnapshot().neighbours) {
            const NeighbourSample &sample = view.latest;
            sawDisagreement |= sample.boardDisagrees();
            for (const PairRow &row : sample.station.rows) {
                const double magnitude = std::abs(row.phaseDifferenceRad);
                sawMaskedBetween |= row.state == RowState::MaskedThreshold && magnitude > degToRad(100.0) &&
                                    magnitude <= degToRad(165.0);
            }
        }
        return sawDisagreement && sawMaskedBetween;
    };
    QTRY_VERIFY_WITH_TIMEOUT(countSamples(), kStartTimeoutMs);
}

QTEST_MAIN(TestStationRecording)
#include "test_station_recording.moc"
