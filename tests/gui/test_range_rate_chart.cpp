// RangeRateChart: the range of the selected neighbour (gaps for TWR
// failures and reboots, autoscale or fixed limits) and the rate of every
// neighbour; freeze, shared zoom, cursor, legend, settings; a narrow dock
// elides the title, not the controls, and the rate axis stays readable; no
// repaint while nothing moved by a pixel, buffers bounded by the longest
// window.

#include "ElidedLabel.h"
#include "PaintCounter.h"
#include "RangeRateChart.h"
#include "StationSamples.h"
#include "TimeChartView.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QTest>
#include <QToolButton>
#include <QValueAxis>
#include <QWheelEvent>

#include <cmath>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr qint64 kStartUs = 1'700'000'000'000'000;
constexpr qint64 kStepUs = 20'000; // neighbour 1 at 50 RPP/s, neighbour 2 at 10
constexpr NeighbourKey kFirst{0, 1};
constexpr NeighbourKey kSecond{0, 2};

struct Fixture {
    Fixture()
    {
        chart.resize(1000, 600);
        chart.show();
        if (!QTest::qWaitForWindowExposed(&chart))
            qFatal("not exposed");
    }
    double rangeOf(std::uint16_t id) const
    {
        const double t = static_cast<double>(now - kStartUs) / 1e6;
        return id == 1 ? 2.0 + 0.5 * std::sin(t * 0.8) : 5.0 + 0.2 * std::cos(t * 0.3);
    }
    NeighbourSample next(std::uint16_t id)
    {
        const double t = static_cast<double>(now - kStartUs) / 1e6;
        return sampleAt(0, id, now, std::fmod(t * 20.0, 120.0) - 60.0, 10.0, rangeOf(id));
    }
    /// `seconds` of both neighbours, the chart refreshed at 25 Hz like the window.
    void stream(double seconds)
    {
        const int steps = static_cast<int>(std::lround(seconds * 1e6 / kStepUs));
        for (int i = 0; i < steps; ++i) {
            now += kStepUs;
            ++step;
            state.addSample(next(1));
            if (step % 5 == 0)
                state.addSample(next(2));
            if (step % 2 == 0)
                refresh();
        }
    }
    void refresh() { chart.refresh(state.snapshot(now, 0)); }
    StationState state;
    NeighbourSelection selection;
    RangeRateChart chart{state, selection};
    qint64 now = kStartUs;
    int step = 0;
};

double lastX(const QList<QPointF> &points) { return points.isEmpty() ? -1e9 : points.last().x(); }

} // namespace

class TestRangeRateChart : public QObject {
    Q_OBJECT
private slots:
    void showsNoRangeWithoutSelection();
    void rangeFollowsTheSelectedNeighbour();
    void twrFailuresAndRebootsAreGaps();
    void autoscalesUnlessFixed();
    void theRangeAxisStartsAtZeroNearTheBoard();
    void freezeStopsRedrawsWhileDataBuffers();
    void ratesAppearPerNeighbour();
    void rateLegendTogglesAndShowsValues();
    void manyNeighboursWrapTheLegendInsteadOfWideningTheChart();
    void zoomingOnePlotZoomsBothUntilLive();
    void cursorShowsRangeAndRates();
    void clearDropsTheBuffers();
    void settingsRoundTrip();
    void grabsARealisticPicture();
    void aNarrowDockElidesTheTitleNotTheControls();
    void theRateAxisHasThreeRoundTicks();
    void anUnplugBreaksTheRateLikeTheRange();
    void aStartBurstDoesNotScaleTheRateAxis();
    void doesNotRepaintWhileNothingMovesByAPixel();
    void buffersNoMoreThanTheLongestWindow();
};

void TestRangeRateChart::showsNoRangeWithoutSelection()
{
    Fixture f;
    f.stream(2.0);
    QVERIFY(f.chart.drawnRangePoints().isEmpty());
    QVERIFY(
        f.chart.findChild<QLabel *>(QStringLiteral("rangeRateTitle"))->text().contains(QStringLiteral("No neighbour")));
    // The rates need no selection.
    QCOMPARE(f.chart.rateNeighbours().size(), std::size_t(2));
}

void TestRangeRateChart::rangeFollowsTheSelectedNeighbour()
{
    Fixture f;
    f.stream(5.0);
    f.selection.select(kFirst); // the history shows at once
    QCOMPARE(f.chart.bufferedRangeCount(), std::size_t(250));
    f.stream(5.0);
    QCOMPARE(f.chart.bufferedRangeCount(), std::size_t(500));
    QList<QPointF> points = f.chart.drawnRangePoints();
    QVERIFY(points.size() > 50);
    for (const QPointF &p : points)
        QVERIFY2(p.y() >= 1.5 - 1e-9 && p.y() <= 2.5 + 1e-9, qPrintable(QString::number(p.y())));
    QVERIFY(f.chart.findChild<QLabel *>(QStringLiteral("rangeValue"))
                ->text()
                .contains(QStringLiteral("%1 m").arg(f.rangeOf(1), 0, 'f', 2)));
    QCOMPARE(lastX(points), f.chart.timeRange().second);

    f.selection.select(kSecond);
    QCOMPARE(f.chart.bufferedRangeCount(), std::size_t(100)); // 10 s at 10 Hz
    f.stream(1.0);
    points = f.chart.drawnRangePoints();
    QVERIFY(!points.isEmpty());
    for (const QPointF &p : points)
        QVERIFY(p.y() >= 4.8 - 1e-9 && p.y() <= 5.2 + 1e-9);
    QVERIFY(f.chart.findChild<QLabel *>(QStringLiteral("rangeRateTitle"))
                ->text()
                .startsWith(QStringLiteral("Neighbour 2")));
}

void TestRangeRateChart::twrFailuresAndRebootsAreGaps()
{
    Fixture f;
    f.selection.select(kFirst);
    f.stream(2.0);
    QCOMPARE(f.chart.drawnRangeRunCount(), 1);
    for (int i = 0; i < 5; ++i) {
        NeighbourSample failed = f.next(1);
        failed.hostTimeUs = f.now += kStepUs;
        failed.twrOk = false;
        failed.rangeM = 0.0; // what a board reports with a failed TWR
        f.state.addSample(failed);
    }
    f.stream(2.0);
    QCOMPARE(f.chart.drawnRangeRunCount(), 2);
    for (const QPointF &p : f.chart.drawnRangePoints())
        QVERIFY2(p.y() > 1.0, "a failed TWR is never drawn as a range");
    QVERIFY(f.chart.findChild<QLabel *>(QStringLiteral("rangeValue"))->text().contains(QStringLiteral(" m")));

    // A reboot: the line does not join across it, however short the silence.
    f.state.startNewSegment(0);
    f.now += kStepUs;
    NeighbourSample first = f.next(1);
    first.newSegment = true;
    f.state.addSample(first);
    f.stream(2.0);
    QCOMPARE(f.chart.drawnRangeRunCount(), 3);
    // So is a silence longer than the stale timeout.
    f.now += 3'000'000;
    f.stream(1.0);
    QCOMPARE(f.chart.drawnRangeRunCount(), 4);
}

void TestRangeRateChart::autoscalesUnlessFixed()
{
    Fixture f;
    f.selection.select(kFirst);
    f.stream(10.0);
    QVERIFY(!f.chart.isRangeFixed());
    auto [low, high] = f.chart.rangeAxisRange();
    for (const QPointF &p : f.chart.drawnRangePoints())
        QVERIFY(p.y() >= low && p.y() <= high);
    QVERIFY(high - low < 2.0); // tight on the 1.5..2.5 m the neighbour moved in
    auto *fixed = f.chart.findChild<QToolButton *>(QStringLiteral("rangeFixedLimits"));
    auto *min = f.chart.findChild<QDoubleSpinBox *>(QStringLiteral("rangeMin"));
    auto *max = f.chart.findChild<QDoubleSpinBox *>(QStringLiteral("rangeMax"));
    QVERIFY(fixed && min && max);
    QVERIFY(!min->isEnabled());
    fixed->click();
    QVERIFY(f.chart.isRangeFixed());
    QVERIFY(min->isEnabled() && max->isEnabled());
    min->setValue(1.0);
    max->setValue(4.0);
    f.stream(1.0);
    QCOMPARE(f.chart.rangeAxisRange(), std::make_pair(1.0, 4.0));
    f.chart.setRangeLimits(5.0, 3.0); // refused: min must be below max
    QCOMPARE(f.chart.rangeAxisRange(), std::make_pair(1.0, 4.0));
    fixed->click();
    f.stream(0.5);
    QVERIFY(f.chart.rangeAxisRange().second < 4.0);
}

void TestRangeRateChart::theRangeAxisStartsAtZeroNearTheBoard()
{
    // A neighbour passing within centimetres of the board: a range is never
    // negative, and neither is its axis.
    Fixture f;
    const NeighbourKey close{0, 7};
    f.selection.select(close);
    for (int i = 0; i < 200; ++i) {
        f.now += kStepUs;
        f.state.addSample(sampleAt(0, 7, f.now, 10.0, 5.0, 0.05 + 0.002 * i));
        if (i % 2 == 0)
            f.refresh();
    }
    f.refresh();
    QVERIFY(!f.chart.drawnRangePoints().isEmpty());
    const auto [low, high] = f.chart.rangeAxisRange();
    QCOMPARE(low, 0.0);
    QVERIFY2(high >= 0.45 && high <= 1.0, qPrintable(QString::number(high)));
}

void TestRangeRateChart::freezeStopsRedrawsWhileDataBuffers()
{
    Fixture f;
    f.selection.select(kFirst);
    f.stream(4.0);
    auto *freeze = f.chart.findChild<QToolButton *>(QStringLiteral("rangeRateFreeze"));
    QVERIFY(freeze);
    freeze->click();
    QVERIFY(f.chart.isFrozen());
    const QList<QPointF> range = f.chart.drawnRangePoints();
    const QList<QPointF> rate = f.chart.drawnRatePoints(kSecond);
    const auto timeRange = f.chart.timeRange();
    const std::size_t rates = f.chart.bufferedRateCount(kSecond);
    const QString legend = f.chart.findChild<QCheckBox *>(QStringLiteral("rateLegend0_1"))->text();
    f.stream(3.0);
    QCOMPARE(f.chart.drawnRangePoints(), range);
    QCOMPARE(f.chart.drawnRatePoints(kSecond), rate);
    QCOMPARE(f.chart.timeRange(), timeRange);
    QCOMPARE(f.chart.findChild<QCheckBox *>(QStringLiteral("rateLegend0_1"))->text(), legend);
    QCOMPARE(f.chart.bufferedRangeCount(), std::size_t(350));
    QVERIFY(f.chart.bufferedRateCount(kSecond) >= rates + 10); // still sampling, about 4 a second
    freeze->click();
    QVERIFY(!f.chart.isFrozen());
    QVERIFY(lastX(f.chart.drawnRangePoints()) > lastX(range) + 2.9);
    QCOMPARE(lastX(f.chart.drawnRangePoints()), f.chart.timeRange().second);
    QVERIFY(lastX(f.chart.drawnRatePoints(kSecond)) > lastX(rate) + 2.5);
}

void TestRangeRateChart::ratesAppearPerNeighbour()
{
    Fixture f;
    f.stream(10.0);
    const std::vector<NeighbourKey> keys = f.chart.rateNeighbours();
    QCOMPARE(keys.size(), std::size_t(2));
    QVERIFY(keys[0] == kFirst && keys[1] == kSecond);
    // Sampled a few times a second, not at the refresh rate (25 Hz), from
    // the first second of reports on.
    QVERIFY2(f.chart.bufferedRateCount(kFirst) >= 31 && f.chart.bufferedRateCount(kFirst) <= 37,
             qPrintable(QString::number(f.chart.bufferedRateCount(kFirst))));
    // After the 5 s averaging window fills, each neighbour at its own rate.
    const QList<QPointF> first = f.chart.drawnRatePoints(kFirst);
    const QList<QPointF> second = f.chart.drawnRatePoints(kSecond);
    QVERIFY(!first.isEmpty() && !second.isEmpty());
    QVERIFY2(std::abs(first.last().y() - 50.0) < 3.0, qPrintable(QString::number(first.last().y())));
    QVERIFY2(std::abs(second.last().y() - 10.0) < 1.5, qPrintable(QString::number(second.last().y())));
    const auto [low, high] = f.chart.rateAxisRange();
    QCOMPARE(low, 0.0);
    QVERIFY(high >= 50.0 && high <= 80.0);
    const std::optional<QColor> firstColour = f.chart.neighbourColour(kFirst);
    QVERIFY(firstColour && f.chart.neighbourColour(kSecond) && *firstColour != *f.chart.neighbourColour(kSecond));
    // A neighbour joining later gets its trace and legend entry.
    for (int i = 0; i < 20; ++i) {
        f.state.addSample(sampleAt(0, 7, f.now += kStepUs, 30.0, 0.0, 8.0));
        if (i % 2 == 0)
            f.refresh();
    }
    QCOMPARE(f.chart.rateNeighbours().size(), std::size_t(3));
    QVERIFY(f.chart.findChild<QCheckBox *>(QStringLiteral("rateLegend0_7")));
}

void TestRangeRateChart::manyNeighboursWrapTheLegendInsteadOfWideningTheChart()
{
    Fixture f;
    f.stream(1.0);
    const int oneRowHeight = f.chart.findChild<QCheckBox *>(QStringLiteral("rateLegend0_1"))->height();
    // Sixteen neighbours (the bench load): a legend entry each.
    for (int i = 0; i < 25; ++i) {
        f.now += kStepUs;
        for (std::uint16_t id = 3; id <= 16; ++id)
            f.state.addSample(sampleAt(0, id, f.now, 10.0 * id, 0.0, 1.0 + 0.3 * id));
        f.refresh();
    }
    QCOMPARE(f.chart.rateNeighbours().size(), std::size_t(16));
    QCoreApplication::processEvents(); // the layout runs from the event loop
    // In one row the sixteen entries alone would need about 1,800 px; the
    // chart keeps the minimum it had, and the legend takes rows.
    QVERIFY2(f.chart.minimumSizeHint().width() < 700, qPrintable(QString::number(f.chart.minimumSizeHint().width())));
    const auto *first = f.chart.findChild<QCheckBox *>(QStringLiteral("rateLegend0_1"));
    const auto *last = f.chart.findChild<QCheckBox *>(QStringLiteral("rateLegend0_16"));
    QVERIFY(first && last);
    QVERIFY2(last->y() >= first->y() + oneRowHeight,
             qPrintable(QStringLiteral("%1 %2").arg(first->y()).arg(last->y())));
    // Every entry stays inside the chart, in key order.
    int previousX = -1;
    int previousY = -1;
    for (std::uint16_t id = 1; id <= 16; ++id) {
        const auto *box = f.chart.findChild<QCheckBox *>(QStringLiteral("rateLegend0_%1").arg(id));
        QVERIFY(box && box->isVisible());
        QVERIFY(f.chart.rect().contains(box->geometry()));
        QVERIFY(box->y() > previousY || (box->y() == previousY && box->x() > previousX));
        previousX = box->x();
        previousY = box->y();
    }
}

void TestRangeRateChart::rateLegendTogglesAndShowsValues()
{
    Fixture f;
    f.stream(6.0);
    auto *box = f.chart.findChild<QCheckBox *>(QStringLiteral("rateLegend0_2"));
    QVERIFY(box);
    QVERIFY2(box->text().startsWith(QStringLiteral("N2 ")) && box->text().endsWith(QStringLiteral(" Hz")),
             qPrintable(box->text()));
    const double rate = f.state.snapshot(f.now, 0).neighbours[1].rateHz;
    QVERIFY2(box->text().contains(QString::number(rate, 'f', 1)), qPrintable(box->text()));
    box->click();
    QVERIFY(!f.chart.isNeighbourVisible(kSecond));
    f.stream(0.5);
    QVERIFY(f.chart.drawnRatePoints(kSecond).isEmpty());
    QVERIFY(!f.chart.drawnRatePoints(kFirst).isEmpty());
    box->click();
    QVERIFY(!f.chart.drawnRatePoints(kSecond).isEmpty());
}

void TestRangeRateChart::zoomingOnePlotZoomsBothUntilLive()
{
    Fixture f;
    f.selection.select(kFirst);
    f.stream(20.0);
    TimeChartView *view = f.chart.rateView();
    const QPointF centre = view->mapFromScene(view->chart()->mapToScene(view->chart()->plotArea().center()));
    QWheelEvent wheel(centre, view->mapToGlobal(centre), QPoint(), QPoint(0, 240), Qt::NoButton, Qt::NoModifier,
                      Qt::NoScrollPhase, false);
    QApplication::sendEvent(view->viewport(), &wheel);
    QVERIFY(!f.chart.isLive());
    const auto zoomed = f.chart.timeRange();
    QVERIFY(zoomed.second - zoomed.first < 25.0);
    // The range plot (whose axis timeRange() reports) follows the rate plot.
    const auto *rateAxis = f.chart.rateView()->chart()->findChild<QValueAxis *>(QStringLiteral("rateTimeAxis"));
    QVERIFY(rateAxis);
    QCOMPARE(rateAxis->min(), zoomed.first);
    QCOMPARE(rateAxis->max(), zoomed.second);
    f.stream(1.0);
    QCOMPARE(f.chart.timeRange(), zoomed);
    auto *live = f.chart.findChild<QToolButton *>(QStringLiteral("rangeRateLive"));
    QVERIFY(live->isEnabled());
    live->click();
    QVERIFY(f.chart.isLive());
    QCOMPARE(f.chart.timeRange().second - f.chart.timeRange().first, 30.0);
    QCOMPARE(lastX(f.chart.drawnRangePoints()), f.chart.timeRange().second);
}

void TestRangeRateChart::cursorShowsRangeAndRates()
{
    Fixture f;
    f.selection.select(kFirst);
    f.stream(8.0);
    const double t = f.chart.timeRange().second - 2.0;
    f.chart.rangeView()->setCursorTime(t);
    f.chart.rateView()->setCursorTime(t);
    f.refresh();
    QVERIFY2(f.chart.rangeView()->cursorText().contains(QStringLiteral(" m")),
             qPrintable(f.chart.rangeView()->cursorText()));
    const QString rates = f.chart.rateView()->cursorText();
    QVERIFY2(rates.contains(QStringLiteral("N1")) && rates.contains(QStringLiteral("N2")) &&
                 rates.contains(QStringLiteral("Hz")),
             qPrintable(rates));
    f.chart.rangeView()->setCursorTime(std::nullopt);
    QVERIFY(f.chart.rangeView()->cursorText().isEmpty());
}

void TestRangeRateChart::clearDropsTheBuffers()
{
    Fixture f;
    f.selection.select(kFirst);
    f.stream(4.0);
    const double before = lastX(f.chart.drawnRangePoints());
    f.chart.findChild<QToolButton *>(QStringLiteral("rangeRateClear"))->click();
    QCOMPARE(f.chart.bufferedRangeCount(), std::size_t(0));
    QCOMPARE(f.chart.bufferedRateCount(kFirst), std::size_t(0));
    QVERIFY(f.chart.drawnRangePoints().isEmpty());
    QVERIFY(f.chart.drawnRatePoints(kFirst).isEmpty());
    f.stream(0.2);
    QCOMPARE(f.chart.bufferedRangeCount(), std::size_t(10)); // only the new ones
    QVERIFY(f.chart.drawnRangePoints().first().x() > before);
    QVERIFY(f.chart.bufferedRateCount(kFirst) >= 1);
}

void TestRangeRateChart::settingsRoundTrip()
{
    QVariantMap saved;
    {
        Fixture f;
        f.stream(1.0);
        f.chart.setWindowSeconds(42);
        f.chart.setRangeLimits(0.5, 12.0);
        f.chart.setRangeFixed(true);
        f.chart.setNeighbourVisible(kSecond, false);
        saved = f.chart.saveSettings();
    }
    Fixture g;
    g.chart.restoreSettings(saved);
    QCOMPARE(g.chart.windowSeconds(), 42.0);
    QVERIFY(g.chart.isRangeFixed());
    QCOMPARE(g.chart.rangeAxisRange(), std::make_pair(0.5, 12.0));
    QCOMPARE(g.chart.findChild<QDoubleSpinBox *>(QStringLiteral("rangeMax"))->value(), 12.0);
    QVERIFY(g.chart.findChild<QToolButton *>(QStringLiteral("rangeFixedLimits"))->isChecked());
    // Hidden before it appears: it comes up hidden.
    QVERIFY(!g.chart.isNeighbourVisible(kSecond));
    g.stream(2.0); // a rate once a second of reports is in
    QVERIFY(!g.chart.findChild<QCheckBox *>(QStringLiteral("rateLegend0_2"))->isChecked());
    QVERIFY(g.chart.drawnRatePoints(kSecond).isEmpty());
    QVERIFY(!g.chart.drawnRatePoints(kFirst).isEmpty());
    g.chart.restoreSettings({{QStringLiteral("windowSeconds"), QStringLiteral("garbage")},
                             {QStringLiteral("rangeMinM"), 9.0},
                             {QStringLiteral("rangeMaxM"), 1.0}});
    QCOMPARE(g.chart.windowSeconds(), 42.0);
    QCOMPARE(g.chart.rangeAxisRange(), std::make_pair(0.5, 12.0));
}

void TestRangeRateChart::grabsARealisticPicture()
{
    Fixture f;
    f.selection.select(kFirst);
    f.stream(12.0);
    for (int i = 0; i < 15; ++i) { // a burst of failed TWRs
        NeighbourSample failed = f.next(1);
        failed.hostTimeUs = f.now += kStepUs;
        failed.twrOk = false;
        f.state.addSample(failed);
    }
    f.stream(10.0);
    f.chart.rangeView()->setCursorTime(f.chart.timeRange().second - 6.0);
    f.chart.rateView()->setCursorTime(f.chart.timeRange().second - 6.0);
    f.refresh();
    QCoreApplication::processEvents(); // the layout settles as in the window
    const QImage image = f.chart.grab().toImage();
    QVERIFY(!image.isNull());
    // For a look at it: RELOKI_GRAB_DIR=/tmp, under xvfb-run for the real look.
    const QByteArray dir = qgetenv("RELOKI_GRAB_DIR");
    if (!dir.isEmpty())
        QVERIFY(image.save(QString::fromLocal8Bit(dir) + QStringLiteral("/range_rate_chart.png")));
}

void TestRangeRateChart::aNarrowDockElidesTheTitleNotTheControls()
{
    Fixture f;
    f.selection.select(kFirst);
    f.stream(1.0);
    auto *title = f.chart.findChild<ElidedLabel *>(QStringLiteral("rangeRateTitle"));
    QVERIFY(title);
    QVERIFY(!title->isElided());
    f.chart.resize(600, 340); // narrower than the window's default dock
    QCoreApplication::processEvents();
    QVERIFY(title->isElided());
    QVERIFY2(title->shownText().endsWith(QChar(0x2026)), qPrintable(title->shownText()));
    QVERIFY(title->text().startsWith(QStringLiteral("Neighbour 1"))); // the whole title stays, for the tooltip
    for (const QString &name :
         {QStringLiteral("rangeRateClear"), QStringLiteral("rangeRateFreeze"), QStringLiteral("rangeFixedLimits")}) {
        const auto *button = f.chart.findChild<QToolButton *>(name);
        QVERIFY2(button->width() >= button->sizeHint().width(), qPrintable(name));
    }
    const auto *value = f.chart.findChild<QLabel *>(QStringLiteral("rangeValue"));
    QVERIFY(value->width() >= value->fontMetrics().horizontalAdvance(value->text()));
}

void TestRangeRateChart::theRateAxisHasThreeRoundTicks()
{
    Fixture f;
    f.stream(6.0); // neighbour 1 at 50 Hz, neighbour 2 at 10 Hz
    const auto axis = f.chart.rateAxisRange();
    QCOMPARE(axis.first, 0.0);
    QVERIFY(axis.second >= 50.0);
    // Three ticks: zero, a round middle and the top.
    QCOMPARE(std::fmod(axis.second / 2.0, 20.0), 0.0);
}

void TestRangeRateChart::anUnplugBreaksTheRateLikeTheRange()
{
    Fixture f;
    f.stream(8.0);
    QCOMPARE(f.chart.drawnRateRunCount(kFirst), 1);
    // Five seconds of silence, the window refreshing on: no rate falling
    // to zero, a break, and the rate again once the board is back.
    const qint64 lostUs = f.now;
    for (int i = 0; i < 125; ++i) {
        f.now += 2 * kStepUs;
        f.refresh();
    }
    f.stream(8.0);
    QCOMPARE(f.chart.drawnRateRunCount(kFirst), 2);
    const double lostS = static_cast<double>(lostUs - kStartUs) / 1e6;
    for (const QPointF &point : f.chart.drawnRatePoints(kFirst))
        QVERIFY2(
            point.x() <= lostS + 0.3 || point.x() >= lostS + 5.0 || std::isnan(point.y()),
            qPrintable(QStringLiteral("%1 Hz at %2 s, silent from %3 s").arg(point.y()).arg(point.x()).arg(lostS)));
}

void TestRangeRateChart::aStartBurstDoesNotScaleTheRateAxis()
{
    // A board's first two reports 7 ms apart (the start-up spike), then
    // 10 Hz: the axis fits the steady rate, not a rate of two samples.
    Fixture f;
    f.state.addSample(sampleAt(0, 2, f.now, 0.0, 10.0, 5.0));
    f.now += 7'000;
    f.state.addSample(sampleAt(0, 2, f.now, 0.0, 10.0, 5.0));
    f.refresh();
    for (int i = 0; i < 60; ++i) {
        for (int r = 0; r < 2; ++r) {
            f.now += 50'000;
            f.refresh();
        }
        f.state.addSample(sampleAt(0, 2, f.now, 0.0, 10.0, 5.0));
    }
    f.refresh();
    const auto [low, high] = f.chart.rateAxisRange();
    QCOMPARE(low, 0.0);
    QVERIFY2(high <= 20.0, qPrintable(QString::number(high)));
    for (const QPointF &point : f.chart.drawnRatePoints(kSecond))
        QVERIFY2(!(point.y() > 15.0), qPrintable(QStringLiteral("%1 Hz at %2 s").arg(point.y()).arg(point.x())));
    QVERIFY(!f.chart.drawnRatePoints(kSecond).isEmpty());
}

void TestRangeRateChart::doesNotRepaintWhileNothingMovesByAPixel()
{
    Fixture f;
    f.selection.select(kFirst);
    f.stream(10.0);
    const double widthPx = f.chart.rangeView()->chart()->plotArea().width();
    const auto pixelUs = static_cast<qint64>(f.chart.windowSeconds() * 1e6 / widthPx);
    QVERIFY(pixelUs > 4);
    QTest::qWait(100); // the first pictures painted
    PaintCounter rangePaints(*f.chart.rangeView());
    PaintCounter ratePaints(*f.chart.rateView());

    // No new sample, the clock on by a quarter of a pixel: nothing to paint.
    f.now += pixelUs / 4;
    f.refresh();
    QTest::qWait(100);
    QCOMPARE(rangePaints.count, 0);
    QCOMPARE(ratePaints.count, 0);

    // Two pixels on, the time axes move: both painted again.
    f.now += 2 * pixelUs;
    f.refresh();
    QTRY_VERIFY(rangePaints.count > 0 && ratePaints.count > 0);
}

void TestRangeRateChart::buffersNoMoreThanTheLongestWindow()
{
    // 200 s refreshed once a second (a rate point each): each buffer keeps
    // the longest window's (120 s) worth, not the session's.
    Fixture f;
    f.selection.select(kFirst);
    const auto windowS = static_cast<std::size_t>(TimeChartView::kMaxWindowSeconds);
    for (int second = 0; second < 200; ++second) {
        for (int i = 0; i < 50; ++i) {
            f.now += kStepUs;
            ++f.step;
            f.state.addSample(f.next(1));
            if (f.step % 5 == 0)
                f.state.addSample(f.next(2));
        }
        f.refresh();
        if (second < 130)
            continue;
        const std::size_t ranges = f.chart.bufferedRangeCount();
        const std::size_t rates = f.chart.bufferedRateCount(kSecond);
        QVERIFY2(ranges <= windowS * 50 + 1, qPrintable(QString::number(ranges)));
        QVERIFY(ranges + 1 >= windowS * 50);
        QVERIFY2(rates <= windowS + 1, qPrintable(QString::number(rates)));
    }
}

QTEST_MAIN(TestRangeRateChart)
#include "test_range_rate_chart.moc"
