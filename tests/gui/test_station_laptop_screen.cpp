// The station window on a 1366 x 768 laptop screen (Qt's offscreen platform
// told of such a screen, with window frames): it opens inside the screen's
// available geometry, also with a layout saved on a bigger screen; no two
// docks overlap and each has at least the size its contents need, with any
// tab raised (the board configuration too, which must not grow the
// window); and View > Reset layout brings back the default arrangement.

#include "PaperStation.h"

#include <QAction>
#include <QDockWidget>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <memory>

using namespace reloki;

namespace {

using Station = test::PaperStation;

QString rectText(const QRect &rect)
{
    return QStringLiteral("%1x%2%3%4%5%6")
        .arg(rect.width())
        .arg(rect.height())
        .arg(rect.x() < 0 ? QString() : QStringLiteral("+"))
        .arg(rect.x())
        .arg(rect.y() < 0 ? QString() : QStringLiteral("+"))
        .arg(rect.y());
}

QRect available(const QWidget &window) { return window.screen()->availableGeometry(); }

/// The docks a user sees: shown, docked and not behind another's tab.
std::vector<QDockWidget *> shownDocks(const QMainWindow &window)
{
    std::vector<QDockWidget *> docks;
    for (QDockWidget *dock : window.findChildren<QDockWidget *>())
        if (dock->isVisible() && !dock->isFloating() && !dock->visibleRegion().isEmpty())
            docks.push_back(dock);
    return docks;
}

QRect inWindow(const QMainWindow &window, const QWidget *widget)
{
    return QRect(widget->mapTo(&window, QPoint(0, 0)), widget->size());
}

/// Empty when the window is inside the screen, no two shown docks overlap,
/// each has its minimum size and the status bar shows; else what is wrong.
QString layoutProblems(const QMainWindow &window)
{
    QStringList problems;
    if (!available(window).contains(window.frameGeometry()))
        problems << QStringLiteral("window frame %1 outside the available %2")
                        .arg(rectText(window.frameGeometry()), rectText(available(window)));
    const std::vector<QDockWidget *> docks = shownDocks(window);
    for (std::size_t i = 0; i < docks.size(); ++i) {
        const QSize size = docks[i]->size();
        const QSize minimum = docks[i]->minimumSizeHint();
        if (size.width() < minimum.width() || size.height() < minimum.height())
            problems << QStringLiteral("%1 is %2x%3, its contents need %4x%5")
                            .arg(docks[i]->windowTitle())
                            .arg(size.width())
                            .arg(size.height())
                            .arg(minimum.width())
                            .arg(minimum.height());
        for (std::size_t j = i + 1; j < docks.size(); ++j)
            if (inWindow(window, docks[i]).intersects(inWindow(window, docks[j])))
                problems << QStringLiteral("%1 %2 overlaps %3 %4")
                                .arg(docks[i]->windowTitle(), rectText(inWindow(window, docks[i])),
                                     docks[j]->windowTitle(), rectText(inWindow(window, docks[j])));
    }
    const QStatusBar *status = window.statusBar();
    if (!status->isVisible() || !window.rect().contains(inWindow(window, status)))
        problems << QStringLiteral("the status bar %1 is not inside the window %2")
                        .arg(rectText(inWindow(window, status)), rectText(window.rect()));
    return problems.join(QStringLiteral("; "));
}

QDockWidget *dock(const QMainWindow &window, const char *name)
{
    return window.findChild<QDockWidget *>(QLatin1String(name));
}

// How far a reset window may differ from a fresh one: the frame allowed
// for before a window shows is a usual one, not its own.
constexpr int kFrameSlack = 32;

struct DockPlace {
    Qt::DockWidgetArea area;
    bool visible;
    bool floating;
    QRect geometry;
};

std::map<QString, DockPlace> dockPlaces(const QMainWindow &window)
{
    std::map<QString, DockPlace> places;
    for (QDockWidget *dock : window.findChildren<QDockWidget *>())
        places[dock->objectName()] = {window.dockWidgetArea(dock), !dock->visibleRegion().isEmpty(), dock->isFloating(),
                                      inWindow(window, dock)};
    return places;
}

} // namespace

class TestStationLaptopScreen : public QObject {
    Q_OBJECT
private slots:
    void theScreenIsALaptopOne();
    void opensInsideTheAvailableGeometry();
    void aLayoutFromABiggerScreenOpensInsideIt();
    void noDockOverlapsAnotherOrIsSmallerThanItsContentsWhicheverTabIsRaised();
    void theBoardConfigurationDoesNotGrowTheWindow();
    void resetLayoutRestoresTheDefault();

private:
    QTemporaryDir m_dir;
};

void TestStationLaptopScreen::theScreenIsALaptopOne()
{
    QCOMPARE(QGuiApplication::primaryScreen()->geometry().size(), QSize(1366, 768));
}

void TestStationLaptopScreen::opensInsideTheAvailableGeometry()
{
    Station station;
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY2(available(window).contains(window.frameGeometry()),
             qPrintable(QStringLiteral("frame %1, available %2")
                            .arg(rectText(window.frameGeometry()), rectText(available(window)))));
}

void TestStationLaptopScreen::aLayoutFromABiggerScreenOpensInsideIt()
{
    // A layout remembered on a 1600 x 1000 screen: the window and its
    // docks as they were there.
    const QString path = m_dir.filePath(QStringLiteral("big-screen.ini"));
    {
        Station big;
        big.window->setGeometry(0, 0, 1600, 1000);
        big.window->show();
        QVERIFY(QTest::qWaitForWindowExposed(big.window.get()));
        big.window->setGeometry(0, 0, 1600, 1000);
        QTRY_COMPARE(big.window->size(), QSize(1600, 1000));
        QVERIFY(big.window->saveLayoutFile(path));
    }
    Station station;
    MainWindow &window = *station.window;
    QString error;
    QVERIFY2(window.loadLayoutFile(path, &error), qPrintable(error));
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY2(layoutProblems(window).isEmpty(), qPrintable(layoutProblems(window)));
}

void TestStationLaptopScreen::noDockOverlapsAnotherOrIsSmallerThanItsContentsWhicheverTabIsRaised()
{
    Station station;
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // With data in every view, so that its contents are what a user sees.
    QTRY_VERIFY_WITH_TIMEOUT(window.lastSnapshot().neighbours.size() >= 4, 15000);
    QTest::qWait(500);
    QVERIFY2(layoutProblems(window).isEmpty(), qPrintable(layoutProblems(window)));
    for (QDockWidget *tab : window.findChildren<QDockWidget *>()) {
        tab->raise();
        QTest::qWait(50);
        QVERIFY2(layoutProblems(window).isEmpty(),
                 qPrintable(tab->windowTitle() + QStringLiteral(" raised: ") + layoutProblems(window)));
    }
}

void TestStationLaptopScreen::theBoardConfigurationDoesNotGrowTheWindow()
{
    Station station;
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    const QSize before = window.size();
    QDockWidget *config = dock(window, "boardConfigDock");
    QVERIFY(config);
    config->raise();
    QTest::qWait(200);
    QVERIFY2(!config->visibleRegion().isEmpty(), "the board configuration is not shown");
    QCOMPARE(window.size(), before);
    QVERIFY2(layoutProblems(window).isEmpty(), qPrintable(layoutProblems(window)));
}

void TestStationLaptopScreen::resetLayoutRestoresTheDefault()
{
    Station fresh;
    fresh.window->show();
    QVERIFY(QTest::qWaitForWindowExposed(fresh.window.get()));
    QTest::qWait(100);
    const std::map<QString, DockPlace> defaults = dockPlaces(*fresh.window);
    const QSize defaultSize = fresh.window->size();

    Station station;
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // A user's rearrangement: a dock floated, one closed, one moved to
    // another side, a tab raised and the window made smaller.
    dock(window, "neighbourTableDock")->setFloating(true);
    dock(window, "connectionsDock")->close();
    window.addDockWidget(Qt::LeftDockWidgetArea, dock(window, "pairPhaseDock"));
    dock(window, "logDock")->raise();
    window.resize(1000, 700);
    QTest::qWait(100);

    auto *reset = window.findChild<QAction *>(QStringLiteral("resetLayoutAction"));
    QVERIFY2(reset, "no View > Reset layout");
    reset->trigger();
    QTest::qWait(100);
    // The window fits the screen as at the start (then its frame was not
    // known yet and a usual one was allowed for).
    QVERIFY2(std::abs(window.width() - defaultSize.width()) <= kFrameSlack &&
                 std::abs(window.height() - defaultSize.height()) <= kFrameSlack,
             qPrintable(QStringLiteral("%1x%2").arg(window.width()).arg(window.height())));
    const std::map<QString, DockPlace> places = dockPlaces(window);
    QCOMPARE(places.size(), defaults.size());
    for (const auto &[name, place] : defaults) {
        const DockPlace &now = places.at(name);
        QVERIFY2(now.area == place.area && now.visible == place.visible && now.floating == place.floating,
                 qPrintable(name));
        // A dock behind another's tab has no place of its own to compare.
        const QMargins moved(now.geometry.left() - place.geometry.left(), now.geometry.top() - place.geometry.top(),
                             now.geometry.right() - place.geometry.right(),
                             now.geometry.bottom() - place.geometry.bottom());
        QVERIFY2(
            !place.visible || std::max({std::abs(moved.left()), std::abs(moved.top()), std::abs(moved.right()),
                                        std::abs(moved.bottom())}) <= kFrameSlack,
            qPrintable(
                QStringLiteral("%1 at %2, by default %3").arg(name, rectText(now.geometry), rectText(place.geometry))));
    }
    QVERIFY2(layoutProblems(window).isEmpty(), qPrintable(layoutProblems(window)));
}

QTEST_MAIN(TestStationLaptopScreen)
#include "test_station_laptop_screen.moc"
