// bench/window on a window of the test's own (offscreen): the station bench
// sets the window up, times its refreshes and repaints through BenchWindow
// and finishes; the reports' figures and their text.

#include "BenchWindow.h"
#include "HostClock.h"
#include "ReplayMemoryBench.h"
#include "StationBench.h"
#include "StationState.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <QSignalSpy>
#include <QTest>
#include <QTimer>
#include <QWidget>

#include <cmath>

using namespace reloki;

namespace {

/// A plain widget that refreshes like the station window: every tick it
/// reports a refresh and asks for a repaint.
class FakeWindow : public QWidget, public BenchWindow {
    Q_OBJECT
public:
    explicit FakeWindow(int neighbours)
    {
        for (int i = 0; i < neighbours; ++i) {
            NeighbourView view;
            view.neighbourId = static_cast<std::uint16_t>(i + 1);
            m_snapshot.neighbours.push_back(view);
        }
        m_ticks.setInterval(kIntervalMs);
        connect(&m_ticks, &QTimer::timeout, this, [this] {
            m_snapshot.takenHostUs = hostTimeUs();
            emit refreshed(m_snapshot.takenHostUs, m_snapshot.takenHostUs);
            update();
        });
        m_ticks.start();
        resize(200, 100);
    }

    QMetaObject::Connection connectRefreshed(QObject *receiver,
                                             std::function<void(qint64, qint64)> onRefreshed) override
    {
        return connect(this, &FakeWindow::refreshed, receiver, std::move(onRefreshed));
    }
    QWidget &benchWidget() override { return *this; }
    const StationSnapshot &lastSnapshot() const override { return m_snapshot; }
    int refreshIntervalMs() const override { return kIntervalMs; }
    bool showsScene3d() const override { return false; }
    void setTrailSeconds(double seconds) override { trailS = seconds; }
    void setSourceDescription(const QString &description) override { source = description; }

    static constexpr int kIntervalMs = 33;
    double trailS = 0.0;
    QString source;

signals:
    void refreshed(qint64 takenHostUs, qint64 newestSampleHostUs);

protected:
    void paintEvent(QPaintEvent *) override {}

private:
    StationSnapshot m_snapshot;
    QTimer m_ticks;
};

} // namespace

class TestWindowBench : public QObject {
    Q_OBJECT
private slots:
    void setsTheWindowUpAndTimesItsFrames();
    void theReportSaysWhatItMeasured();
    void theReplayReportsGrowthIsFromFullHistories();
};

void TestWindowBench::setsTheWindowUpAndTimesItsFrames()
{
    FakeWindow window(2);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    StationState state;
    StationBenchLoad load;
    load.neighbours = 2;
    load.rateHz = 10.0;
    load.durationS = 0.3;
    load.trailS = 0.5;
    StationBench bench(window, state, load);
    QSignalSpy finished(&bench, &StationBench::finished);
    bench.start();
    QCOMPARE(window.trailS, 0.5);
    QVERIFY2(window.source.startsWith(QStringLiteral("bench: 2 neighbours at 10 RPP/s on 1 board")),
             qPrintable(window.source));

    QVERIFY(finished.wait(10000));
    const StationBenchReport &report = bench.report();
    QCOMPARE(report.neighboursSeen, 2);
    QVERIFY(!report.scene3d);
    // Every neighbour showed at once: the warm-up is the settling time, a second.
    QVERIFY2(report.warmUpS >= 1.0 && report.warmUpS < 5.0, qPrintable(QString::number(report.warmUpS)));
    QVERIFY(report.measuredS >= 0.3);
    QVERIFY(report.refreshes > 0);
    QVERIFY(report.repaints > 0);
    QVERIFY(report.refreshTicksDue > 0);
    QVERIFY(std::isfinite(report.frameTimeMedianMs));
    // The state holds no sample: nothing reached the screen.
    QCOMPARE(report.samplesShown, std::uint64_t{0});
    QVERIFY(!report.measuredAnything());
}

void TestWindowBench::theReportSaysWhatItMeasured()
{
    StationBenchReport report;
    report.load.neighbours = 4;
    report.load.boards = 2;
    report.frameTimeMedianMs = 7.25;
    report.refreshes = 3;
    report.samplesShown = 5;
    QVERIFY(report.measuredAnything());
    QVERIFY(report.table().startsWith(QStringLiteral("reloki-station --bench: 4 neighbours x 50 RPP/s on 2 board(s)")));
    QVERIFY(report.table().contains(QStringLiteral("frame time median (ms)")));
    const QJsonObject json = QJsonDocument::fromJson(report.json().toUtf8()).object();
    QCOMPARE(json.value(QStringLiteral("frame_time_median_ms")).toDouble(), 7.25);
    QCOMPARE(json.value(QStringLiteral("neighbours")).toInt(), 4);
    QCOMPARE(json.value(QStringLiteral("scene_3d")).toBool(true), false);
}

void TestWindowBench::theReplayReportsGrowthIsFromFullHistories()
{
    ReplayMemoryReport report;
    QVERIFY(std::isnan(report.growthPercent()));
    report.passes = 2;
    report.rssFilledMb = 100.0;
    report.rssPassEndMb = {105.0, 115.5};
    QCOMPARE(report.growthPercent(), 5.0);
    QVERIFY(report.meetsBudget());
    QCOMPARE(report.laterPassesGrowthPercent(), 10.0);
    report.sessionS = 60.0;
    report.replayWallS = 2.0;
    QCOMPARE(report.speedup(), 60.0);
    const QJsonObject json = QJsonDocument::fromJson(report.json().toUtf8()).object();
    QCOMPARE(json.value(QStringLiteral("rss_growth_percent")).toDouble(), 5.0);
    QCOMPARE(json.value(QStringLiteral("passes")).toInt(), 2);
    QVERIFY(report.table().contains(QStringLiteral("growth, end of pass 1 -> pass 2 (%)")));
}

QTEST_MAIN(TestWindowBench)
#include "test_window_bench.moc"
