// What a user reads in the station window on a 1366 x 768 laptop screen
// (Qt's offscreen platform told of such a screen): every chart axis ticks
// at round values and no axis label or title is elided to "..."; every
// status bar counter and every chart legend entry says what it is in a
// tooltip.

#include "PaperStation.h"
#include "TimeAxisItem.h"

#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QGraphicsTextItem>
#include <QHelpEvent>
#include <QLabel>
#include <QRegularExpression>
#include <QScreen>
#include <QStatusBar>
#include <QTest>
#include <QToolTip>
#include <QValueAxis>

#include <cmath>
#include <memory>

using namespace reloki;

// Every view showing data, the charts a few seconds of it.
#define WAIT_FOR_DATA(station)                                                                                         \
    (station).window->show();                                                                                          \
    QVERIFY(QTest::qWaitForWindowExposed((station).window.get()));                                                     \
    QTRY_VERIFY_WITH_TIMEOUT((station).window->lastSnapshot().neighbours.size() >= 4, 15000);                          \
    QTest::qWait(3000)

namespace {

using Station = test::PaperStation;

/// 1, 2 or 5 times a power of ten; for an angle also 15, 30, 45, 90 or 180.
bool isRoundStep(double step, bool degrees)
{
    if (!(step > 0.0))
        return false;
    if (degrees && (step == 15.0 || step == 30.0 || step == 45.0 || step == 90.0 || step == 180.0))
        return true;
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    return std::abs(mantissa - 1.0) < 1e-6 || std::abs(mantissa - 2.0) < 1e-6 || std::abs(mantissa - 5.0) < 1e-6;
}

QString axisProblems(const QChartView &view)
{
    QStringList problems;
    for (QAbstractAxis *abstract : view.chart()->axes()) {
        const auto *axis = qobject_cast<QValueAxis *>(abstract);
        if (!axis || !axis->isVisible())
            continue;
        const QString name = view.objectName() + QStringLiteral(" ") + axis->objectName();
        if (axis->tickType() != QValueAxis::TicksDynamic) {
            problems << name + QStringLiteral(": %1 ticks spread over %2..%3, not at round values")
                                   .arg(axis->tickCount())
                                   .arg(axis->min())
                                   .arg(axis->max());
            continue;
        }
        const double step = axis->tickInterval();
        const bool degrees = axis->objectName() == QStringLiteral("pairPhaseAxis");
        if (!isRoundStep(step, degrees))
            problems << name + QStringLiteral(": ticks every %1").arg(step);
        if (std::abs(std::remainder(axis->tickAnchor(), step)) > 1e-9 * step)
            problems << name + QStringLiteral(": ticks anchored at %1, every %2").arg(axis->tickAnchor()).arg(step);
        const double ticks = std::floor(axis->max() / step + 1e-9) - std::ceil(axis->min() / step - 1e-9) + 1.0;
        if (ticks < 2.0)
            problems << name + QStringLiteral(": %1 tick(s) on %2..%3").arg(ticks).arg(axis->min()).arg(axis->max());
    }
    // A time axis, drawn by the chart's own item, the same way.
    for (QGraphicsItem *item : view.scene()->items()) {
        const auto *timeAxis = dynamic_cast<TimeAxisItem *>(item);
        if (!timeAxis || !timeAxis->isVisible())
            continue;
        const QString name = view.objectName() + QStringLiteral(" time axis");
        if (!isRoundStep(timeAxis->step(), false))
            problems << name + QStringLiteral(": ticks every %1").arg(timeAxis->step());
        if (timeAxis->shownLabels().size() < 2)
            problems << name + QStringLiteral(": labels %1").arg(timeAxis->shownLabels().join(QLatin1Char(',')));
    }
    // Qt Charts shortens what does not fit to "...".
    for (QGraphicsItem *item : view.scene()->items()) {
        const auto *text = dynamic_cast<QGraphicsTextItem *>(item);
        if (text && text->isVisible() &&
            (text->toPlainText().contains(QStringLiteral("...")) || text->toPlainText().contains(QChar(0x2026))))
            problems << view.objectName() + QStringLiteral(": \"%1\" elided").arg(text->toPlainText());
    }
    return problems.join(QStringLiteral("; "));
}

/// Hovers `widget` as a user does: its tooltip shows, with its own text.
QString hoverProblem(QWidget *widget, const QString &what)
{
    if (widget->toolTip().isEmpty())
        return what + QStringLiteral(" has no tooltip");
    const QPoint centre = widget->rect().center();
    QTest::mouseMove(widget, centre);
    QHelpEvent help(QEvent::ToolTip, centre, widget->mapToGlobal(centre));
    QApplication::sendEvent(widget, &help);
    if (!QTest::qWaitFor([] { return QToolTip::isVisible(); }, 2000) || QToolTip::text() != widget->toolTip())
        return what + QStringLiteral(": hovering shows \"%1\", not its tooltip").arg(QToolTip::text());
    QToolTip::hideText();
    return {};
}

} // namespace

class TestStationReadability : public QObject {
    Q_OBJECT
private slots:
    void theScreenIsALaptopOne();
    void everyChartAxisTicksAtRoundValuesAndNoLabelIsElided();
    void everyStatusCounterSaysWhatItCounts();
    void everyLegendEntrySaysWhatItShows();
};

void TestStationReadability::theScreenIsALaptopOne()
{
    QCOMPARE(QGuiApplication::primaryScreen()->geometry().size(), QSize(1366, 768));
}

void TestStationReadability::everyChartAxisTicksAtRoundValuesAndNoLabelIsElided()
{
    Station station;
    WAIT_FOR_DATA(station);
    const QList<QChartView *> views = station.window->findChildren<QChartView *>();
    QVERIFY(views.size() >= 3); // pair phases, range, rate
    for (QChartView *view : views) {
        if (!view->isVisible())
            continue;
        QVERIFY2(axisProblems(*view).isEmpty(), qPrintable(axisProblems(*view)));
    }
}

void TestStationReadability::everyStatusCounterSaysWhatItCounts()
{
    Station station;
    WAIT_FOR_DATA(station);
    QStringList problems;
    QStringList counters;
    static const QRegularExpression counter(QStringLiteral("^[0-9.]+ (frames/s|kB/s|frames|bad|gaps)$"));
    for (QLabel *label : station.window->statusBar()->findChildren<QLabel *>()) {
        if (!label->isVisible() || label->text().isEmpty())
            continue;
        const QRegularExpressionMatch match = counter.match(label->text());
        if (match.hasMatch())
            counters << match.captured(1);
        const QString problem = hoverProblem(label, QStringLiteral("status \"%1\"").arg(label->text()));
        if (!problem.isEmpty())
            problems << problem;
    }
    // Each counter on its own, so that each has its own explanation.
    counters.sort();
    QCOMPARE(counters, (QStringList{QStringLiteral("bad"), QStringLiteral("frames"), QStringLiteral("frames/s"),
                                    QStringLiteral("gaps"), QStringLiteral("kB/s")}));
    QVERIFY2(problems.isEmpty(), qPrintable(problems.join(QStringLiteral("; "))));
}

void TestStationReadability::everyLegendEntrySaysWhatItShows()
{
    Station station;
    WAIT_FOR_DATA(station);
    QStringList problems;
    int entries = 0;
    for (const char *chart : {"pairPhaseChart", "rangeRateChart"}) {
        auto *host = station.window->findChild<QWidget *>(QLatin1String(chart));
        QVERIFY2(host, chart);
        // The legends: a checkbox per trace, their headings and the values.
        for (QWidget *entry : host->findChildren<QWidget *>()) {
            const QString name = entry->objectName();
            const auto *label = qobject_cast<QLabel *>(entry);
            const bool legend =
                (qobject_cast<QCheckBox *>(entry) && name.contains(QStringLiteral("Legend"))) ||
                (label && (name == QStringLiteral("rangeValue") || name.contains(QStringLiteral("Legend")) ||
                           label->text() == QStringLiteral("Rates:")));
            if (!legend || !entry->isVisible())
                continue;
            ++entries;
            const QString problem = hoverProblem(entry, QStringLiteral("legend %1").arg(name));
            if (!problem.isEmpty())
                problems << problem;
        }
    }
    QVERIFY2(entries >= 6 + 4 + 2, qPrintable(QString::number(entries))); // six pairs, four rates, heading, range
    QVERIFY2(problems.isEmpty(), qPrintable(problems.join(QStringLiteral("; "))));
}

QTEST_MAIN(TestStationReadability)
#include "test_station_readability.moc"
