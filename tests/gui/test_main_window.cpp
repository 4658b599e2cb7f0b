// MainWindow with the placeholder scene (offscreen platform): menus, status,
// the pairs dock and layout files.

#include "ArrayGeometry.h"
#include "ArrayPairsModel.h"
#include "ArrayPairsTable.h"
#include "CameraState.h"
#include "Carrier.h"
#include "CovarianceMapView.h"
#include "FoxgloveDialog.h"
#include "MainWindow.h"
#include "PipelineHost.h"
#include "StationState.h"

#include <QAction>
#include <QFile>
#include <QApplication>
#include <QTimer>
#include <QMessageBox>
#include <QNetworkRequest>
#include <QSignalSpy>
#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QMenu>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QLineEdit>
#include <QTcpServer>
#include <QWebSocket>
#include <QTemporaryDir>
#include <QTableWidget>
#include <QTest>
#include <QTextBrowser>
#include <QToolBar>
#include <QWidgetAction>

using namespace reloki;

Q_DECLARE_METATYPE(Qt::DockWidgetArea)

namespace {

ArrayGeometry rta()
{
    auto array = ArrayGeometry::rta(*Carrier::forChannel(5));
    if (!array)
        qFatal("rta: %s", array.error().c_str());
    return *array;
}

StationOptions withPorts(const QStringList &ports)
{
    StationOptions options;
    options.ports = ports;
    return options;
}

/// A port free now (the station binds it next).
quint16 freePort()
{
    QTcpServer probe;
    if (!probe.listen(QHostAddress::LocalHost, 0))
        qFatal("no free port");
    return probe.serverPort();
}

} // namespace

class TestMainWindow : public QObject {
    Q_OBJECT
private slots:
    void init();
    void constructsWithPlaceholder();
    void saysNoBoardIsConnected();
    void namesRequestedPortsHonestly();
    void aSourceDescriptionNamesItInTheTitleAndTheStatusBar();
    void showsTheArrayInItsDock();
    void layoutRoundTripsTheDock_data();
    void layoutRoundTripsTheDock();
    void layoutKeepsTheCameraWithoutAView();
    void rejectsBadLayoutFiles_data();
    void rejectsBadLayoutFiles();
    void grabsTheWindow();
    void toolsOpensTheCovarianceMapsAndTheLayoutKeepsTheirSettings();
    void theEstimatorAndTrackChoicesAreInTheViewMenuAndTheLayout();
    void helpOffersTheDocumentationAndTheShortcutsAndEveryToolbarButtonSaysWhatItDoes();
    void servesToFoxgloveFromTheViewMenuAndSaysWhenThePortIsTaken();

private:
    QTemporaryDir m_dir;
    // A pipeline with no boards: the window's wiring without any data.
    StationState m_state;
    std::unique_ptr<PipelineHost> m_pipeline = std::make_unique<PipelineHost>(m_state);
};

void TestMainWindow::init() { QVERIFY(m_dir.isValid()); }

void TestMainWindow::constructsWithPlaceholder()
{
    MainWindow window(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder,
                      QStringLiteral("test platform"));
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));

    QVERIFY(window.sceneView() == nullptr);
    QCOMPARE(window.centralWidget()->objectName(), QStringLiteral("scenePlaceholder"));
    auto *placeholder = qobject_cast<QLabel *>(window.centralWidget());
    QVERIFY(placeholder);
    QVERIFY(placeholder->text().contains(QStringLiteral("test platform")));

    QCOMPARE(window.windowTitle(), QStringLiteral("ReLoki Station — simulated boards (paper scenario)"));
    for (const char *name : {"resetViewAction", "topViewAction", "frontViewAction", "sideViewAction"}) {
        auto *action = window.findChild<QAction *>(QLatin1String(name));
        QVERIFY2(action, name);
        QVERIFY2(!action->isEnabled(), name);
    }
    for (const char *name : {"saveLayoutAction", "loadLayoutAction", "quitAction"}) {
        auto *action = window.findChild<QAction *>(QLatin1String(name));
        QVERIFY2(action && action->isEnabled(), name);
    }
    QCOMPARE(window.pairsDock()->objectName(), QStringLiteral("arrayPairsDock"));
    QCOMPARE(window.dockWidgetArea(window.pairsDock()), Qt::RightDockWidgetArea);
}

void TestMainWindow::saysNoBoardIsConnected()
{
    MainWindow window(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
    QVERIFY2(window.connectionStatusText().startsWith(QStringLiteral("Simulated boards (paper scenario) — 0 of 0")),
             qPrintable(window.connectionStatusText()));
    auto *status = window.findChild<QLabel *>(QStringLiteral("connectionStatus"));
    QVERIFY(status);
    QCOMPARE(status->text(), window.connectionStatusText());
}

void TestMainWindow::namesRequestedPortsHonestly()
{
    MainWindow window(withPorts({QStringLiteral("/dev/ttyACM0")}), m_state, *m_pipeline, SceneBackend::Placeholder);
    QCOMPARE(window.windowTitle(), QStringLiteral("ReLoki Station — /dev/ttyACM0"));
    const QString status = window.connectionStatusText();
    QVERIFY2(status.contains(QStringLiteral("/dev/ttyACM0")), qPrintable(status));
    QVERIFY2(status.startsWith(QStringLiteral("Ports /dev/ttyACM0")), qPrintable(status));
    QVERIFY2(!status.contains(QStringLiteral("simulated"), Qt::CaseInsensitive), qPrintable(status));

    StationOptions simulated = withPorts({QStringLiteral("/dev/ttyACM0")});
    simulated.simulate = true;
    MainWindow both(simulated, m_state, *m_pipeline, SceneBackend::Placeholder);
    QCOMPARE(both.windowTitle(), QStringLiteral("ReLoki Station — simulated boards (paper scenario)"));
}

void TestMainWindow::aSourceDescriptionNamesItInTheTitleAndTheStatusBar()
{
    // The bench runs another scenario than the paper's: neither bar may
    // still say "paper scenario".
    MainWindow window(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
    window.setSourceDescription(QStringLiteral("bench: 16 neighbours at 50 RPP/s on 1 board"));
    window.refreshViews();
    QCOMPARE(window.windowTitle(), QStringLiteral("ReLoki Station — bench: 16 neighbours at 50 RPP/s on 1 board"));
    const QString status = window.connectionStatusText();
    QVERIFY2(status.startsWith(QStringLiteral("Bench: 16 neighbours at 50 RPP/s on 1 board — 0 of 0")),
             qPrintable(status));
    QVERIFY2(!status.contains(QStringLiteral("paper scenario")), qPrintable(status));
}

void TestMainWindow::showsTheArrayInItsDock()
{
    MainWindow window(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
    window.setBoardArray(rta(), QStringLiteral("the simulated boards' array"));
    QCOMPARE(window.pairsTable()->model()->rowCount(), 6);
    QCOMPARE(window.pairsDock()->widget(), window.pairsTable());
}

void TestMainWindow::layoutRoundTripsTheDock_data()
{
    QTest::addColumn<Qt::DockWidgetArea>("area");
    QTest::addColumn<bool>("hidden");
    QTest::addColumn<bool>("floating");
    QTest::newRow("left") << Qt::LeftDockWidgetArea << false << false;
    QTest::newRow("bottom") << Qt::BottomDockWidgetArea << false << false;
    QTest::newRow("hidden on the right") << Qt::RightDockWidgetArea << true << false;
    QTest::newRow("floating") << Qt::LeftDockWidgetArea << false << true;
}

void TestMainWindow::layoutRoundTripsTheDock()
{
    QFETCH(Qt::DockWidgetArea, area);
    QFETCH(bool, hidden);
    QFETCH(bool, floating);
    const QString path =
        m_dir.filePath(QStringLiteral("layout-%1.ini").arg(QString::fromLatin1(QTest::currentDataTag())));

    {
        MainWindow source(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
        source.show();
        QVERIFY(QTest::qWaitForWindowExposed(&source));
        source.addDockWidget(area, source.pairsDock());
        source.pairsDock()->setFloating(floating);
        source.pairsDock()->setVisible(!hidden);
        QString error;
        QVERIFY2(source.saveLayoutFile(path, &error), qPrintable(error));
    }

    MainWindow target(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
    target.show();
    QVERIFY(QTest::qWaitForWindowExposed(&target));
    QCOMPARE(target.dockWidgetArea(target.pairsDock()), Qt::RightDockWidgetArea);
    QVERIFY(!target.pairsDock()->isHidden());

    QString error;
    QVERIFY2(target.loadLayoutFile(path, &error), qPrintable(error));
    QCOMPARE(target.pairsDock()->isHidden(), hidden);
    QCOMPARE(target.pairsDock()->isFloating(), floating);
    if (!floating)
        QCOMPARE(target.dockWidgetArea(target.pairsDock()), area);
}

void TestMainWindow::layoutKeepsTheCameraWithoutAView()
{
    CameraState camera;
    camera.position = {-3.0, -4.0, 5.0};
    camera.focalPoint = {1.0, 0.5, 0.0};
    camera.viewUp = {0.0, 0.0, 1.0};
    camera.viewAngleDeg = 35.0;
    const QString in = m_dir.filePath(QStringLiteral("with-camera.ini"));
    {
        MainWindow source(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
        QSettings settings(in, QSettings::IniFormat);
        source.saveLayout(settings);
        settings.setValue(QStringLiteral("scene/camera"), camera.toByteArray());
    }

    MainWindow window(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
    QString error;
    QVERIFY2(window.loadLayoutFile(in, &error), qPrintable(error));
    const QString out = m_dir.filePath(QStringLiteral("saved-again.ini"));
    QVERIFY2(window.saveLayoutFile(out, &error), qPrintable(error));

    const QSettings saved(out, QSettings::IniFormat);
    const auto kept = CameraState::fromByteArray(saved.value(QStringLiteral("scene/camera")).toByteArray());
    QVERIFY(kept);
    QCOMPARE(*kept, camera);
}

void TestMainWindow::rejectsBadLayoutFiles_data()
{
    QTest::addColumn<QString>("content");
    QTest::addColumn<QString>("messagePart");
    QTest::newRow("not a layout") << QStringLiteral("[other]\nkey=1\n") << QStringLiteral("no station layout");
    QTest::newRow("future format") << QStringLiteral("[layout]\nformat=99\n") << QStringLiteral("format 99");
    QTest::newRow("bad panel state") << QStringLiteral("[layout]\nformat=1\n[window]\nstate=@ByteArray(garbage)\n")
                                     << QStringLiteral("panel layout");
    QTest::newRow("bad camera") << QStringLiteral("[layout]\nformat=1\n[scene]\ncamera=@ByteArray(xyz)\n")
                                << QStringLiteral("camera");
    // A typo in a switch or an id is named, not read as on or as nothing.
    QTest::newRow("bad switch") << QStringLiteral("[layout]\nformat=1\n[scene]\nuprightBoards=maybe\n")
                                << QStringLiteral("scene/uprightBoards is \"maybe\", not true or false");
    QTest::newRow("bad map switch") << QStringLiteral("[layout]\nformat=1\n[scene]\ntopDownMap=yes please\n")
                                    << QStringLiteral("scene/topDownMap");
    QTest::newRow("bad track switch") << QStringLiteral("[layout]\nformat=1\n[scene]\nfilteredTracks=2\n")
                                      << QStringLiteral("scene/filteredTracks is \"2\"");
    QTest::newRow("bad reference") << QStringLiteral("[layout]\nformat=1\n[scene]\nswarmReference=abc\n")
                                   << QStringLiteral("scene/swarmReference is \"abc\", not a board id");
    QTest::newRow("reference too large") << QStringLiteral("[layout]\nformat=1\n[scene]\nswarmReference=70000\n")
                                         << QStringLiteral("not a board id");
    QTest::newRow("unknown estimator") << QStringLiteral("[layout]\nformat=1\n[estimate]\nmethod=fastest\n")
                                       << QStringLiteral("estimate/method \"fastest\" is not an estimator");
}

void TestMainWindow::rejectsBadLayoutFiles()
{
    QFETCH(QString, content);
    QFETCH(QString, messagePart);
    const QString path = m_dir.filePath(QStringLiteral("bad.ini"));
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly | QIODevice::Truncate));
    file.write(content.toUtf8());
    file.close();

    MainWindow window(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
    window.addDockWidget(Qt::LeftDockWidgetArea, window.pairsDock());
    QString error;
    QVERIFY(!window.loadLayoutFile(path, &error));
    QVERIFY2(error.contains(messagePart), qPrintable(error));
    QVERIFY2(error.contains(path), qPrintable(error));
    // Nothing was applied.
    QCOMPARE(window.dockWidgetArea(window.pairsDock()), Qt::LeftDockWidgetArea);

    QVERIFY(!window.loadLayoutFile(m_dir.filePath(QStringLiteral("missing.ini")), &error));
    QVERIFY2(error.contains(QStringLiteral("does not exist")), qPrintable(error));
}

void TestMainWindow::grabsTheWindow()
{
    MainWindow window(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
    window.setBoardArray(rta(), QString());
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    const QImage image = window.grabWindowImage();
    QVERIFY(!image.isNull());
    QCOMPARE(image.size(), window.size() * window.devicePixelRatio());
    QVERIFY(window.grabSceneImage().isNull());
}

void TestMainWindow::toolsOpensTheCovarianceMapsAndTheLayoutKeepsTheirSettings()
{
    const QString path = m_dir.filePath(QStringLiteral("layout-covariance-maps.ini"));
    {
        MainWindow source(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
        source.show();
        QVERIFY(QTest::qWaitForWindowExposed(&source));
        CovarianceMapView *maps = source.covarianceMapView();
        QVERIFY(maps && !maps->isVisible());
        auto *action = source.findChild<QAction *>(QStringLiteral("covarianceMapsAction"));
        QVERIFY(action && action->isEnabled());
        action->trigger();
        QVERIFY(maps->isVisible() && maps->isWindow());
        maps->findChild<QComboBox *>(QStringLiteral("covarianceMapMetric"))->setCurrentIndex(5);
        maps->findChild<QComboBox *>(QStringLiteral("covarianceMapScale"))->setCurrentIndex(2);
        QCOMPARE(maps->heatmap()->metric(), CovarianceHeatmap::Metric::Log10DetCov);
        QString error;
        QVERIFY2(source.saveLayoutFile(path, &error), qPrintable(error));
    }
    MainWindow target(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
    QString error;
    QVERIFY2(target.loadLayoutFile(path, &error), qPrintable(error));
    QCOMPARE(target.covarianceMapView()->heatmap()->metric(), CovarianceHeatmap::Metric::Log10DetCov);
    QCOMPARE(target.covarianceMapView()->heatmap()->scale(), CovarianceHeatmap::Scale::Log);
}

void TestMainWindow::theEstimatorAndTrackChoicesAreInTheViewMenuAndTheLayout()
{
    const QString path = m_dir.filePath(QStringLiteral("layout-estimator.ini"));
    {
        MainWindow source(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
        QCOMPARE(source.stationMethod(), StationMethod::BoardSetting);
        for (const char *name : {"estimator_board-setting", "estimator_exact", "estimator_paper", "estimator_ml",
                                 "estimator_board", "openCorrectionAction", "filteredTracksAction", "ellipsoidsAction"})
            QVERIFY2(source.findChild<QAction *>(QLatin1String(name)), name);
        auto *ellipsoids = source.findChild<QAction *>(QStringLiteral("ellipsoidsAction"));
        QVERIFY(!ellipsoids->isEnabled()); // only with filtered tracks
        source.findChild<QAction *>(QStringLiteral("estimator_ml"))->trigger();
        QCOMPARE(source.stationMethod(), StationMethod::Ml);
        QVERIFY(!source.findChild<QAction *>(QStringLiteral("estimator_exact"))->isChecked());
        source.findChild<QAction *>(QStringLiteral("filteredTracksAction"))->trigger();
        QVERIFY(ellipsoids->isEnabled());
        ellipsoids->trigger();
        QVERIFY(source.trackDisplay().filtered && source.trackDisplay().ellipsoids);
        QString error;
        QVERIFY2(source.saveLayoutFile(path, &error), qPrintable(error));
    }
    MainWindow target(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
    QString error;
    QVERIFY2(target.loadLayoutFile(path, &error), qPrintable(error));
    QCOMPARE(target.stationMethod(), StationMethod::Ml);
    QVERIFY(target.trackDisplay().filtered && target.trackDisplay().ellipsoids);

    // A correction table that is no table is a clear error; nothing is applied.
    QSignalSpy failed(&target, &MainWindow::correctionTableFailed);
    const QString bad = m_dir.filePath(QStringLiteral("not-a-table.json"));
    {
        QFile file(bad);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write("{\"format_version\": 99}");
    }
    // The warning box that follows: closed as a user would.
    QTimer closer;
    connect(&closer, &QTimer::timeout, [] {
        for (QWidget *widget : QApplication::topLevelWidgets())
            if (auto *box = qobject_cast<QMessageBox *>(widget); box && box->isVisible())
                box->accept();
    });
    closer.start(50);
    target.openCorrectionTable(bad);
    QTRY_COMPARE_WITH_TIMEOUT(failed.count(), 1, 10000);
    QTRY_VERIFY_WITH_TIMEOUT(!QApplication::activeModalWidget(), 5000);
    QVERIFY2(failed.at(0).at(0).toString().contains(QStringLiteral("not-a-table.json")),
             qPrintable(failed.at(0).at(0).toString()));
}

void TestMainWindow::helpOffersTheDocumentationAndTheShortcutsAndEveryToolbarButtonSaysWhatItDoes()
{
    MainWindow window(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    auto *help = window.findChild<QMenu *>(QStringLiteral("helpMenu"));
    QVERIFY(help);
    QStringList entries;
    for (const QAction *action : help->actions())
        entries << action->objectName();
    for (const char *name : {"documentationAction", "shortcutsAction", "aboutAction"})
        QVERIFY2(entries.contains(QLatin1String(name)), qPrintable(entries.join(QLatin1Char(' '))));

    // The documentation is read from docs/, no network needed.
    help->findChild<QAction *>(QStringLiteral("documentationAction"))->trigger();
    auto *browser = window.findChild<QTextBrowser *>(QStringLiteral("documentationBrowser"));
    QVERIFY(browser);
    QVERIFY2(browser->toPlainText().contains(QStringLiteral("reloki-station: the station window")),
             qPrintable(browser->toPlainText().left(200)));
    browser->window()->close();

    help->findChild<QAction *>(QStringLiteral("shortcutsAction"))->trigger();
    auto *table = window.findChild<QTableWidget *>(QStringLiteral("shortcutsTable"));
    QVERIFY(table);
    QStringList shortcuts;
    for (int row = 0; row < table->rowCount(); ++row)
        shortcuts << table->item(row, 0)->text() + QStringLiteral(" = ") + table->item(row, 1)->text();
    for (const char *expected :
         {"Ctrl+Shift+S = Save layout…", "Ctrl+R = Record", "Home = Reset view", "Esc = Clear selection"})
        QVERIFY2(shortcuts.contains(QString::fromUtf8(expected)), qPrintable(shortcuts.join(QStringLiteral(", "))));
    table->window()->close();

    // A tooltip that says more than the button's own text.
    for (const QToolBar *bar : window.findChildren<QToolBar *>()) {
        for (const QAction *action : bar->actions()) {
            if (action->isSeparator() || qobject_cast<const QWidgetAction *>(action))
                continue;
            QString text = action->text();
            text.remove(QLatin1Char('&'));
            QVERIFY2(!action->toolTip().isEmpty() && action->toolTip() != text,
                     qPrintable(bar->windowTitle() + QStringLiteral(": ") + text));
        }
    }
}

void TestMainWindow::servesToFoxgloveFromTheViewMenuAndSaysWhenThePortIsTaken()
{
    MainWindow window(StationOptions{}, m_state, *m_pipeline, SceneBackend::Placeholder);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    auto *serve = window.findChild<QAction *>(QStringLiteral("serveFoxgloveAction"));
    QVERIFY(serve && serve->isEnabled());
    serve->trigger();
    FoxgloveDialog *dialog = window.foxgloveDialog();
    QVERIFY(dialog && dialog->isVisible());
    auto *address = dialog->findChild<QLineEdit *>(QStringLiteral("foxgloveAddress"));
    auto *port = dialog->findChild<QSpinBox *>(QStringLiteral("foxglovePort"));
    auto *warning = dialog->findChild<QLabel *>(QStringLiteral("foxgloveWarning"));
    auto *start = dialog->findChild<QPushButton *>(QStringLiteral("foxgloveStart"));
    auto *stop = dialog->findChild<QPushButton *>(QStringLiteral("foxgloveStop"));
    auto *state = dialog->findChild<QLabel *>(QStringLiteral("foxgloveState"));
    auto *clients = dialog->findChild<QLabel *>(QStringLiteral("foxgloveClients"));
    auto *status = window.findChild<QLabel *>(QStringLiteral("foxgloveStatus"));
    QVERIFY(address && port && warning && start && stop && state && clients && status);
    QCOMPARE(address->text(), QStringLiteral("127.0.0.1"));
    QVERIFY(!warning->isVisible());
    QVERIFY(start->isEnabled() && !stop->isEnabled());

    // Another address than loopback is served only with the warning in view;
    // one that is not an address cannot be started.
    address->clear();
    QTest::keyClicks(address, QStringLiteral("0.0.0.0"));
    QVERIFY(warning->isVisible());
    QVERIFY2(warning->text().contains(QStringLiteral("anyone on that network")), qPrintable(warning->text()));
    address->clear();
    QTest::keyClicks(address, QStringLiteral("my laptop"));
    QVERIFY(warning->isVisible() && !start->isEnabled());
    address->clear();
    QTest::keyClicks(address, QStringLiteral("127.0.0.1"));
    QVERIFY(!warning->isVisible() && start->isEnabled());

    // A port in use: the error names it and nothing serves.
    QTcpServer taken;
    QVERIFY(taken.listen(QHostAddress::LocalHost, 0));
    port->setValue(taken.serverPort());
    QTest::mouseClick(start, Qt::LeftButton);
    const QString takenPort = QStringLiteral("port %1").arg(taken.serverPort());
    QTRY_VERIFY2_WITH_TIMEOUT(state->text().contains(takenPort), qPrintable(state->text()), 30000);
    QVERIFY(start->isEnabled() && !stop->isEnabled() && !status->isVisible());

    // A free port: served until Stop, the client counted in the dialog and the status bar.
    const quint16 free = freePort();
    port->setValue(free);
    QTest::mouseClick(start, Qt::LeftButton);
    const QString url = QStringLiteral("ws://127.0.0.1:%1").arg(free);
    QTRY_COMPARE_WITH_TIMEOUT(status->text(), QStringLiteral("Serving Foxglove on %1 · 0 clients").arg(url), 30000);
    QVERIFY(status->isVisible() && stop->isEnabled() && !start->isEnabled());
    QWebSocket client;
    QSignalSpy disconnected(&client, &QWebSocket::disconnected);
    QNetworkRequest request{QUrl(url)};
    request.setRawHeader("Sec-WebSocket-Protocol", "foxglove.websocket.v1");
    client.open(request);
    QTRY_COMPARE_WITH_TIMEOUT(status->text(), QStringLiteral("Serving Foxglove on %1 · 1 client").arg(url), 30000);
    QCOMPARE(clients->text(), QStringLiteral("1"));
    QTest::mouseClick(stop, Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(!status->isVisible(), 30000);
    QTRY_VERIFY_WITH_TIMEOUT(!disconnected.isEmpty(), 30000);
    QVERIFY(start->isEnabled() && !stop->isEnabled());
    QCOMPARE(state->text(), QStringLiteral("Not serving."));
}

QTEST_MAIN(TestMainWindow)
#include "test_main_window.moc"
