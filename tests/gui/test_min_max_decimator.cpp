// MinMaxDecimator: spikes survive, at most two points per column per run,
// gaps stay gaps; a wrapping angle is drawn to the edges, never across.

#include "MinMaxDecimator.h"

#include <QTest>

#include <cmath>
#include <limits>
#include <set>

using namespace reloki;
using Point = MinMaxDecimator::Point;

namespace {

std::vector<Point> sine(int count, double xMin, double xMax)
{
    std::vector<Point> points;
    for (int i = 0; i < count; ++i) {
        const double x = xMin + (xMax - xMin) * i / (count - 1);
        points.push_back({x, 100.0 * std::sin(x), false});
    }
    return points;
}

int totalPoints(const std::vector<MinMaxDecimator::Run> &runs)
{
    int total = 0;
    for (const auto &run : runs)
        total += static_cast<int>(run.size());
    return total;
}

/// An angle in degrees brought into [-180, 180).
double wrapDeg(double degrees) { return degrees - 360.0 * std::floor((degrees + 180.0) / 360.0); }

/// The largest |dy| between neighbouring points of one run.
double largestStep(const std::vector<MinMaxDecimator::Run> &runs)
{
    double largest = 0.0;
    for (const auto &run : runs)
        for (int i = 1; i < run.size(); ++i)
            largest = std::max(largest, std::abs(run[i].y() - run[i - 1].y()));
    return largest;
}

/// Whether some drawn segment crosses the horizontal line y = edge.
bool crosses(const std::vector<MinMaxDecimator::Run> &runs, double edge)
{
    for (const auto &run : runs)
        for (int i = 1; i < run.size(); ++i)
            if ((run[i - 1].y() - edge) * (run[i].y() - edge) <= 0.0)
                return true;
    return false;
}

} // namespace

class TestMinMaxDecimator : public QObject {
    Q_OBJECT
private slots:
    void keepsAtMostTwoPointsPerColumn();
    void aSpikeSurvives();
    void keepsTimeOrderWithinAColumn();
    void keepsSparseDataAsIs();
    void nanIsAGap();
    void aBreakIsAGap();
    void leavesOutPointsOutsideTheRange();
    void refusesDegenerateInput();
    void aWrapIsDrawnToBothEdgesNotAcross();
    void anAngleHuggingTheEdgeCostsTwoRuns();
    void anAngleInsideTheBandIsDecimatedAsIs();
    void wrappedGapsStayGaps();
    void anAngleTurningOneWayStaysNearTheView();
};

void TestMinMaxDecimator::keepsAtMostTwoPointsPerColumn()
{
    const auto points = sine(20'000, 0.0, 10.0);
    const auto runs = MinMaxDecimator::decimate(points, 0.0, 10.0, 500);
    QCOMPARE(runs.size(), std::size_t(1));
    QVERIFY(totalPoints(runs) <= 1000);
    QVERIFY(totalPoints(runs) >= 500);
    std::map<long, int> perColumn;
    for (const QPointF &p : runs[0])
        ++perColumn[std::min(static_cast<long>(p.x() / (10.0 / 500)), 499L)];
    for (const auto &[column, count] : perColumn)
        QVERIFY2(count <= 2, qPrintable(QStringLiteral("column %1 has %2").arg(column).arg(count)));
    // The envelope survives: the extremes of the sine are kept.
    double lo = 0, hi = 0;
    for (const QPointF &p : runs[0]) {
        lo = std::min(lo, p.y());
        hi = std::max(hi, p.y());
    }
    QVERIFY(hi > 99.99 && lo < -99.99);
}

void TestMinMaxDecimator::aSpikeSurvives()
{
    std::vector<Point> points;
    for (int i = 0; i < 10'000; ++i)
        points.push_back({i * 0.001, i == 4321 ? 170.0 : (i == 8765 ? -175.0 : 1.0), false});
    const auto runs = MinMaxDecimator::decimate(points, 0.0, 10.0, 100);
    bool high = false, low = false;
    for (const QPointF &p : runs.at(0)) {
        high = high || p.y() == 170.0;
        low = low || p.y() == -175.0;
    }
    QVERIFY(high);
    QVERIFY(low);
    QVERIFY(totalPoints(runs) <= 200);
}

void TestMinMaxDecimator::keepsTimeOrderWithinAColumn()
{
    const std::vector<Point> points{{0.1, 5.0, false}, {0.2, 9.0, false}, {0.3, -3.0, false}, {0.4, 1.0, false}};
    const auto runs = MinMaxDecimator::decimate(points, 0.0, 1.0, 1);
    QCOMPARE(runs.size(), std::size_t(1));
    QCOMPARE(runs[0].size(), 2);
    QCOMPARE(runs[0][0], QPointF(0.2, 9.0));
    QCOMPARE(runs[0][1], QPointF(0.3, -3.0));
    for (int i = 1; i < runs[0].size(); ++i)
        QVERIFY(runs[0][i].x() >= runs[0][i - 1].x());
}

void TestMinMaxDecimator::keepsSparseDataAsIs()
{
    const auto points = sine(50, 0.0, 10.0);
    const auto runs = MinMaxDecimator::decimate(points, 0.0, 10.0, 800);
    QCOMPARE(totalPoints(runs), 50);
}

void TestMinMaxDecimator::nanIsAGap()
{
    auto points = sine(1000, 0.0, 10.0);
    for (int i = 400; i < 420; ++i)
        points[static_cast<std::size_t>(i)].y = std::numeric_limits<double>::quiet_NaN();
    points[700].y = std::numeric_limits<double>::infinity();
    const auto runs = MinMaxDecimator::decimate(points, 0.0, 10.0, 200);
    QCOMPARE(runs.size(), std::size_t(3));
    // No run spans a missing value.
    QVERIFY(runs[0].last().x() < points[400].x);
    QVERIFY(runs[1].first().x() > points[419].x);
    QVERIFY(runs[1].last().x() < points[700].x);
    QVERIFY(runs[2].first().x() > points[700].x);
    for (const auto &run : runs)
        for (const QPointF &p : run)
            QVERIFY(std::isfinite(p.y()));
}

void TestMinMaxDecimator::aBreakIsAGap()
{
    auto points = sine(1000, 0.0, 10.0);
    points[500].breakBefore = true;
    // A break inside one column splits it too: each side keeps its own.
    const auto runs = MinMaxDecimator::decimate(points, 0.0, 10.0, 3);
    QCOMPARE(runs.size(), std::size_t(2));
    QVERIFY(runs[0].last().x() < points[500].x);
    QVERIFY(runs[1].first().x() >= points[500].x);
    QVERIFY(totalPoints(runs) <= 2 * 3 + 2);
}

void TestMinMaxDecimator::leavesOutPointsOutsideTheRange()
{
    const auto points = sine(1000, 0.0, 10.0);
    const auto runs = MinMaxDecimator::decimate(points, 2.0, 4.0, 1000);
    QCOMPARE(runs.size(), std::size_t(1));
    QVERIFY(runs[0].first().x() >= 2.0);
    QVERIFY(runs[0].last().x() <= 4.0);
}

void TestMinMaxDecimator::refusesDegenerateInput()
{
    const auto points = sine(100, 0.0, 10.0);
    QVERIFY(MinMaxDecimator::decimate(points, 0.0, 10.0, 0).empty());
    QVERIFY(MinMaxDecimator::decimate(points, 5.0, 5.0, 100).empty());
    QVERIFY(MinMaxDecimator::decimate(points, std::numeric_limits<double>::quiet_NaN(), 5.0, 100).empty());
    QVERIFY(MinMaxDecimator::decimate({}, 0.0, 10.0, 100).empty());
}

void TestMinMaxDecimator::aWrapIsDrawnToBothEdgesNotAcross()
{
    // 150 deg up to 210 (= -150) and back, dense: many samples per column.
    std::vector<Point> points;
    for (int i = 0; i < 4000; ++i) {
        const double x = i * 0.0025;
        points.push_back({x, wrapDeg(150.0 + 60.0 * std::sin(x * 0.3)), false});
    }
    QVERIFY(largestStep(MinMaxDecimator::decimate(points, 0.0, 10.0, 300)) > 180.0); // the plain way draws across
    const auto runs = MinMaxDecimator::decimateWrapped(points, 0.0, 10.0, 300, 360.0);
    QCOMPARE(runs.size(), std::size_t(2)); // the turn it starts in and the next
    QVERIFY2(largestStep(runs) < 180.0, qPrintable(QString::number(largestStep(runs))));
    // The line leaves at the top and comes in at the bottom.
    QVERIFY(crosses(runs, 180.0));
    QVERIFY(crosses(runs, -180.0));
    QVERIFY(totalPoints(runs) <= 2 * 2 * 300);
}

void TestMinMaxDecimator::anAngleHuggingTheEdgeCostsTwoRuns()
{
    // Noise of +-8 deg about 180: it wraps at almost every other sample.
    std::vector<Point> points;
    int wraps = 0;
    for (int i = 0; i < 6000; ++i) {
        const double y = wrapDeg(180.0 + 8.0 * std::sin(i * 2.7));
        if (!points.empty() && std::abs(y - points.back().y) > 180.0)
            ++wraps;
        points.push_back({i * 0.02, y, false});
    }
    QVERIFY(wraps > 1000);
    const auto runs = MinMaxDecimator::decimateWrapped(points, 0.0, 120.0, 700, 360.0);
    QCOMPARE(runs.size(), std::size_t(2));
    QVERIFY(largestStep(runs) <= 16.0 + 1e-9);
}

void TestMinMaxDecimator::anAngleInsideTheBandIsDecimatedAsIs()
{
    const auto points = sine(20'000, 0.0, 10.0);
    const auto plain = MinMaxDecimator::decimate(points, 0.0, 10.0, 500);
    const auto wrapped = MinMaxDecimator::decimateWrapped(points, 0.0, 10.0, 500, 360.0);
    QCOMPARE(wrapped.size(), plain.size());
    for (std::size_t i = 0; i < plain.size(); ++i)
        QCOMPARE(wrapped[i], plain[i]);
}

void TestMinMaxDecimator::wrappedGapsStayGaps()
{
    // A wrap on either side of a NaN and of a break: each stretch is its own
    // run, drawn in both turns it reaches.
    std::vector<Point> points;
    for (int i = 0; i < 3000; ++i) {
        const double x = i * 0.01;
        Point p{x, wrapDeg(170.0 + 20.0 * std::sin(x * 2.0)), i == 2000};
        if (i >= 1000 && i < 1010)
            p.y = std::numeric_limits<double>::quiet_NaN();
        points.push_back(p);
    }
    const auto runs = MinMaxDecimator::decimateWrapped(points, 0.0, 30.0, 200, 360.0);
    QCOMPARE(runs.size(), std::size_t(6));
    for (const auto &run : runs) {
        const bool before = run.last().x() < points[1000].x;
        const bool between = run.first().x() > points[1009].x && run.last().x() < points[2000].x;
        const bool after = run.first().x() >= points[2000].x;
        QVERIFY(before || between || after);
    }
    QVERIFY(largestStep(runs) < 180.0);
}

void TestMinMaxDecimator::anAngleTurningOneWayStaysNearTheView()
{
    // Ten whole turns upwards, wrapped: unwrapped it would climb to 3600 deg.
    std::vector<Point> points;
    for (int i = 0; i < 3600; ++i)
        points.push_back({i * 0.01, wrapDeg(i * 1.0), false});
    const auto runs = MinMaxDecimator::decimateWrapped(points, 0.0, 36.0, 400, 360.0);
    QVERIFY(largestStep(runs) < 180.0);
    QVERIFY(runs.size() < 40);
    for (const auto &run : runs)
        for (const QPointF &p : run)
            QVERIFY2(std::abs(p.y()) <= 900.0, qPrintable(QString::number(p.y())));
    // Every column of the view still shows the line inside the band.
    std::set<long> columns;
    for (const auto &run : runs)
        for (const QPointF &p : run)
            if (p.y() >= -180.0 && p.y() < 180.0)
                columns.insert(static_cast<long>(p.x() / (36.0 / 400)));
    QVERIFY2(columns.size() >= 395, qPrintable(QString::number(columns.size())));
}

QTEST_APPLESS_MAIN(TestMinMaxDecimator)
#include "test_min_max_decimator.moc"
