// The station window names every board by its board id, never by the slot
// the station keeps it in, and gives every neighbour (the board that hears
// it and its id) one colour of its own, the same in every view (label gl).
// The boards are simulated boards 3 and 2 in slots 0 and 1: both hear
// neighbour 1 (board 3 also hears 2; board 3 itself only listens), so the
// two views of neighbour 1 must differ in colour, and selecting
// board 2's view of it while the 3D view shows board 3's frame offers the
// other frame. The 3D view's captions do not overlap in a narrow view, and
// the geometry preview shows the whole array.

#include "ArrayGeometry.h"
#include "BoardHealthView.h"
#include "CameraState.h"
#include "Carrier.h"
#include "LogPanel.h"
#include "MainWindow.h"
#include "MessageInspector.h"
#include "NeighbourTable.h"
#include "NeighbourTableModel.h"
#include "PipelineHost.h"
#include "SceneNeighbours.h"
#include "SceneView.h"
#include "SimLink.h"
#include "StationState.h"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QHeaderView>
#include <QLabel>
#include <QRegularExpression>
#include <QTableView>
#include <QTabWidget>
#include <QTableWidget>
#include <QTest>
#include <QToolBar>
#include <QTreeWidget>

#include <cmath>
#include <map>
#include <memory>

using namespace reloki;

namespace {

constexpr int kTimeoutMs = 40000;
constexpr NeighbourKey kBoard3Hears1{0, 1};
constexpr NeighbourKey kBoard3Hears2{0, 2};
constexpr NeighbourKey kBoard2Hears1{1, 1};

struct Station {
    StationState state;
    PipelineHost pipeline{state};
    std::unique_ptr<MainWindow> window;

    Station()
    {
        sim::SimLinkSettings settings;
        for (std::uint16_t id : {3, 2}) {
            settings.boardId = id;
            pipeline.addSimulatedBoard(settings);
        }
        window = std::make_unique<MainWindow>(StationOptions{}, state, pipeline, SceneBackend::OpenGl);
        window->resize(1600, 1000);
        window->show();
    }
    ~Station()
    {
        window.reset();
        pipeline.shutdown();
    }
    NeighbourTable &table() const { return *window->findChild<NeighbourTable *>(QStringLiteral("neighbourTable")); }
    QCheckBox *rateLegend(const NeighbourKey &key) const
    {
        return window->findChild<QCheckBox *>(QStringLiteral("rateLegend%1_%2").arg(key.slot).arg(key.neighbourId));
    }
    /// The neighbours not yet in the table or the rates legend, as "slot:id".
    QString missing() const
    {
        QStringList keys;
        for (const NeighbourKey &key : {kBoard3Hears1, kBoard3Hears2, kBoard2Hears1})
            if (table().model()->rowOf(key) < 0 || !rateLegend(key))
                keys << QStringLiteral("%1:%2%3")
                            .arg(key.slot)
                            .arg(key.neighbourId)
                            .arg(rateLegend(key) ? QString() : QStringLiteral(" (no rate)"));
        return keys.join(QStringLiteral(", "));
    }
    bool hearsAll() const { return missing().isEmpty(); }
    /// Picks `key`'s row in the Neighbours table with the mouse.
    void clickInTable(const NeighbourKey &key) const
    {
        QTableView *view = table().view();
        const QModelIndex index = view->model()->index(table().model()->rowOf(key), NeighbourTableModel::IdColumn);
        view->scrollTo(index);
        QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, view->visualRect(index).center());
    }
    QColor chipColour(const NeighbourKey &key) const
    {
        const QModelIndex index = table().model()->index(table().model()->rowOf(key), NeighbourTableModel::IdColumn);
        return table().model()->data(index, Qt::DecorationRole).value<QColor>();
    }
    QColor markerColour(const NeighbourKey &key) const
    {
        for (const NeighbourMarker &marker :
             SceneNeighbours::markers(window->lastSnapshot(), key.slot, std::nullopt, 10.0))
            if (marker.neighbourId == key.neighbourId)
                return marker.colour;
        return {};
    }
};

QString text(const QLabel *label) { return label ? label->text() + QLatin1Char(' ') + label->toolTip() : QString(); }

/// A slot number where a board id belongs: "slot", "board 0" or "board 1"
/// (no board here has id 0 or 1), "N1@0".
bool namesASlot(const QString &text)
{
    static const QRegularExpression slotWords(QStringLiteral("\\bslot\\b|\\bboard [01]\\b|@\\d"),
                                              QRegularExpression::CaseInsensitiveOption);
    return slotWords.match(text).hasMatch();
}

} // namespace

class TestStationBoardIdentity : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void everyViewNamesTheBoardIdAndEveryNeighbourHasItsOwnColour();
    void selectingANeighbourOfAnotherBoardOffersItsFrame();
    void theCaptionsOfANarrowViewDoNotOverlap();
    void theGeometryPreviewShowsTheWholeArray();
};

void TestStationBoardIdentity::initTestCase()
{
    QString reason;
    QVERIFY2(SceneView::isSupported(&reason), qPrintable(reason));
}

void TestStationBoardIdentity::everyViewNamesTheBoardIdAndEveryNeighbourHasItsOwnColour()
{
    Station station;
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY2_WITH_TIMEOUT(station.hearsAll(), qPrintable(station.missing()), kTimeoutMs);

    // The log: each board's lines under its board id.
    auto *log = window.findChild<LogPanel *>();
    QVERIFY(log);
    QTRY_VERIFY_WITH_TIMEOUT(log->shownLines().join(QLatin1Char('\n')).contains(QStringLiteral("[board 3]")) &&
                                 log->shownLines().join(QLatin1Char('\n')).contains(QStringLiteral("[board 2]")),
                             kTimeoutMs);
    for (const QString &line : log->shownLines())
        QVERIFY2(!namesASlot(line.section(QLatin1Char(']'), 0, 0)), qPrintable(line));

    // Board 2's view of neighbour 1, picked in the table with the mouse.
    station.clickInTable(kBoard2Hears1);
    QVERIFY(window.selection().selected() == kBoard2Hears1);

    // Chart headers.
    for (const QString &name : {QStringLiteral("pairPhaseTitle"), QStringLiteral("rangeRateTitle")}) {
        auto *title = window.findChild<QLabel *>(name);
        QVERIFY2(title, qPrintable(name));
        QTRY_VERIFY2_WITH_TIMEOUT(text(title).contains(QStringLiteral("board 2")), qPrintable(text(title)), 5000);
        QVERIFY2(!namesASlot(text(title)), qPrintable(text(title)));
    }

    // The rates legend: the board id, and three colours for three neighbours.
    std::map<QRgb, NeighbourKey> colours;
    for (const NeighbourKey &key : {kBoard3Hears1, kBoard3Hears2, kBoard2Hears1}) {
        QCheckBox *legend = station.rateLegend(key);
        const QString legendText = legend->text() + QLatin1Char(' ') + legend->toolTip();
        QVERIFY2(!namesASlot(legendText), qPrintable(legendText));
        const QString board = key.slot == 0 ? QStringLiteral("board 3") : QStringLiteral("board 2");
        QVERIFY2(legendText.contains(board), qPrintable(legendText));
        const QColor colour = legend->palette().color(QPalette::WindowText);
        QVERIFY2(colours.emplace(colour.rgb(), key).second,
                 qPrintable(QStringLiteral("%1 twice in the rates legend").arg(colour.name())));
        // The same colour in the table's chip and on the 3D marker.
        QCOMPARE(station.chipColour(key).name(), colour.name());
        QTRY_COMPARE_WITH_TIMEOUT(station.markerColour(key).name(), colour.name(), 5000);
    }

    // Tables, the frame picker and the status bar.
    auto *health = window.findChild<BoardHealthView *>();
    QVERIFY(health);
    auto *healthTable = health->findChild<QTableWidget *>();
    QVERIFY(healthTable);
    QStringList headers;
    for (int c = 0; c < healthTable->columnCount(); ++c)
        headers << healthTable->horizontalHeaderItem(c)->text();
    QVERIFY2(headers.contains(QStringLiteral("Board 3")) && headers.contains(QStringLiteral("Board 2")),
             qPrintable(headers.join(QStringLiteral(", "))));
    for (const QString &header : headers)
        QVERIFY2(!namesASlot(header), qPrintable(header));
    auto *messages = window.findChild<MessageInspector *>();
    QVERIFY(messages);
    auto *messageTable = messages->findChild<QTableWidget *>();
    QVERIFY(messageTable && messageTable->rowCount() > 0);
    QTRY_VERIFY_WITH_TIMEOUT(messageTable->item(0, 0)->text() == QStringLiteral("3"), 5000);
    auto *frames = window.findChild<QComboBox *>(QStringLiteral("frameBoardCombo"));
    // Each board's own frame, then the swarm in each board's frame.
    QVERIFY(frames && frames->count() == 4);
    QCOMPARE(frames->itemText(3), QStringLiteral("Swarm (in board 2's frame)"));
    for (int i = 0; i < frames->count(); ++i)
        QVERIFY2(!namesASlot(frames->itemText(i)), qPrintable(frames->itemText(i)));
    QVERIFY2(!namesASlot(window.connectionStatusText()), qPrintable(window.connectionStatusText()));
    auto *connections = window.findChild<QTreeWidget *>(QStringLiteral("boardList"));
    QVERIFY(connections && connections->topLevelItemCount() == 2);
    for (int c = 0; c < connections->columnCount(); ++c)
        QVERIFY2(!namesASlot(connections->headerItem()->text(c)), qPrintable(connections->headerItem()->text(c)));
    // The first column is the row's colour, not a slot number.
    for (int item = 0; item < 2; ++item)
        QVERIFY2(connections->topLevelItem(item)->text(0).isEmpty(),
                 qPrintable(connections->topLevelItem(item)->text(0)));

    // The wizards' board pickers.
    for (const auto &[action, picker] :
         {std::pair{"calibrateAction", "calibrationBoard"}, std::pair{"sweepAction", "sweepBoard"}}) {
        window.findChild<QAction *>(QLatin1String(action))->trigger();
        auto *boards = window.findChild<QComboBox *>(QLatin1String(picker));
        QVERIFY2(boards, picker);
        QTRY_VERIFY_WITH_TIMEOUT(boards->count() >= 2, 5000);
        for (int i = 0; i < boards->count(); ++i)
            QVERIFY2(!namesASlot(boards->itemText(i)) && boards->itemText(i).contains(QStringLiteral("Board")),
                     qPrintable(boards->itemText(i)));
    }
}

void TestStationBoardIdentity::selectingANeighbourOfAnotherBoardOffersItsFrame()
{
    Station station;
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY2_WITH_TIMEOUT(station.hearsAll(), qPrintable(station.missing()), kTimeoutMs);
    QCOMPARE(window.selection().frameSlot(), 0);

    auto *offer = window.findChild<QAction *>(QStringLiteral("frameSwitchAction"));
    QVERIFY(offer);
    // A neighbour of the frame board: nothing to offer.
    window.selection().select(kBoard3Hears2);
    window.refreshViews();
    QVERIFY(!offer->isVisible());

    station.clickInTable(kBoard2Hears1);
    QVERIFY(window.selection().selected() == kBoard2Hears1);
    QTRY_VERIFY_WITH_TIMEOUT(offer->isVisible(), 5000);
    QVERIFY2(offer->text().contains(QStringLiteral("board 2")), qPrintable(offer->text()));
    QVERIFY2(!namesASlot(offer->text() + offer->toolTip()), qPrintable(offer->text()));

    auto *toolBar = window.findChild<QToolBar *>(QStringLiteral("sceneToolBar"));
    QVERIFY(toolBar);
    // The toolbar lays out its buttons from the event loop.
    QTRY_VERIFY_WITH_TIMEOUT(toolBar->widgetForAction(offer) && toolBar->widgetForAction(offer)->isVisible(), 5000);
    QWidget *button = toolBar->widgetForAction(offer);
    QTest::mouseClick(button, Qt::LeftButton);
    QCOMPARE(window.selection().frameSlot(), 1);
    QVERIFY(window.selection().selected() == kBoard2Hears1);
    QTRY_VERIFY_WITH_TIMEOUT(window.sceneView()->isNeighbourHighlighted(1, 1), 10000);
    auto *frames = window.findChild<QComboBox *>(QStringLiteral("frameBoardCombo"));
    QVERIFY2(frames->currentText().startsWith(QStringLiteral("Board 2")), qPrintable(frames->currentText()));
    QTRY_VERIFY_WITH_TIMEOUT(!offer->isVisible(), 5000);
}

void TestStationBoardIdentity::theCaptionsOfANarrowViewDoNotOverlap()
{
    Station station;
    MainWindow &window = *station.window;
    window.resize(1366, 768);
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    SceneView *scene = window.sceneView();
    // The frame caption, the frame convention and the array's caption.
    QTRY_VERIFY_WITH_TIMEOUT(scene->arrayDisplayScale() > 1.0 && station.hearsAll(), kTimeoutMs);
    for (const int width : {scene->width(), 420, 300}) {
        scene->setMinimumWidth(width);
        scene->setMaximumWidth(width);
        QTRY_COMPARE_WITH_TIMEOUT(scene->width(), width, 5000);
        scene->grabFramebuffer();
        const std::vector<QRect> captions = scene->captionRects();
        QVERIFY2(captions.size() >= 3, qPrintable(QString::number(captions.size())));
        for (std::size_t i = 0; i < captions.size(); ++i) {
            QVERIFY2(scene->rect().contains(captions[i]),
                     qPrintable(QStringLiteral("width %1: caption %2 at %3,%4 %5x%6 leaves the view of %7x%8")
                                    .arg(width)
                                    .arg(i)
                                    .arg(captions[i].x())
                                    .arg(captions[i].y())
                                    .arg(captions[i].width())
                                    .arg(captions[i].height())
                                    .arg(scene->width())
                                    .arg(scene->height())));
            for (std::size_t j = i + 1; j < captions.size(); ++j)
                QVERIFY2(!captions[i].intersects(captions[j]),
                         qPrintable(QStringLiteral("width %1: captions %2 and %3 overlap").arg(width).arg(i).arg(j)));
        }
    }
}

void TestStationBoardIdentity::theGeometryPreviewShowsTheWholeArray()
{
    Station station;
    MainWindow &window = *station.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    auto *dock = window.findChild<QDockWidget *>(QStringLiteral("boardConfigDock"));
    QVERIFY(dock);
    dock->raise();
    auto *tabs = window.findChild<QTabWidget *>(QStringLiteral("configTabs"));
    QVERIFY(tabs);
    tabs->setCurrentIndex(1);
    auto *preview = window.findChild<SceneView *>(QStringLiteral("geometryPreview"));
    QVERIFY(preview);
    QTRY_VERIFY_WITH_TIMEOUT(preview->isVisible() && preview->arrayDisplayScale() > 1.0, kTimeoutMs);
    QTest::qWait(200);

    // Where each drawn antenna lands in the preview, from its camera.
    const CameraState camera = preview->cameraState();
    const Eigen::Vector3d position(camera.position.data());
    const Eigen::Vector3d forward = (Eigen::Vector3d(camera.focalPoint.data()) - position).normalized();
    const Eigen::Vector3d right = forward.cross(Eigen::Vector3d(camera.viewUp.data())).normalized();
    const Eigen::Vector3d up = right.cross(forward);
    const double tanHalf = std::tan(camera.viewAngleDeg * M_PI / 360.0);
    const double aspect = double(preview->width()) / double(preview->height());
    const ArrayGeometry array = *ArrayGeometry::rta(*Carrier::forChannel(5));
    double span = 0.0;
    for (const Eigen::Vector3d &antenna : array.positions()) {
        const Eigen::Vector3d v = antenna * preview->arrayDisplayScale() - position;
        const double depth = v.dot(forward);
        QVERIFY2(depth > 0.0, "an antenna behind the camera");
        const double x = v.dot(right) / (depth * tanHalf * aspect);
        const double y = v.dot(up) / (depth * tanHalf);
        QVERIFY2(std::abs(x) < 0.85 && std::abs(y) < 0.85,
                 qPrintable(QStringLiteral("an antenna at (%1, %2) of the preview").arg(x).arg(y)));
        span = std::max({span, std::abs(x), std::abs(y)});
    }
    // Fitted, not lost in the distance.
    QVERIFY2(span > 0.3, qPrintable(QString::number(span)));
}

QTEST_MAIN(TestStationBoardIdentity)
#include "test_station_board_identity.moc"
