// PairPhaseChart: six decimated traces of the selected neighbour; freeze,
// window, clear, zoom and live, gaps, wraps, threshold lines, cursor,
// settings, the picture it exports; no repaint while nothing moved by a
// pixel, and a buffer bounded by the longest window.

#include "PairPhaseChart.h"
#include "PaintCounter.h"
#include "StationSamples.h"
#include "TimeAxisItem.h"
#include "TimeChartView.h"

#include <QChart>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFontMetricsF>
#include <QLabel>
#include <QLineSeries>
#include <QMenu>
#include <QTest>
#include <QToolButton>
#include <QValueAxis>
#include <QWheelEvent>

#include <algorithm>
#include <memory>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr qint64 kStartUs = 1'700'000'000'000'000;
constexpr qint64 kStepUs = 20'000; // 50 RPP/s

struct Fixture {
    Fixture()
    {
        chart.resize(900, 500);
        chart.show();
        if (!QTest::qWaitForWindowExposed(&chart))
            qFatal("not exposed");
    }
    /// `count` samples of neighbour 1 sweeping in azimuth, then a refresh.
    void stream(int count)
    {
        for (int i = 0; i < count; ++i) {
            now += kStepUs;
            const double az = std::fmod(static_cast<double>(now / kStepUs) * 0.5, 180.0) - 90.0;
            state.addSample(sampleAt(0, 1, now, az, 10.0, 2.0));
        }
        chart.refresh(state.snapshot(now, 0));
    }
    StationState state;
    NeighbourSelection selection;
    PairPhaseChart chart{state, selection};
    qint64 now = kStartUs;
};

double lastX(const QList<QPointF> &points) { return points.isEmpty() ? -1e9 : points.last().x(); }

double wrapDeg(double degrees) { return degrees - 360.0 * std::floor((degrees + 180.0) / 360.0); }

/// The lines the chart draws for `pair`, one per drawn run.
std::vector<QList<QPointF>> drawnLines(PairPhaseChart &chart, std::size_t pair)
{
    std::vector<QList<QPointF>> lines;
    for (const QList<QPointF> &line : chart.trace(pair).drawnLines()) {
        if (!line.isEmpty())
            lines.push_back(line);
    }
    return lines;
}

} // namespace

class TestPairPhaseChart : public QObject {
    Q_OBJECT
private slots:
    void showsNothingWithoutSelection();
    void drawsSixTracesDecimatedPerColumn();
    void showsTheHistoryOnSelection();
    void freezeStopsUpdatesWhileSamplesBuffer();
    void windowChangeSetsTheRange();
    void clearDropsTheBuffer();
    void wheelZoomLeavesLiveUntilJumpToLive();
    void aRebootIsAGap();
    void missedRppsAreAGapNotALine();
    void sparseDataShowsEverySampleAndNoLineAcrossALoss();
    void noRawIqIsAGap();
    void aWrapBreaksTheLineInsteadOfCrossingThePlot();
    void drawsTheThresholdAtPlusAndMinus();
    void cursorShowsTheSixValues();
    void legendTogglesSeriesAndShowsValues();
    void settingsRoundTrip();
    void exportsThePlotWithItsLegend();
    void doesNotRepaintWhileNothingMovesByAPixel();
    void aMovingTimeAxisIsDrawnWithoutALayout();
    void buffersNoMoreThanTheLongestWindow();
};

void TestPairPhaseChart::showsNothingWithoutSelection()
{
    Fixture f;
    f.stream(50);
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        QVERIFY(f.chart.drawnPoints(pair).isEmpty());
    QVERIFY(
        f.chart.findChild<QLabel *>(QStringLiteral("pairPhaseTitle"))->text().contains(QStringLiteral("No neighbour")));
}

void TestPairPhaseChart::drawsSixTracesDecimatedPerColumn()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.chart.setWindowSeconds(120);
    f.stream(5000); // 100 s at 50 Hz
    const QChart *qchart = f.chart.chartView()->chart();
    const int columns = static_cast<int>(qchart->plotArea().width());
    QVERIFY(columns > 100);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        QVERIFY(f.chart.drawnPoints(pair).size() > 100);
        // Per line: a pair that wraps is drawn once per turn it reaches.
        for (const QList<QPointF> &line : drawnLines(f.chart, pair)) {
            QVERIFY2(line.size() <= 2 * columns, qPrintable(QString::number(line.size())));
            for (const QPointF &p : line)
                QVERIFY(p.y() >= -900.0 && p.y() <= 900.0); // within two turns of the view
        }
    }
    QCOMPARE(f.chart.bufferedSampleCount(), std::size_t(5000));
}

void TestPairPhaseChart::showsTheHistoryOnSelection()
{
    Fixture f;
    f.stream(200);
    f.selection.select(NeighbourKey{0, 1});
    QCOMPARE(f.chart.bufferedSampleCount(), std::size_t(200));
    QVERIFY(!f.chart.drawnPoints(0).isEmpty());
    f.selection.select(NeighbourKey{0, 9}); // nothing known of it
    QCOMPARE(f.chart.bufferedSampleCount(), std::size_t(0));
    QVERIFY(f.chart.drawnPoints(0).isEmpty());
}

void TestPairPhaseChart::freezeStopsUpdatesWhileSamplesBuffer()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.stream(100);
    auto *freeze = f.chart.findChild<QToolButton *>(QStringLiteral("pairPhaseFreeze"));
    QVERIFY(freeze);
    freeze->click();
    QVERIFY(f.chart.isFrozen());
    const QList<QPointF> frozen = f.chart.drawnPoints(0);
    const auto frozenRange = f.chart.timeRange();
    for (int i = 0; i < 10; ++i)
        f.stream(25);
    QCOMPARE(f.chart.drawnPoints(0), frozen);
    QCOMPARE(f.chart.timeRange(), frozenRange);
    QCOMPARE(f.chart.bufferedSampleCount(), std::size_t(350));
    freeze->click();
    QVERIFY(!f.chart.isFrozen());
    // Caught up: the newest sample (7 s after the first) is drawn at once.
    QVERIFY(lastX(f.chart.drawnPoints(0)) > lastX(frozen) + 4.9);
    QCOMPARE(lastX(f.chart.drawnPoints(0)), f.chart.timeRange().second);

    // Frozen is not live: Live ends the freeze too.
    auto *live = f.chart.findChild<QToolButton *>(QStringLiteral("pairPhaseLive"));
    QVERIFY(!live->isEnabled());
    freeze->click();
    QVERIFY(live->isEnabled());
    f.stream(25);
    live->click();
    QVERIFY(!f.chart.isFrozen());
    QVERIFY(!freeze->isChecked());
    QVERIFY(!live->isEnabled());
    QCOMPARE(lastX(f.chart.drawnPoints(0)), f.chart.timeRange().second);
}

void TestPairPhaseChart::windowChangeSetsTheRange()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.stream(1500); // 30 s
    auto span = [&] { return f.chart.timeRange().second - f.chart.timeRange().first; };
    QCOMPARE(span(), 10.0);
    const double firstX10 = f.chart.drawnPoints(0).first().x();
    auto *spin = f.chart.findChild<QDoubleSpinBox *>(QStringLiteral("pairPhaseWindow"));
    spin->setValue(25.0);
    QCOMPARE(f.chart.windowSeconds(), 25.0);
    QCOMPARE(span(), 25.0);
    QVERIFY(f.chart.drawnPoints(0).first().x() < firstX10 - 14.0);
    f.chart.setWindowSeconds(1e9); // clamped
    QCOMPARE(spin->value(), 120.0);
    f.chart.setWindowSeconds(std::numeric_limits<double>::quiet_NaN());
    QCOMPARE(f.chart.windowSeconds(), 120.0);
}

void TestPairPhaseChart::clearDropsTheBuffer()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.stream(300);
    const double before = lastX(f.chart.drawnPoints(0));
    f.chart.findChild<QToolButton *>(QStringLiteral("pairPhaseClear"))->click();
    QCOMPARE(f.chart.bufferedSampleCount(), std::size_t(0));
    QVERIFY(f.chart.drawnPoints(0).isEmpty());
    f.stream(10);
    QCOMPARE(f.chart.bufferedSampleCount(), std::size_t(10)); // only the new ones
    QVERIFY(f.chart.drawnPoints(0).first().x() > before);
}

void TestPairPhaseChart::wheelZoomLeavesLiveUntilJumpToLive()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.stream(1000);
    TimeChartView *view = f.chart.chartView();
    const QPointF centre = view->mapFromScene(view->chart()->mapToScene(view->chart()->plotArea().center()));
    QWheelEvent wheel(centre, view->mapToGlobal(centre), QPoint(), QPoint(0, 240), Qt::NoButton, Qt::NoModifier,
                      Qt::NoScrollPhase, false);
    QApplication::sendEvent(view->viewport(), &wheel);
    QVERIFY(!f.chart.isLive());
    const auto zoomed = f.chart.timeRange();
    QVERIFY(zoomed.second - zoomed.first < 9.0);
    auto *live = f.chart.findChild<QToolButton *>(QStringLiteral("pairPhaseLive"));
    QVERIFY(live->isEnabled());
    // Streaming goes on under the zoom: the range stays, new points draw in it.
    f.stream(100);
    QCOMPARE(f.chart.timeRange(), zoomed);
    QVERIFY(!f.chart.drawnPoints(0).isEmpty());
    live->click();
    QVERIFY(f.chart.isLive());
    QVERIFY(!live->isEnabled());
    QCOMPARE(f.chart.timeRange().second - f.chart.timeRange().first, 10.0);
    QCOMPARE(lastX(f.chart.drawnPoints(0)), f.chart.timeRange().second);
}

void TestPairPhaseChart::aRebootIsAGap()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.stream(100);
    QCOMPARE(f.chart.drawnRunCount(0), 1);
    f.state.startNewSegment(0);
    NeighbourSample first = sampleAt(0, 1, f.now += kStepUs, 20.0, 0.0, 2.0);
    first.newSegment = true;
    f.state.addSample(first);
    f.stream(100);
    QCOMPARE(f.chart.drawnRunCount(0), 2);
    // A silence longer than the stale timeout is a gap too.
    f.now += 3'000'000;
    f.stream(50);
    QCOMPARE(f.chart.drawnRunCount(0), 3);
}

void TestPairPhaseChart::missedRppsAreAGapNotALine()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    std::uint16_t seq = 65450; // the first 100 cross the sequence's wrap at 65536
    const auto send = [&](int count) {
        for (int i = 0; i < count; ++i) {
            NeighbourSample sample = sampleAt(0, 1, f.now += kStepUs, 20.0, 10.0, 2.0);
            sample.rppSeq = seq++;
            f.state.addSample(sample);
        }
        f.chart.refresh(f.state.snapshot(f.now, 0));
    };
    send(100);
    QCOMPARE(f.chart.drawnRunCount(0), 1);
    // One RPP lost on the link (10 % loss loses some): the line breaks there.
    ++seq;
    f.now += kStepUs;
    send(50);
    QCOMPARE(f.chart.drawnRunCount(0), 2);
    // A sequence that steps back (a count restarted) is no loss by itself.
    seq = static_cast<std::uint16_t>(seq - 500);
    send(50);
    QCOMPARE(f.chart.drawnRunCount(0), 2);
}

void TestPairPhaseChart::sparseDataShowsEverySampleAndNoLineAcrossALoss()
{
    // 10 % of the RPPs lost, over a 30 s window: in every 20 RPPs, one lost
    // after 16, one after the next, so each block leaves a lone sample
    // between two losses; 75 blocks make more lines than a trace pools.
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    auto *window = f.chart.findChild<QDoubleSpinBox *>(QStringLiteral("pairPhaseWindow"));
    QVERIFY(window);
    window->selectAll();
    QTest::keyClicks(window, QStringLiteral("30"));
    QTest::keyClick(window, Qt::Key_Enter);
    QCOMPARE(f.chart.windowSeconds(), 30.0);
    std::vector<qint64> lostUs;
    std::vector<qint64> loneUs;
    std::uint16_t seq = 0;
    for (int block = 0; block < 75; ++block) {
        for (int i = 0; i < 20; ++i, ++seq) {
            f.now += kStepUs;
            if (i == 16 || i == 18) {
                lostUs.push_back(f.now);
                continue;
            }
            if (i == 17)
                loneUs.push_back(f.now);
            NeighbourSample sample = sampleAt(0, 1, f.now, 30.0, 10.0, 2.0);
            sample.rppSeq = seq;
            f.state.addSample(sample);
        }
    }
    f.chart.refresh(f.state.snapshot(f.now, 0));
    const double xMin = f.chart.timeRange().first;
    const double xMax = f.chart.timeRange().second;
    const auto seconds = [&](qint64 hostUs) { return xMax - static_cast<double>(f.now - hostUs) / 1e6; };

    // The gap rule holds for every line drawn: none joins samples across a
    // lost RPP.
    for (const QList<QPointF> &line : drawnLines(f.chart, 0)) {
        for (qsizetype i = 1; i < line.size(); ++i) {
            for (const qint64 lost : lostUs) {
                const double t = seconds(lost);
                QVERIFY2(!(line[i - 1].x() < t && t < line[i].x()),
                         qPrintable(QStringLiteral("a line from %1 s to %2 s crosses the RPP lost at %3 s")
                                        .arg(line[i - 1].x())
                                        .arg(line[i].x())
                                        .arg(t)));
            }
        }
    }
    // Every lone sample in view is drawn as a dot a user can see: a marker
    // of its pair's colour, at least 4 px across.
    const TraceSeries &trace = f.chart.trace(0);
    QVERIFY(trace.isVisible());
    QVERIFY(TraceSeries::kDotSizePx >= 4.0);
    QCOMPARE(trace.colour().rgb(), PairPhaseChart::pairColour(0).rgb());
    const std::vector<QPointF> dots(trace.drawnDots().begin(), trace.drawnDots().end());
    int inView = 0;
    for (const qint64 lone : loneUs) {
        const double t = seconds(lone);
        if (t < xMin)
            continue;
        ++inView;
        const bool drawn =
            std::any_of(dots.begin(), dots.end(), [t](const QPointF &p) { return std::abs(p.x() - t) < 1e-3; });
        QVERIFY2(drawn, qPrintable(QStringLiteral("the lone sample at %1 s is no dot").arg(t)));
    }
    QVERIFY(inView > 40);
}

void TestPairPhaseChart::noRawIqIsAGap()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.stream(100);
    for (int i = 0; i < 5; ++i)
        f.state.addSample(sampleWithoutIq(0, 1, f.now += kStepUs, 2.0));
    f.stream(100);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        QCOMPARE(f.chart.drawnRunCount(pair), 2);
        for (const QPointF &p : f.chart.drawnPoints(pair))
            QVERIFY(std::isfinite(p.y()));
    }
    QVERIFY(
        f.chart.findChild<QCheckBox *>(QStringLiteral("pairPhaseLegend0"))->text().contains(QStringLiteral("\u00b0")));
}

void TestPairPhaseChart::aWrapBreaksTheLineInsteadOfCrossingThePlot()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    // Pair (1,3) swings 25 deg either side of 180: it wraps between +180 and
    // -180 twice a period, as a real pair near its ambiguity does.
    constexpr std::size_t kPair = 2;
    QCOMPARE(QString::fromStdString(pairLabel(kPair)), QStringLiteral("(1,3)"));
    int wraps = 0;
    double previous = 0.0;
    for (int i = 0; i < 400; ++i) {
        NeighbourSample sample = sampleAt(0, 1, f.now += kStepUs, 20.0, 10.0, 2.0);
        const double deg = wrapDeg(180.0 + 25.0 * std::sin(2.0 * M_PI * i / 200.0));
        sample.station.rows[kPair].phaseDifferenceRad = degToRad(deg);
        wraps += i > 0 && std::abs(deg - previous) > 180.0;
        previous = deg;
        f.state.addSample(sample);
    }
    f.chart.refresh(f.state.snapshot(f.now, 0));
    QVERIFY(wraps >= 3);

    const auto lines = drawnLines(f.chart, kPair);
    QCOMPARE(static_cast<int>(lines.size()), f.chart.drawnRunCount(kPair));
    QCOMPARE(lines.size(), std::size_t(2)); // one per turn, not one per wrap
    bool leavesAtTheTop = false;
    bool entersAtTheBottom = false;
    for (const QList<QPointF> &line : lines) {
        for (int i = 1; i < line.size(); ++i) {
            const double step = std::abs(line[i].y() - line[i - 1].y());
            QVERIFY2(step <= 180.0,
                     qPrintable(QStringLiteral("a segment spans %1 deg at t = %2 s").arg(step).arg(line[i].x())));
            leavesAtTheTop = leavesAtTheTop || (line[i - 1].y() < 180.0) != (line[i].y() < 180.0);
            entersAtTheBottom = entersAtTheBottom || (line[i - 1].y() < -180.0) != (line[i].y() < -180.0);
        }
    }
    QVERIFY(leavesAtTheTop);
    QVERIFY(entersAtTheBottom);
    // The legend shows the phase difference as measured, within +-180.
    const QString legend = f.chart.findChild<QCheckBox *>(QStringLiteral("pairPhaseLegend2"))->text();
    QVERIFY2(legend.contains(QString::asprintf("%+.1f", previous)), qPrintable(legend));
}

void TestPairPhaseChart::drawsTheThresholdAtPlusAndMinus()
{
    Fixture f;
    QChart *qchart = f.chart.chartView()->chart();
    auto *upper = qchart->findChild<QLineSeries *>(QStringLiteral("pairPhaseThresholdUpper"));
    auto *lower = qchart->findChild<QLineSeries *>(QStringLiteral("pairPhaseThresholdLower"));
    QVERIFY(upper && lower);
    QCOMPARE(upper->at(0).y(), 165.0);
    f.chart.setThresholdDeg(120.0);
    QCOMPARE(upper->at(0).y(), 120.0);
    QCOMPARE(lower->at(1).y(), -120.0);
    f.selection.select(NeighbourKey{0, 1});
    f.stream(600);
    // The lines span the time axis as it scrolls.
    QCOMPARE(upper->at(0).x(), f.chart.timeRange().first);
    QCOMPARE(upper->at(1).x(), f.chart.timeRange().second);
    f.chart.setThresholdDeg(std::numeric_limits<double>::quiet_NaN());
    QCOMPARE(f.chart.thresholdDeg(), 120.0);
}

void TestPairPhaseChart::cursorShowsTheSixValues()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.stream(500);
    TimeChartView *view = f.chart.chartView();
    const double t = f.chart.timeRange().second - 2.0;
    view->setCursorTime(t);
    f.stream(1);
    const QString text = view->cursorText();
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        QVERIFY2(text.contains(QString::fromStdString(pairLabel(pair))), qPrintable(text));
    QVERIFY(text.contains(QStringLiteral("t = ")));
    view->setCursorTime(std::nullopt);
    QVERIFY(view->cursorText().isEmpty());
}

void TestPairPhaseChart::legendTogglesSeriesAndShowsValues()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.stream(100);
    auto *box = f.chart.findChild<QCheckBox *>(QStringLiteral("pairPhaseLegend3"));
    QVERIFY(box->text().startsWith(QStringLiteral("(4,1)")));
    const double latest = radToDeg(f.state.samples(0, 1, f.now - 1).back().station.rows[3].phaseDifferenceRad);
    QVERIFY2(box->text().contains(QString::asprintf("%+.1f", latest)), qPrintable(box->text()));
    box->click();
    QVERIFY(!f.chart.isPairVisible(3));
    QVERIFY(f.chart.drawnPoints(3).isEmpty());
    QVERIFY(!f.chart.drawnPoints(2).isEmpty());
    box->click();
    QVERIFY(!f.chart.drawnPoints(3).isEmpty());
}

void TestPairPhaseChart::settingsRoundTrip()
{
    QVariantMap saved;
    {
        Fixture f;
        f.chart.setWindowSeconds(42);
        f.chart.setPairVisible(1, false);
        saved = f.chart.saveSettings();
    }
    Fixture g;
    g.chart.restoreSettings(saved);
    QCOMPARE(g.chart.windowSeconds(), 42.0);
    QVERIFY(!g.chart.isPairVisible(1));
    QVERIFY(g.chart.isPairVisible(0));
    QVERIFY(!g.chart.findChild<QCheckBox *>(QStringLiteral("pairPhaseLegend1"))->isChecked());
    g.chart.restoreSettings({{QStringLiteral("windowSeconds"), QStringLiteral("garbage")}});
    QCOMPARE(g.chart.windowSeconds(), 42.0);
}

void TestPairPhaseChart::exportsThePlotWithItsLegend()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.stream(200);
    TimeChartView *view = f.chart.chartView();
    QCOMPARE(view->exportName(), QStringLiteral("pair-phases"));
    const QImage picture = view->exportPicture();
    const QWidget *legend = f.chart.findChild<QCheckBox *>(QStringLiteral("pairPhaseLegend0"));
    QVERIFY(picture.width() >= view->width());
    QVERIFY(picture.height() >= view->height() + legend->height());
    std::unique_ptr<QMenu> menu(view->createContextMenu(nullptr));
    QVERIFY(menu->findChild<QAction *>(QStringLiteral("savePngAction")));
    // Zoom out, the right click's old job, is in the menu.
    QAction *zoomOut = menu->findChild<QAction *>(QStringLiteral("zoomOutAction"));
    QVERIFY(zoomOut);
    zoomOut->trigger();
    QVERIFY(!f.chart.isLive());
    QCOMPARE(f.chart.timeRange().second - f.chart.timeRange().first, 20.0);
}

void TestPairPhaseChart::doesNotRepaintWhileNothingMovesByAPixel()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.stream(500);
    QWidget *viewport = f.chart.chartView()->viewport();
    const double pixelS = f.chart.windowSeconds() / f.chart.chartView()->chart()->plotArea().width();
    const auto pixelUs = static_cast<qint64>(pixelS * 1e6);
    QVERIFY(pixelUs > 4);
    QTest::qWait(100); // the first picture painted
    PaintCounter paints(*viewport);

    // No new sample, the clock on by a quarter of a pixel: nothing to paint.
    f.chart.refresh(f.state.snapshot(f.now + pixelUs / 4, 0));
    QTest::qWait(100);
    QCOMPARE(paints.count, 0);

    // Two pixels on, the time axis moves: painted again.
    f.chart.refresh(f.state.snapshot(f.now + 2 * pixelUs, 0));
    QTRY_VERIFY(paints.count > 0);
}

void TestPairPhaseChart::aMovingTimeAxisIsDrawnWithoutALayout()
{
    // Qt Charts lays every label of an axis out again at every range
    // change, and lays the whole chart out again at every label format: the
    // time axis, which moves with the clock, is drawn by the chart's own
    // item instead, and the chart is not laid out as it moves.
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.stream(500);
    QTest::qWait(50);
    QChart *qchart = f.chart.chartView()->chart();
    auto *timeAxis = qobject_cast<QValueAxis *>(qchart->axes(Qt::Horizontal).value(0));
    QVERIFY(timeAxis);
    QVERIFY(!timeAxis->isVisible());
    TimeAxisItem *drawn = nullptr;
    for (QGraphicsItem *item : qchart->childItems())
        drawn = drawn ? drawn : dynamic_cast<TimeAxisItem *>(item);
    QVERIFY(drawn);
    int layouts = 0;
    for (QAbstractAxis *axis : qchart->axes())
        connect(qobject_cast<QValueAxis *>(axis), &QValueAxis::labelFormatChanged, this, [&layouts] { ++layouts; });
    connect(qchart, &QChart::plotAreaChanged, this, [&layouts] { ++layouts; });

    // Labels at whole steps within the range, in seconds, wide enough apart.
    const auto checkLabels = [&] {
        const QStringList labels = drawn->shownLabels();
        QVERIFY2(labels.size() >= 3, qPrintable(labels.join(QLatin1Char(','))));
        const double step = drawn->step();
        QVERIFY(step > 0.0);
        double previous = -1e300;
        for (const QString &label : labels) {
            QVERIFY2(label.endsWith(QStringLiteral(" s")), qPrintable(label));
            bool ok = false;
            const double value = label.chopped(2).toDouble(&ok);
            QVERIFY(ok);
            QVERIFY(value >= timeAxis->min() - 1e-9 && value <= timeAxis->max() + 1e-9);
            QVERIFY(std::abs(value / step - std::round(value / step)) < 1e-6);
            if (previous > -1e300)
                QVERIFY(std::abs(value - previous - step) < 1e-6);
            previous = value;
        }
        const QFontMetricsF metrics(timeAxis->labelsFont());
        const double pixelsPerStep = qchart->plotArea().width() * step / (timeAxis->max() - timeAxis->min());
        QVERIFY(pixelsPerStep > metrics.horizontalAdvance(labels.last()));
    };
    checkLabels();
    const QString firstBefore = drawn->shownLabels().first();
    const double minBefore = timeAxis->min();
    for (int refresh = 0; refresh < 100; ++refresh)
        f.stream(2); // 4 s in all
    QVERIFY(timeAxis->min() > minBefore + 2.0 * drawn->step());
    checkLabels();
    QVERIFY(drawn->shownLabels().first() != firstBefore);
    QCOMPARE(layouts, 0);

    // A narrower plot gets a longer step, as few labels as fit.
    const double wideStep = drawn->step();
    f.chart.resize(360, 500);
    QTRY_VERIFY(drawn->step() > wideStep);
    checkLabels();
}

void TestPairPhaseChart::buffersNoMoreThanTheLongestWindow()
{
    // 200 s at 50 Hz: the chart keeps the longest window's (120 s) worth,
    // not the session's, and holds that count refresh after refresh.
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    const std::size_t window = static_cast<std::size_t>(TimeChartView::kMaxWindowSeconds * 1e6 / kStepUs);
    std::vector<std::size_t> counts;
    for (int refresh = 0; refresh < 100; ++refresh) {
        f.stream(100); // 2 s
        counts.push_back(f.chart.bufferedSampleCount());
    }
    for (std::size_t refresh = 65; refresh < counts.size(); ++refresh) {
        QVERIFY2(counts[refresh] <= window + 1, qPrintable(QString::number(counts[refresh])));
        QVERIFY(counts[refresh] + 1 >= window);
    }
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        for (const QList<QPointF> &line : drawnLines(f.chart, pair))
            QVERIFY(line.size() <= 2 * static_cast<int>(f.chart.chartView()->chart()->plotArea().width()));
    }
}

QTEST_MAIN(TestPairPhaseChart)
#include "test_pair_phase_chart.moc"
