// The replay window driven by its keys on a real X server (label gl): after
// a seek back (Shift+Left), forward (Shift+Right) and a Clear, the phase and
// range charts and the rate legend show the recording at the replay
// position, as the tables do.

#include "Angles.h"
#include "BoardSession.h"
#include "MainWindow.h"
#include "PairPhaseChart.h"
#include "PipelineHost.h"
#include "RangeRateChart.h"
#include "ReplayController.h"
#include "SceneView.h"
#include "SessionFixture.h"
#include "StationState.h"

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QTemporaryDir>
#include <QTest>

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

} // namespace

class TestStationReplay : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void chartsFollowASeekBackForwardAndAClear();
    void aReplayedBoardKeepsTheRecordedIdentityWhilePausedAndAfterASeek();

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
    station.press(Qt::Key_Left, Qt::ShiftModifier);
    QTRY_VERIFY_WITH_TIMEOUT(replay.positionUs() < pausedAt - 9'000'000, kTimeoutMs);
    const NeighbourKey key = *window.selection().selected();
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

QTEST_MAIN(TestStationReplay)
#include "test_station_replay.moc"
