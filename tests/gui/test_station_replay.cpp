// The replay window driven by its keys and mouse on a real X server (label
// gl): after a seek back (Shift+Left), forward (Shift+Right) and a Clear,
// the phase and range charts and the rate legend show the recording at the
// replay position, as the tables do; the recording's markers are drawn on
// the replay bar's timeline, tell their name when hovered, seek there when
// clicked and are listed in the log; a board whose board_info the
// recording holds only in its table is still that board.

#include "Angles.h"
#include "BoardSession.h"
#include "MainWindow.h"
#include "LogPanel.h"
#include "PairPhaseChart.h"
#include "PipelineHost.h"
#include "RangeRateChart.h"
#include "ReplayController.h"
#include "SceneView.h"
#include "SessionFixture.h"
#include "SessionReader.h"
#include "StationState.h"

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QHelpEvent>
#include <QImage>
#include <QLabel>
#include <QSlider>
#include <QStyle>
#include <QStyleOptionSlider>
#include <QTemporaryDir>
#include <QTest>
#include <QToolTip>

#include <cmath>
#include <memory>

using namespace reloki;

namespace {

constexpr int kTimeoutMs = 20000;

/// A window on a recording, composed as station_main composes it.
struct ReplayStation {
    StationState state;
    PipelineHost pipeline{state};
    std::unique_ptr<MainWindow> window;

    explicit ReplayStation(const QString &path)
    {
        StationOptions options;
        options.replayFile = path;
        window = std::make_unique<MainWindow>(options, state, pipeline, SceneBackend::OpenGl);
        window->resize(1600, 1000);
        window->show();
    }
    ~ReplayStation()
    {
        window.reset();
        pipeline.shutdown();
    }
    ReplayController &replay() { return *window->replayController(); }
    /// A key pressed where the user's focus is (the 3D view, clicked).
    void press(int key, Qt::KeyboardModifiers modifiers = Qt::NoModifier)
    {
        QWidget *focus = QApplication::focusWidget();
        QTest::keyClick(focus ? focus : window.get(), static_cast<Qt::Key>(key), modifiers);
    }
};

/// The selected neighbour's view in the window's last snapshot.
const NeighbourView *selectedView(MainWindow &window)
{
    const auto &key = window.selection().selected();
    if (!key)
        return nullptr;
    for (const NeighbourView &view : window.lastSnapshot().neighbours)
        if (view.slot == key->slot && view.neighbourId == key->neighbourId)
            return &view;
    return nullptr;
}

double seconds(qint64 us) { return double(us) / 1e6; }

/// Where a plain slider would put its handle's centre for `value`.
int handleCentreX(const QSlider &slider, int value)
{
    QStyleOptionSlider option;
    option.initFrom(&slider);
    option.orientation = slider.orientation();
    option.minimum = slider.minimum();
    option.maximum = slider.maximum();
    option.sliderPosition = value;
    option.sliderValue = value;
    option.subControls = QStyle::SC_All;
    return slider.style()->subControlRect(QStyle::CC_Slider, &option, QStyle::SC_SliderHandle, &slider).center().x();
}

/// A column within `radius` of `x` drawn unlike the groove 24 px to its
/// left (where nothing is drawn over it), or -1.
int drawnColumnNear(QSlider &slider, int x, int radius = 6)
{
    const QImage image = slider.grab().toImage();
    const int reference = x - 24;
    for (int column = x - radius; column <= x + radius; ++column)
        for (int y = 0; y < image.height(); ++y)
            if (column >= 0 && column < image.width() && reference >= 0 &&
                image.pixel(column, y) != image.pixel(reference, y))
                return column;
    return -1;
}

bool logHas(MainWindow &window, const QString &text)
{
    const auto *log = window.findChild<LogPanel *>(QStringLiteral("logPanel"));
    return log && log->shownLines().join(QLatin1Char('\n')).contains(text);
}

QString logText(MainWindow &window)
{
    const auto *log = window.findChild<LogPanel *>(QStringLiteral("logPanel"));
    return log ? log->shownLines().join(QLatin1Char('\n')) : QStringLiteral("no log panel");
}

} // namespace

class TestStationReplay : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void chartsFollowASeekBackForwardAndAClear();
    void aReplayedBoardKeepsTheRecordedIdentityWhilePausedAndAfterASeek();
    void markersAreOnTheTimelineNamedWhenHoveredSoughtWhenClickedAndLogged();
    void aBoardInfoOnlyInItsTableStillNamesTheBoard();

private:
    QTemporaryDir m_dir;
    QString m_session;
};

void TestStationReplay::initTestCase()
{
    QString reason;
    QVERIFY2(SceneView::isSupported(&reason), qPrintable(reason));
    QVERIFY(m_dir.isValid());
    m_session = m_dir.filePath(QStringLiteral("paper.db"));
    test::SessionFixtureOptions fixture;
    fixture.durationS = 40.0;
    fixture.boards = {3};
    fixture.userMarkers = {{8.0, "board turned"}, {30.0, "walked away"}};
    const std::string error = test::writeSessionFixture(m_session, fixture);
    QVERIFY2(error.empty(), error.c_str());
}

void TestStationReplay::chartsFollowASeekBackForwardAndAClear()
{
    ReplayStation station(m_session);
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ReplayController &replay = station.replay();
    QTRY_VERIFY_WITH_TIMEOUT(replay.isOpen() && replay.isPlaying(), kTimeoutMs);
    auto *phases = window.findChild<PairPhaseChart *>(QStringLiteral("pairPhaseChart"));
    auto *rangeRate = window.findChild<RangeRateChart *>(QStringLiteral("rangeRateChart"));
    auto *phaseLegend = window.findChild<QAbstractButton *>(QStringLiteral("pairPhaseLegend0"));
    auto *rangeValue = window.findChild<QLabel *>(QStringLiteral("rangeValue"));
    QVERIFY(phases && rangeRate && phaseLegend && rangeValue);
    // The replay keys are the window's: it has to be the active one.
    window.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&window));

    // Play fast to 25 s in, then pause (Space).
    replay.speedCombo()->setCurrentIndex(replay.speedCombo()->findText(QStringLiteral("5x")));
    QTRY_VERIFY_WITH_TIMEOUT(replay.positionUs() - replay.startUs() > 25'000'000, kTimeoutMs);
    station.press(Qt::Key_Space);
    QTRY_VERIFY_WITH_TIMEOUT(!replay.isPlaying(), kTimeoutMs);
    QVERIFY2(replay.positionUs() < replay.endUs() - 11'000'000, "paused before the end");
    replay.speedCombo()->setCurrentIndex(replay.speedCombo()->findText(QStringLiteral("1x")));

    // What every view shows of the selected neighbour, paused: the phase
    // legend and the range label are those of the table's latest sample,
    // and the rate is the recording's (the boards report at 10 Hz).
    const auto showsThePosition = [&](const char *when, bool rated = true) -> bool {
        QTest::qWait(300); // a few refreshes
        const NeighbourView *view = selectedView(window);
        if (!view) {
            qWarning("%s: no neighbour selected", when);
            return false;
        }
        const NeighbourSample &latest = view->latest;
        const double phase = latest.station.rows[0].phaseDifferenceRad;
        const QString phaseText =
            std::isfinite(phase) ? QString::asprintf("%+7.1f\u00b0", radToDeg(phase)) : QStringLiteral("\u2014");
        const QString rangeText = QStringLiteral("%1 m").arg(latest.rangeM, 0, 'f', 2);
        const qint64 behindUs = replay.positionUs() - latest.hostTimeUs;
        const bool ok = phaseLegend->text().contains(phaseText) && rangeValue->text() == rangeText &&
                        (!rated || (view->rateHz > 5.0 && view->rateHz < 15.0)) && behindUs >= 0 &&
                        behindUs < 1'000'000;
        if (!ok)
            qWarning("%s at %.2f s: legend '%s' (table %s), range '%s' (table %s), rate %.1f Hz, latest %.2f s", when,
                     seconds(replay.positionUs() - replay.startUs()), qPrintable(phaseLegend->text()),
                     qPrintable(phaseText), qPrintable(rangeValue->text()), qPrintable(rangeText), view->rateHz,
                     seconds(latest.hostTimeUs - replay.startUs()));
        return ok;
    };
    QVERIFY(showsThePosition("paused"));

    // Back 10 s (Shift+Left), play 2 s, pause: the charts are there too.
    const qint64 pausedAt = replay.positionUs();
    const NeighbourKey key = *window.selection().selected();
    const std::size_t ratesPaused = rangeRate->bufferedRateCount(key);
    station.press(Qt::Key_Left, Qt::ShiftModifier);
    QTRY_VERIFY_WITH_TIMEOUT(replay.positionUs() < pausedAt - 9'000'000, kTimeoutMs);
    // The replay's position moves at once, the charts at the next refresh:
    // counted once the rates of the last 10 s are gone.
    QTRY_VERIFY_WITH_TIMEOUT(rangeRate->bufferedRateCount(key) < ratesPaused, kTimeoutMs);
    const std::size_t ratesBefore = rangeRate->bufferedRateCount(key);
    station.press(Qt::Key_Space);
    QTRY_VERIFY_WITH_TIMEOUT(replay.isPlaying(), kTimeoutMs);
    QTest::qWait(2000);
    station.press(Qt::Key_Space);
    QTRY_VERIFY_WITH_TIMEOUT(!replay.isPlaying(), kTimeoutMs);
    QVERIFY(showsThePosition("after a seek back"));
    QVERIFY2(rangeRate->bufferedRateCount(key) > ratesBefore, "the rate trace goes on after the seek back");
    const auto [phaseMin, phaseMax] = phases->timeRange();
    QVERIFY(phaseMax > phaseMin);

    // Clear, then play: both charts fill again at once.
    window.findChild<QAbstractButton *>(QStringLiteral("pairPhaseClear"))->click();
    window.findChild<QAbstractButton *>(QStringLiteral("rangeRateClear"))->click();
    QCOMPARE(phases->bufferedSampleCount(), std::size_t(0));
    station.press(Qt::Key_Space);
    QTRY_VERIFY_WITH_TIMEOUT(phases->bufferedSampleCount() > 3 && rangeRate->bufferedRangeCount() > 3, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(!phases->drawnPoints(0).isEmpty() && !rangeRate->drawnRangePoints().isEmpty(), 5000);

    // Forward 10 s (Shift+Right), paused: the views follow again.
    station.press(Qt::Key_Space);
    QTRY_VERIFY_WITH_TIMEOUT(!replay.isPlaying(), kTimeoutMs);
    const qint64 before = replay.positionUs();
    station.press(Qt::Key_Right, Qt::ShiftModifier);
    QTRY_VERIFY_WITH_TIMEOUT(replay.positionUs() > before + 9'000'000, kTimeoutMs);
    station.press(Qt::Key_Space);
    QTRY_VERIFY_WITH_TIMEOUT(replay.isPlaying(), kTimeoutMs);
    QTest::qWait(1500);
    station.press(Qt::Key_Space);
    QTRY_VERIFY_WITH_TIMEOUT(!replay.isPlaying(), kTimeoutMs);
    QVERIFY(showsThePosition("after a seek forward", false));

    // Looped from the end back to the start: the views start again too.
    replay.loopAction()->setChecked(true);
    replay.seek(replay.endUs() - 1'500'000);
    station.press(Qt::Key_Space);
    QTRY_VERIFY_WITH_TIMEOUT(replay.isPlaying() && replay.positionUs() - replay.startUs() > 1'000'000 &&
                                 replay.positionUs() < replay.endUs() - 30'000'000,
                             kTimeoutMs);
    station.press(Qt::Key_Space);
    QTRY_VERIFY_WITH_TIMEOUT(!replay.isPlaying(), kTimeoutMs);
    QVERIFY(showsThePosition("after a loop", false));
}

void TestStationReplay::aReplayedBoardKeepsTheRecordedIdentityWhilePausedAndAfterASeek()
{
    ReplayStation station(m_session);
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    window.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&window));
    ReplayController &replay = station.replay();
    QTRY_VERIFY_WITH_TIMEOUT(replay.isOpen() && replay.isPlaying(), kTimeoutMs);
    // Board 3 as the recording holds it, replaying, while it plays, paused
    // past the time a live board would look stale, and after a seek back.
    const auto showsBoard3 = [&](const char *when) -> bool {
        const std::vector<BoardView> &boards = window.lastSnapshot().boards;
        const bool ok = boards.size() == 1 && boards[0].info && boards[0].info->boardId == 3 &&
                        boardStateName(boards[0].state) == QStringLiteral("replaying") &&
                        window.connectionStatusText().contains(QStringLiteral("1 board(s) replaying"));
        if (!ok)
            qWarning("%s: %s, board %s, status '%s'", when,
                     boards.empty() ? "no board" : qPrintable(boardStateName(boards[0].state)),
                     boards.empty() || !boards[0].info ? "-" : qPrintable(QString::number(boards[0].info->boardId)),
                     qPrintable(window.connectionStatusText()));
        return ok;
    };
    QTRY_VERIFY_WITH_TIMEOUT(showsBoard3("playing"), kTimeoutMs);
    QTRY_VERIFY_WITH_TIMEOUT(replay.positionUs() - replay.startUs() > 12'000'000, kTimeoutMs);
    station.press(Qt::Key_Space);
    QTRY_VERIFY_WITH_TIMEOUT(!replay.isPlaying(), kTimeoutMs);
    QTest::qWait(3500);
    QVERIFY(showsBoard3("paused"));
    station.press(Qt::Key_Left, Qt::ShiftModifier);
    QTest::qWait(3500);
    QVERIFY(showsBoard3("paused after a seek back"));
}

void TestStationReplay::markersAreOnTheTimelineNamedWhenHoveredSoughtWhenClickedAndLogged()
{
    // The two user markers as the file holds them.
    std::vector<SessionMarker> markers;
    {
        auto reader = SessionReader::open(m_session);
        QVERIFY(reader);
        QVERIFY(!(*reader)->forEachMarker([&](const SessionMarker &marker) {
            markers.push_back(marker);
            return true;
        }));
    }
    QCOMPARE(markers.size(), std::size_t(2));

    ReplayStation station(m_session);
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ReplayController &replay = station.replay();
    QTRY_VERIFY_WITH_TIMEOUT(replay.isOpen() && replay.isPlaying(), kTimeoutMs);
    // On opening, the log says what the recording holds.
    QTRY_VERIFY2_WITH_TIMEOUT(logHas(window, QStringLiteral("2 markers")), qPrintable(logText(window)), kTimeoutMs);

    // Played past the first: the log names it as the replay passes it.
    replay.speedCombo()->setCurrentIndex(replay.speedCombo()->findText(QStringLiteral("5x")));
    QTRY_VERIFY_WITH_TIMEOUT(replay.positionUs() > markers[0].hostUs + 500'000, kTimeoutMs);
    QTRY_VERIFY2_WITH_TIMEOUT(logHas(window, QStringLiteral("board turned")), qPrintable(logText(window)), 5000);
    QVERIFY2(!logHas(window, QStringLiteral("walked away")), "a marker not yet passed is not logged as passed");
    replay.togglePlaying();
    QTRY_VERIFY_WITH_TIMEOUT(!replay.isPlaying(), kTimeoutMs);
    replay.seek(replay.startUs() + 2'000'000); // the handle well left of both markers
    QTRY_VERIFY_WITH_TIMEOUT(replay.positionUs() == replay.startUs() + 2'000'000, kTimeoutMs);
    QTest::qWait(200);

    // Each marker is drawn where the slider puts its time.
    QSlider &slider = *replay.slider();
    std::vector<int> drawnAt;
    for (const SessionMarker &marker : markers) {
        const int value = static_cast<int>((marker.hostUs - replay.startUs()) / 1000);
        const int x = drawnColumnNear(slider, handleCentreX(slider, value));
        QVERIFY2(x >= 0, qPrintable(QStringLiteral("nothing drawn on the timeline at the marker '%1'")
                                        .arg(QString::fromStdString(marker.note))));
        drawnAt.push_back(x);
    }
    const int y = slider.height() / 2;

    // Hovering one tells its name and time.
    QHelpEvent hover(QEvent::ToolTip, QPoint(drawnAt[1], y), slider.mapToGlobal(QPoint(drawnAt[1], y)));
    QApplication::sendEvent(&slider, &hover);
    QTRY_VERIFY2_WITH_TIMEOUT(QToolTip::text().contains(QStringLiteral("walked away")), qPrintable(QToolTip::text()),
                              2000);
    const QString time = QString::number(seconds(markers[1].hostUs - replay.startUs()), 'f', 1);
    QVERIFY2(QToolTip::text().contains(time + QStringLiteral(" s")), qPrintable(QToolTip::text()));
    QToolTip::hideText();

    // Clicking one seeks there, and the log names it.
    QTest::mouseClick(&slider, Qt::LeftButton, Qt::NoModifier, QPoint(drawnAt[1], y));
    QTRY_VERIFY2_WITH_TIMEOUT(std::abs(replay.positionUs() - markers[1].hostUs) < 100'000,
                              qPrintable(QStringLiteral("at %1 s, the marker at %2 s")
                                             .arg(seconds(replay.positionUs() - replay.startUs()))
                                             .arg(seconds(markers[1].hostUs - replay.startUs()))),
                              kTimeoutMs);
    QVERIFY(!replay.isPlaying());
    QTRY_VERIFY2_WITH_TIMEOUT(logHas(window, QStringLiteral("walked away")), qPrintable(logText(window)), 5000);
    QTest::mouseClick(&slider, Qt::LeftButton, Qt::NoModifier, QPoint(drawnAt[0], y));
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(replay.positionUs() - markers[0].hostUs) < 100'000, kTimeoutMs);
}

void TestStationReplay::aBoardInfoOnlyInItsTableStillNamesTheBoard()
{
    // A recording started after the board's handshake: its board_info is
    // a row of the file, never a frame.
    const QString path = m_dir.filePath(QStringLiteral("started-late.db"));
    test::SessionFixtureOptions fixture;
    fixture.durationS = 10.0;
    fixture.boards = {3};
    fixture.boardInfoFrames = false;
    test::SessionFixtureCounts counts;
    const std::string error = test::writeSessionFixture(path, fixture, &counts);
    QVERIFY2(error.empty(), error.c_str());
    QCOMPARE(counts.framesByType.count("board_info"), std::size_t(0));

    ReplayStation station(path);
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ReplayController &replay = station.replay();
    QTRY_VERIFY_WITH_TIMEOUT(replay.isOpen(), kTimeoutMs);
    const auto showsBoard3 = [&]() -> bool {
        const std::vector<BoardView> &boards = window.lastSnapshot().boards;
        if (boards.size() != 1 || !boards[0].info) {
            qWarning("%s", boards.empty() ? "no board" : qPrintable(boardStateName(boards[0].state)));
            return false;
        }
        const proto::BoardInfo &info = *boards[0].info;
        return info.boardId == 3 && info.arrayKind == proto::ArrayKindCode::Rta &&
               info.antennaPositionsMm != decltype(info.antennaPositionsMm){} &&
               boardStateName(boards[0].state) == QStringLiteral("replaying") &&
               window.connectionStatusText().contains(QStringLiteral("1 board(s) replaying"));
    };
    QTRY_VERIFY_WITH_TIMEOUT(showsBoard3(), kTimeoutMs);
    // Paused past the time a live board would look stale, and after a seek.
    QTRY_VERIFY_WITH_TIMEOUT(replay.positionUs() - replay.startUs() > 2'000'000, kTimeoutMs);
    replay.togglePlaying();
    QTRY_VERIFY_WITH_TIMEOUT(!replay.isPlaying(), kTimeoutMs);
    QTest::qWait(3500);
    QVERIFY(showsBoard3());
    replay.seek(replay.startUs() + 1'000'000);
    QTest::qWait(3500);
    QVERIFY(showsBoard3());
}

QTEST_MAIN(TestStationReplay)
#include "test_station_replay.moc"
