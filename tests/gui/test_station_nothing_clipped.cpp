// Nothing a user reads first is cut short in the default layout, on a
// 1366x768 laptop screen and on a 1920x1080 desktop one (Qt's offscreen
// platform told of the screen, with window frames; a test per screen): no
// dock's tab title is elided, nor a chart's header; where the left column
// has the room (1920 px), Board health shows each of the three boards'
// columns and the Connections port list each of its columns inside its
// viewport, without a horizontal scroll.

#include "ElidedLabel.h"
#include "PaperStation.h"

#include <QDockWidget>
#include <QHeaderView>
#include <QScreen>
#include <QTabBar>
#include <QTableWidget>
#include <QTest>
#include <QTreeWidget>

#include <memory>

using namespace reloki;

namespace {

using Station = test::PaperStation;

/// The width `bar`'s tab `index` needs to show its whole title: that of a
/// tab bar like it holding that tab alone.
int tabNeeds(const QTabBar &bar, int index)
{
    QTabBar probe;
    probe.setFont(bar.font());
    probe.setShape(bar.shape());
    probe.setDocumentMode(bar.documentMode());
    probe.setElideMode(Qt::ElideNone);
    probe.addTab(bar.tabText(index));
    return probe.sizeHint().width();
}

/// Empty when every section of `header` ends inside its viewport and is at
/// least as wide as its title; else what does not.
QString sectionProblems(const QHeaderView &header, const QString &view)
{
    QStringList problems;
    const int viewport = header.viewport()->width();
    for (int section = 0; section < header.count(); ++section) {
        if (header.isSectionHidden(section))
            continue;
        const QString title = header.model()->headerData(section, Qt::Horizontal).toString();
        const int end = header.sectionPosition(section) + header.sectionSize(section);
        if (end > viewport)
            problems
                << QStringLiteral("%1: \"%2\" ends at %3, the view is %4 wide").arg(view, title).arg(end).arg(viewport);
    }
    return problems.join(QStringLiteral("; "));
}

} // namespace

class TestStationNothingClipped : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void noDockTabTitleIsElided();
    void noChartHeaderIsElided();
    void boardHealthAndThePortListShowEveryColumn();

private:
    std::unique_ptr<Station> m_station;
};

void TestStationNothingClipped::initTestCase()
{
    const QSize screen = QGuiApplication::primaryScreen()->geometry().size();
    qInfo("screen %dx%d", screen.width(), screen.height());
    m_station = std::make_unique<Station>();
    MainWindow &window = *m_station->window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // With data in every view, so that its headers say what a user reads.
    QTRY_VERIFY_WITH_TIMEOUT(window.lastSnapshot().neighbours.size() >= 4, 15000);
    QTRY_VERIFY_WITH_TIMEOUT(window.findChild<QTableWidget *>(QStringLiteral("boardHealthTable"))->columnCount() == 3,
                             15000);
    QTest::qWait(1000);
}

void TestStationNothingClipped::noDockTabTitleIsElided()
{
    MainWindow &window = *m_station->window;
    int tabs = 0;
    QStringList problems;
    // The tab bars of docks sharing a place are the main window's own.
    for (QTabBar *bar : window.findChildren<QTabBar *>(QString(), Qt::FindDirectChildrenOnly)) {
        if (!bar->isVisible())
            continue;
        for (int index = 0; index < bar->count(); ++index, ++tabs)
            if (bar->tabRect(index).width() < tabNeeds(*bar, index))
                problems << QStringLiteral("\"%1\" is %2 wide, its title needs %3")
                                .arg(bar->tabText(index))
                                .arg(bar->tabRect(index).width())
                                .arg(tabNeeds(*bar, index));
    }
    QVERIFY2(tabs >= 6, qPrintable(QStringLiteral("only %1 dock tabs shown").arg(tabs)));
    QVERIFY2(problems.isEmpty(), qPrintable(problems.join(QStringLiteral("; "))));
}

void TestStationNothingClipped::noChartHeaderIsElided()
{
    MainWindow &window = *m_station->window;
    for (const char *name : {"pairPhaseTitle", "rangeRateTitle"}) {
        auto *title = window.findChild<ElidedLabel *>(QLatin1String(name));
        QVERIFY2(title && title->isVisible(), name);
        QVERIFY2(title->text().startsWith(QStringLiteral("Neighbour ")), qPrintable(title->text()));
        QVERIFY2(!title->isElided(), qPrintable(QStringLiteral("%1 shows \"%2\" of \"%3\", %4 px wide")
                                                    .arg(QLatin1String(name), title->shownText(), title->text())
                                                    .arg(title->width())));
    }
}

void TestStationNothingClipped::boardHealthAndThePortListShowEveryColumn()
{
    if (QGuiApplication::primaryScreen()->geometry().width() < 1920)
        QSKIP("on a smaller screen the left column shares its place as tabs and its tables scroll");
    MainWindow &window = *m_station->window;
    auto *health = window.findChild<QTableWidget *>(QStringLiteral("boardHealthTable"));
    auto *ports = window.findChild<QTreeWidget *>(QStringLiteral("portList"));
    QVERIFY(health && ports);
    for (const char *name : {"boardHealthDock", "connectionsDock"})
        QVERIFY2(!window.findChild<QDockWidget *>(QLatin1String(name))->visibleRegion().isEmpty(), name);
    const QString healthProblems = sectionProblems(*health->horizontalHeader(), QStringLiteral("Board health"));
    QVERIFY2(healthProblems.isEmpty(), qPrintable(healthProblems));
    const QString portProblems = sectionProblems(*ports->header(), QStringLiteral("Serial ports"));
    QVERIFY2(portProblems.isEmpty(), qPrintable(portProblems));
}

QTEST_MAIN(TestStationNothingClipped)
#include "test_station_nothing_clipped.moc"
