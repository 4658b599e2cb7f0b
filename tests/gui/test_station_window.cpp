// The station window on a real X server (label gl) with the in-process
// simulated boards: neighbours reach the state, the 3D view and the table;
// a selection made in the table or the 3D view reaches every view; a layout
// round-trips; an unplugged board shows reconnecting and recovers; the
// phase chart freezes while samples keep arriving; every view exports a
// PNG; and shutdown is bounded.

#include "ConnectionsPanel.h"
#include "Hover.h"
#include "ImageStats.h"
#include "MainWindow.h"
#include "NeighbourTable.h"
#include "NeighbourTableModel.h"
#include "PairPhaseChart.h"
#include "PipelineHost.h"
#include "SceneView.h"
#include "SimLink.h"
#include "SoftwareRenderer.h"
#include "StationState.h"
#include "ViewExport.h"

#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QItemSelectionModel>
#include <QLabel>
#include <QMenu>
#include <QOpenGLWidget>
#include <QRegularExpression>
#include <QSettings>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>
#include <QToolButton>
#include <QWindow>

#include <cmath>
#include <memory>

using namespace reloki;

namespace {

// The paper scenario as the program runs it: receiver 3 first (slot 0).
void addPaperBoards(PipelineHost &pipeline, const sim::FaultConfig &faults = {})
{
    sim::SimLinkSettings settings;
    settings.faults = faults;
    for (std::uint16_t id : {3, 1, 2}) {
        settings.boardId = id;
        pipeline.addSimulatedBoard(settings);
    }
}

/// Chooses the frame selector's entry whose text is `text`, as a user does.
bool chooseFrame(MainWindow &window, const QString &text)
{
    auto *combo = window.findChild<QComboBox *>(QStringLiteral("frameBoardCombo"));
    const int index = combo ? combo->findText(text) : -1;
    if (index < 0)
        return false;
    combo->setCurrentIndex(index);
    emit combo->activated(index);
    return true;
}

const SwarmPose *poseOf(const StationSnapshot &snapshot, std::uint16_t boardId)
{
    if (!snapshot.swarm)
        return nullptr;
    for (const SwarmPose &pose : snapshot.swarm->poses)
        if (pose.boardId == boardId)
            return &pose;
    return nullptr;
}

bool placed(const StationSnapshot &snapshot, std::uint16_t boardId)
{
    const SwarmPose *pose = poseOf(snapshot, boardId);
    return pose && pose->status == SwarmStatus::Ok;
}

QString swarmBoardLabel(const SceneView &scene, std::uint16_t boardId)
{
    for (const SwarmBoardMarker &board : scene.swarmBoards())
        if (board.boardId == boardId)
            return QString::fromStdString(board.label);
    return {};
}

int neighboursOf(const StationSnapshot &snapshot, int slot)
{
    int count = 0;
    for (const NeighbourView &view : snapshot.neighbours)
        count += view.slot == slot;
    return count;
}

/// A window with its own state and pipeline, as station_main composes them.
struct Station {
    StationState state;
    PipelineHost pipeline{state};
    std::unique_ptr<MainWindow> window;

    explicit Station(bool withBoards = true)
    {
        if (withBoards)
            addPaperBoards(pipeline);
        window = std::make_unique<MainWindow>(StationOptions{}, state, pipeline, SceneBackend::OpenGl);
    }
    ~Station()
    {
        window.reset();
        pipeline.shutdown();
    }
};

} // namespace

class TestStationWindow : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void neighboursAppearInStateSceneAndTable();
    void aSoftwareRasteriserComposesTheWindowWithoutOpenGl();
    void tableSelectionReachesSceneAndCharts();
    void clickingAMarkerSelectsItAndHoverShowsItsNumbers();
    void layoutRoundTripsDocksViewSettingAndCamera();
    void unplugShowsReconnectingAndRecovers();
    void freezingThePhaseChartHoldsItWhileSamplesArrive();
    void everyViewExportsAPng();
    void shutdownIsBounded();
    void theSwarmFramePlacesEveryBoardAndMapsThemFromAbove();
    void twoBoardsAloneLeaveARotationFreeUntilUpright();

private:
    QTemporaryDir m_dir;
};

void TestStationWindow::initTestCase()
{
    QString reason;
    QVERIFY2(SceneView::isSupported(&reason), qPrintable(reason));
    QVERIFY(m_dir.isValid());
}

void TestStationWindow::neighboursAppearInStateSceneAndTable()
{
    Station station;
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));

    // Board 3 hears agents 1 and 2.
    QTRY_VERIFY_WITH_TIMEOUT(neighboursOf(window.lastSnapshot(), 0) == 2, 15000);
    QTRY_VERIFY_WITH_TIMEOUT(window.sceneView()->neighbourPosition(0, 1).has_value() &&
                                 window.sceneView()->neighbourPosition(0, 2).has_value(),
                             10000);
    auto *table = window.findChild<NeighbourTable *>(QStringLiteral("neighbourTable"));
    QVERIFY(table);
    QVERIFY(table->model()->rowOf(NeighbourKey{0, 1}) >= 0);
    QVERIFY(table->model()->rowOf(NeighbourKey{0, 2}) >= 0);
    QVERIFY2(window.connectionStatusText().contains(QStringLiteral("Simulated boards (paper scenario)")),
             qPrintable(window.connectionStatusText()));
    QVERIFY(window.windowTitle().contains(QStringLiteral("simulated boards (paper scenario)")));
}

void TestStationWindow::aSoftwareRasteriserComposesTheWindowWithoutOpenGl()
{
    // One QOpenGLWidget anywhere in a window (a GL 3D view, a chart's
    // OpenGL series) makes every repaint compose the whole window through
    // OpenGL: in software, most of a busy window's frame. With neighbours
    // drawn and traces in the charts, the window must still be a raster one.
    Station station;
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY_WITH_TIMEOUT(window.sceneView()->neighbourPosition(0, 1).has_value(), 15000);
    window.selection().select(NeighbourKey{0, 1});
    auto *chart = window.findChild<PairPhaseChart *>(QStringLiteral("pairPhaseChart"));
    QVERIFY(chart);
    QTRY_VERIFY_WITH_TIMEOUT(!chart->drawnPoints(0).isEmpty(), 10000);
    QVERIFY(ImageStats::of(window.sceneView()->grabFramebuffer()).looksRendered(0.02));

    const QString renderer = window.sceneView()->rendererName();
    QVERIFY(!renderer.isEmpty());
    if (!isSoftwareRendererName(renderer.toStdString()))
        QSKIP(qPrintable(QStringLiteral("OpenGL here is not a software rasteriser: ") + renderer));
    QCOMPARE(window.windowHandle()->surfaceType(), QSurface::RasterSurface);
    QVERIFY(window.findChildren<QOpenGLWidget *>().isEmpty());
}

void TestStationWindow::tableSelectionReachesSceneAndCharts()
{
    Station station;
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    auto *table = window.findChild<NeighbourTable *>(QStringLiteral("neighbourTable"));
    QVERIFY(table);
    QTRY_VERIFY_WITH_TIMEOUT(table->model()->rowOf(NeighbourKey{0, 2}) >= 0, 15000);
    QTRY_VERIFY_WITH_TIMEOUT(window.sceneView()->neighbourPosition(0, 2).has_value(), 10000);

    const int row = table->model()->rowOf(NeighbourKey{0, 2});
    table->view()->selectRow(row);
    QVERIFY(window.selection().selected());
    QCOMPARE(*window.selection().selected(), (NeighbourKey{0, 2}));

    QTRY_VERIFY_WITH_TIMEOUT(window.sceneView()->isNeighbourHighlighted(0, 2), 10000);
    QVERIFY(!window.sceneView()->isNeighbourHighlighted(0, 1));
    auto *title = window.findChild<QLabel *>(QStringLiteral("pairPhaseTitle"));
    QVERIFY(title);
    QTRY_VERIFY_WITH_TIMEOUT(title->text().startsWith(QStringLiteral("Neighbour 2")), 10000);
    auto *chart = window.findChild<PairPhaseChart *>(QStringLiteral("pairPhaseChart"));
    QVERIFY(chart);
    QTRY_VERIFY_WITH_TIMEOUT(!chart->drawnPoints(0).isEmpty(), 5000);
}

void TestStationWindow::clickingAMarkerSelectsItAndHoverShowsItsNumbers()
{
    Station station;
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    SceneView *scene = window.sceneView();
    // Agent 1 circles and can leave the view; wait until it is well inside
    // it (a marker outside the view cannot be hovered), then stop the data
    // so the marker stays where we click.
    const QRect inside = scene->rect().adjusted(40, 40, -40, -40);
    QTRY_VERIFY_WITH_TIMEOUT(scene->neighbourPosition(0, 1).has_value() &&
                                 inside.contains(scene->neighbourPosition(0, 1)->toPoint()),
                             30000);
    QVERIFY(station.pipeline.shutdown());
    window.refreshViews();
    QTest::qWait(100);
    // Samples that came between the wait and the shutdown may have carried
    // it out again: then the view from above, which holds every ring.
    if (!inside.contains(scene->neighbourPosition(0, 1)->toPoint())) {
        scene->setViewPreset(ViewPreset::Top);
        window.refreshViews();
        QTest::qWait(100);
    }
    QVERIFY2(inside.contains(scene->neighbourPosition(0, 1)->toPoint()), "the marker is out of the view");

    const reloki::test::HoverOutcome hover = reloki::test::hoverUntil(
        scene, [&] { return scene->neighbourPosition(0, 1); },
        [&] { return scene->hoverText().startsWith(QStringLiteral("#1")); }, 10000);
    QVERIFY(hover.targetFound);
    const bool hovered = hover.answered;
    const QPoint point = hover.point;
    QVERIFY2(hovered, qPrintable(QStringLiteral("hover text after 10 s: '%1' at (%2, %3) in a %4x%5 view")
                                     .arg(scene->hoverText())
                                     .arg(point.x())
                                     .arg(point.y())
                                     .arg(scene->width())
                                     .arg(scene->height())));
    QVERIFY2(scene->hoverText().contains(QStringLiteral("range")), qPrintable(scene->hoverText()));
    // The data was stopped by closing the boards: the hover says the board
    // is away and when it was last heard, not a live rate.
    QVERIFY2(scene->hoverText().contains(
                 QRegularExpression(QStringLiteral("\nboard 3 away \\(closed\\), last seen \\d+ s ago$"))),
             qPrintable(scene->hoverText()));
    QVERIFY2(!scene->hoverText().contains(QStringLiteral("Hz")), qPrintable(scene->hoverText()));

    window.selection().select(NeighbourKey{0, 2});
    QTest::mouseClick(scene, Qt::LeftButton, Qt::NoModifier, point);
    QVERIFY(window.selection().selected());
    QCOMPARE(*window.selection().selected(), (NeighbourKey{0, 1}));
    QTRY_VERIFY_WITH_TIMEOUT(scene->isNeighbourHighlighted(0, 1), 10000);
}

void TestStationWindow::layoutRoundTripsDocksViewSettingAndCamera()
{
    const QString path = m_dir.filePath(QStringLiteral("layout.ini"));
    CameraState camera;
    {
        Station station(false);
        MainWindow &window = *station.window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        auto *logDock = window.findChild<QDockWidget *>(QStringLiteral("logDock"));
        auto *tableDock = window.findChild<QDockWidget *>(QStringLiteral("neighbourTableDock"));
        QVERIFY(logDock && tableDock);
        window.addDockWidget(Qt::RightDockWidgetArea, logDock);
        tableDock->hide();
        window.findChild<PairPhaseChart *>(QStringLiteral("pairPhaseChart"))->setWindowSeconds(25.0);
        window.setTrailSeconds(40.0);
        window.sceneView()->setViewPreset(ViewPreset::Top);
        camera = window.sceneView()->cameraState();
        QString error;
        QVERIFY2(window.saveLayoutFile(path, &error), qPrintable(error));
    }

    Station station(false);
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    auto *logDock = window.findChild<QDockWidget *>(QStringLiteral("logDock"));
    auto *tableDock = window.findChild<QDockWidget *>(QStringLiteral("neighbourTableDock"));
    QCOMPARE(window.dockWidgetArea(logDock), Qt::LeftDockWidgetArea);
    QVERIFY(!tableDock->isHidden());
    QVERIFY(!(window.sceneView()->cameraState() == camera));

    QString error;
    QVERIFY2(window.loadLayoutFile(path, &error), qPrintable(error));
    QCOMPARE(window.dockWidgetArea(logDock), Qt::RightDockWidgetArea);
    QVERIFY(tableDock->isHidden());
    QCOMPARE(window.findChild<PairPhaseChart *>(QStringLiteral("pairPhaseChart"))->windowSeconds(), 25.0);
    QCOMPARE(window.trailSeconds(), 40.0);
    QCOMPARE(window.findChild<QDoubleSpinBox *>(QStringLiteral("trailSecondsSpin"))->value(), 40.0);
    QCOMPARE(window.sceneView()->cameraState(), camera);
}

void TestStationWindow::unplugShowsReconnectingAndRecovers()
{
    Station station(false);
    sim::SimLinkSettings settings;
    settings.boardId = 3;
    settings.faults.unplugEveryS = 3.0;
    settings.faults.unplugForS = 1.5;
    station.pipeline.addSimulatedBoard(settings);
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ConnectionsPanel *panel = window.connectionsPanel();

    QTRY_COMPARE_WITH_TIMEOUT(panel->boardStateText(0), QStringLiteral("connected"), 10000);
    QTRY_COMPARE_WITH_TIMEOUT(panel->boardStateText(0), QStringLiteral("reconnecting"), 10000);
    QTRY_COMPARE_WITH_TIMEOUT(panel->boardStateText(0), QStringLiteral("connected"), 10000);
    QVERIFY(window.lastSnapshot().boards.at(0).reconnects >= 1);
    // Neighbours come back with the board.
    const qint64 after = window.lastSnapshot().takenHostUs;
    QTRY_VERIFY_WITH_TIMEOUT(
        [&] {
            for (const NeighbourView &view : window.lastSnapshot().neighbours)
                if (view.slot == 0 && view.lastSeenHostUs > after)
                    return true;
            return false;
        }(),
        10000);
}

void TestStationWindow::freezingThePhaseChartHoldsItWhileSamplesArrive()
{
    Station station;
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    auto *chart = window.findChild<PairPhaseChart *>(QStringLiteral("pairPhaseChart"));
    QVERIFY(chart);
    // A first run selects the frame board's first neighbour by itself.
    QTRY_VERIFY_WITH_TIMEOUT(window.selection().selected().has_value(), 15000);
    QTRY_VERIFY_WITH_TIMEOUT(chart->drawnPoints(0).size() > 10, 10000);
    const NeighbourKey key = *window.selection().selected();
    const auto samplesInState = [&] { return station.state.samples(key.slot, key.neighbourId, 0).size(); };

    // As a user would: the Freeze button.
    auto *freeze = chart->findChild<QToolButton *>(QStringLiteral("pairPhaseFreeze"));
    auto *live = chart->findChild<QToolButton *>(QStringLiteral("pairPhaseLive"));
    QVERIFY(freeze && live);
    QTest::mouseClick(freeze, Qt::LeftButton);
    QVERIFY(chart->isFrozen());
    const QList<QPointF> frozen = chart->drawnPoints(0);
    const auto frozenRange = chart->timeRange();
    const std::size_t stateAtFreeze = samplesInState();
    const std::size_t bufferedAtFreeze = chart->bufferedSampleCount();
    const qint64 refreshAtFreeze = window.lastSnapshot().takenHostUs;

    // For over a second of refreshes the drawing holds, while the state and
    // the chart's own buffer keep taking samples.
    bool changed = false;
    QElapsedTimer held;
    held.start();
    const auto heldWhileSamplesArrived = [&] {
        changed = changed || chart->drawnPoints(0) != frozen || chart->timeRange() != frozenRange;
        return held.elapsed() >= 1500 && samplesInState() > stateAtFreeze + 5 &&
               chart->bufferedSampleCount() > bufferedAtFreeze + 5;
    };
    QTRY_VERIFY_WITH_TIMEOUT(heldWhileSamplesArrived(), 10000);
    QVERIFY(!changed);
    QVERIFY(window.lastSnapshot().takenHostUs - refreshAtFreeze >= 1'000'000);
    QCOMPARE(chart->drawnPoints(0), frozen);

    // Live ends the freeze: what buffered meanwhile is drawn, and it moves on.
    QVERIFY(live->isEnabled());
    QTest::mouseClick(live, Qt::LeftButton);
    QVERIFY(!chart->isFrozen());
    QVERIFY(!freeze->isChecked());
    QTRY_VERIFY_WITH_TIMEOUT(chart->drawnPoints(0).last().x() > frozen.last().x() + 1.0, 10000);
    const QList<QPointF> caughtUp = chart->drawnPoints(0);
    QTRY_VERIFY_WITH_TIMEOUT(chart->drawnPoints(0) != caughtUp, 10000);
}

void TestStationWindow::everyViewExportsAPng()
{
    Station station;
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY_WITH_TIMEOUT(window.sceneView()->neighbourPosition(0, 1).has_value(), 15000);
    auto *chart = window.findChild<PairPhaseChart *>(QStringLiteral("pairPhaseChart"));
    QTRY_VERIFY_WITH_TIMEOUT(chart->drawnPoints(0).size() > 10, 10000);

    // File > Export view as PNG lists them all.
    auto *menu = window.findChild<QMenu *>(QStringLiteral("exportViewMenu"));
    QVERIFY(menu);
    const auto views = window.exportableViews();
    QCOMPARE(menu->actions().size(), static_cast<qsizetype>(views.size()));
    QStringList names;
    for (const MainWindow::ExportableView &view : views) {
        names.append(view.fileName);
        QVERIFY(menu->findChild<QAction *>(QStringLiteral("exportView_%1").arg(view.fileName)));
        // The same picture the menu saves, written without the dialog.
        const QString path = m_dir.filePath(view.fileName + QStringLiteral(".png"));
        QCOMPARE(ViewExport::savePng(view.picture(), path), QString());
        const QImage saved(path);
        QVERIFY2(!saved.isNull(), qPrintable(path));
        QVERIFY2(ImageStats::of(saved).looksRendered(0.01), qPrintable(view.fileName));
    }
    QCOMPARE(names, (QStringList{QStringLiteral("3d-view"), QStringLiteral("pair-phases"), QStringLiteral("range"),
                                 QStringLiteral("rpp-rate")}));
    // The 3D view's context menu: save as PNG and the camera presets.
    QStringList contextNames;
    for (const QAction *action : window.sceneView()->contextActions())
        contextNames.append(action->objectName());
    QVERIFY(contextNames.contains(QStringLiteral("saveScenePngAction")));
    QVERIFY(contextNames.contains(QStringLiteral("resetViewAction")));
    QVERIFY(contextNames.contains(QStringLiteral("topViewAction")));
}

void TestStationWindow::shutdownIsBounded()
{
    Station station;
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY_WITH_TIMEOUT(neighboursOf(window.lastSnapshot(), 0) == 2, 15000);
    QElapsedTimer clock;
    clock.start();
    QVERIFY(station.pipeline.shutdown());
    QVERIFY2(clock.elapsed() < 3000, qPrintable(QString::number(clock.elapsed())));
    QVERIFY(!station.pipeline.isRunning());
    // The window keeps working on what the state holds.
    window.refreshViews();
    QCOMPARE(neighboursOf(window.lastSnapshot(), 0), 2);
}

QTEST_MAIN(TestStationWindow)
#include "test_station_window.moc"

void TestStationWindow::theSwarmFramePlacesEveryBoardAndMapsThemFromAbove()
{
    Station station;
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // Board 3, the paper's receiver, only listens: the agents' rotations
    // about the line between them are free unless the boards are upright,
    // as the paper's robots on a floor are.
    auto *upright = window.findChild<QAction *>(QStringLiteral("uprightBoardsAction"));
    QVERIFY(upright);
    upright->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(chooseFrame(window, QStringLiteral("Swarm (in board 3's frame)")), 15000);

    // Board 3 sees both agents and they see each other: every one placed, drawn with its id.
    QTRY_VERIFY_WITH_TIMEOUT(placed(window.lastSnapshot(), 1) && placed(window.lastSnapshot(), 2) &&
                                 placed(window.lastSnapshot(), 3),
                             15000);
    QCOMPARE(window.lastSnapshot().swarm->referenceBoardId, std::uint16_t{3});
    SceneView *scene = window.sceneView();
    QTRY_COMPARE_WITH_TIMEOUT(scene->swarmBoards().size(), std::size_t{3}, 5000);
    for (std::uint16_t id : {1, 2, 3})
        QCOMPARE(swarmBoardLabel(*scene, id), QStringLiteral("board %1").arg(id));

    // The neighbour table gains the neighbours' positions in board 3's frame.
    auto *table = window.findChild<NeighbourTable *>(QStringLiteral("neighbourTable"));
    QVERIFY(table);
    QVERIFY(!table->view()->isColumnHidden(NeighbourTableModel::SwarmXColumn));
    const auto swarmX = [&](const NeighbourKey &key) {
        return table->model()
            ->index(table->model()->rowOf(key), NeighbourTableModel::SwarmXColumn)
            .data(NeighbourTableModel::RawValueRole)
            .toDouble();
    };
    QTRY_VERIFY_WITH_TIMEOUT(std::isfinite(swarmX(NeighbourKey{1, 2})), 5000);

    // The map: from straight above, every board in the view.
    auto *topDown = window.findChild<QAction *>(QStringLiteral("topDownMapAction"));
    QVERIFY(topDown);
    topDown->trigger();
    QVERIFY(scene->isTopDownMap());
    window.refreshViews();
    for (std::uint16_t id : {1, 2, 3}) {
        const std::optional<QPointF> at = scene->swarmBoardPosition(id);
        QVERIFY(at);
        QVERIFY2(scene->rect().contains(at->toPoint()), qPrintable(QStringLiteral("board %1").arg(id)));
    }
    QVERIFY(ImageStats::of(scene->grabFramebuffer()).looksRendered(0.02));
    // The layout keeps the swarm frame, the constraint and the map.
    const QString layout = m_dir.filePath(QStringLiteral("swarm-layout.ini"));
    QString error;
    QVERIFY2(window.saveLayoutFile(layout, &error), qPrintable(error));
    topDown->trigger();
    QVERIFY(!scene->isTopDownMap());

    // Back to one board's frame: the swarm is off and its columns go.
    auto *frames = window.findChild<QComboBox *>(QStringLiteral("frameBoardCombo"));
    QVERIFY(chooseFrame(window, frames->itemText(0)));
    QTRY_VERIFY_WITH_TIMEOUT(!window.lastSnapshot().swarm, 5000);
    QVERIFY(scene->swarmBoards().empty());
    QVERIFY(table->view()->isColumnHidden(NeighbourTableModel::SwarmXColumn));
    upright->trigger();
    QVERIFY(!upright->isChecked());

    // Loading the layout brings all three back.
    QVERIFY2(window.loadLayoutFile(layout, &error), qPrintable(error));
    QVERIFY(upright->isChecked());
    QVERIFY(scene->isTopDownMap());
    QTRY_VERIFY_WITH_TIMEOUT(window.lastSnapshot().swarm && window.lastSnapshot().swarm->referenceBoardId == 3 &&
                                 window.lastSnapshot().swarm->upright,
                             15000);
    QTRY_COMPARE_WITH_TIMEOUT(frames->currentText(), QStringLiteral("Swarm (in board 3's frame)"), 5000);
}

void TestStationWindow::twoBoardsAloneLeaveARotationFreeUntilUpright()
{
    Station station(false);
    sim::SimLinkSettings settings;
    // The paper's two agents, each estimating the other; its receiver,
    // which only listens, not connected.
    for (std::uint16_t id : {1, 2}) {
        settings.boardId = id;
        station.pipeline.addSimulatedBoard(settings);
    }
    MainWindow &window = *station.window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    auto *upright = window.findChild<QAction *>(QStringLiteral("uprightBoardsAction"));
    QVERIFY(upright);
    QVERIFY(!upright->isChecked());
    QVERIFY(upright->toolTip().contains(QStringLiteral("constraint")));
    QTRY_VERIFY_WITH_TIMEOUT(chooseFrame(window, QStringLiteral("Swarm (in board 1's frame)")), 15000);

    // Board 2 is seen by board 1 alone: its rotation about that line is free.
    const auto freeRotation = [&] {
        const SwarmPose *pose = poseOf(window.lastSnapshot(), 2);
        return pose && pose->status == SwarmStatus::Underdetermined;
    };
    QTRY_VERIFY_WITH_TIMEOUT(freeRotation(), 15000);
    SceneView *scene = window.sceneView();
    QTRY_COMPARE_WITH_TIMEOUT(swarmBoardLabel(*scene, 2),
                              QStringLiteral("board 2: rotation about its line to board 1 free"), 5000);
    auto *table = window.findChild<NeighbourTable *>(QStringLiteral("neighbourTable"));
    QVERIFY(table);
    // Board 2's own neighbour rows (slot 1) have no place in board 1's frame, and say why.
    QTRY_VERIFY_WITH_TIMEOUT(table->model()->rowOf(NeighbourKey{1, 1}) >= 0, 5000);
    const QModelIndex cell =
        table->model()->index(table->model()->rowOf(NeighbourKey{1, 1}), NeighbourTableModel::SwarmXColumn);
    QTRY_VERIFY_WITH_TIMEOUT(
        cell.data().toString() == QStringLiteral("\u2014") &&
            cell.data(Qt::ToolTipRole).toString().contains(QStringLiteral("rotation about its line to board 1 free")),
        5000);

    // Upright is a constraint the user states: then two boards suffice.
    upright->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(placed(window.lastSnapshot(), 2) && window.lastSnapshot().swarm->upright, 15000);
    QTRY_COMPARE_WITH_TIMEOUT(swarmBoardLabel(*scene, 2), QStringLiteral("board 2"), 5000);
}
