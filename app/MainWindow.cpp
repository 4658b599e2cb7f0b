#include "MainWindow.h"

#include "ArrayGeometry.h"
#include "ArrayPairsTable.h"
#include "BoardHealthView.h"
#include "BoardInfo.h"
#include "BoardNames.h"
#include "CalibrationWizard.h"
#include "CameraState.h"
#include "Background.h"
#include "ConfigEditor.h"
#include "ConnectionsPanel.h"
#include "SweepWizard.h"
#include "GeometryEditor.h"
#include "HostClock.h"
#include "LinkCounters.h"
#include "LogPanel.h"
#include "MaskedRowsView.h"
#include "MessageInspector.h"
#include "NeighbourTable.h"
#include "PairPhaseChart.h"
#include "EstimationService.h"
#include "ParameterService.h"
#include "PipelineHost.h"
#include "RangeRateChart.h"
#include "RecordingController.h"
#include "ReplayController.h"
#include "AwayText.h"
#include "SceneNeighbours.h"
#include "SceneView.h"
#include "TimeChartView.h"
#include "ViewExport.h"
#include "WhatIfView.h"

#include <QAction>
#include <QActionGroup>
#include <QCloseEvent>
#include <QComboBox>
#include <QCoreApplication>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QKeySequence>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPixmap>
#include <QProcess>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>

#include <algorithm>
#include <cmath>

namespace reloki {

namespace {

// Port enumeration is cheap but not free; boards are not plugged in faster.
constexpr int kPortsRefreshMs = 2000;
constexpr int kStatusErrorMs = 10000;
constexpr int kStatusMessageMs = 5000;

} // namespace

MainWindow::MainWindow(const StationOptions &options, const StationState &state, PipelineHost &pipeline,
                       SceneBackend backend, const QString &placeholderReason, QWidget *parent)
    : QMainWindow(parent), m_options(options), m_state(state), m_pipeline(pipeline), m_selection(this)
{
    setObjectName(QStringLiteral("stationMainWindow"));
    setWindowTitle(m_options.replaying()
                       ? tr("ReLoki Station — replay of %1").arg(QFileInfo(m_options.replayFile).fileName())
                   : m_options.simulated() ? tr("ReLoki Station — simulated boards (paper scenario)")
                                           : tr("ReLoki Station — %1").arg(m_options.ports.join(QStringLiteral(", "))));
    setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowNestedDocks | QMainWindow::AllowTabbedDocks);
    // The bottom charts take the full width; the side panels stop above them.
    setCorner(Qt::BottomLeftCorner, Qt::BottomDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::BottomDockWidgetArea);

    if (backend == SceneBackend::OpenGl) {
        m_sceneView = new SceneView(this);
        m_sceneView->setObjectName(QStringLiteral("sceneView"));
        setCentralWidget(m_sceneView);
        connect(m_sceneView, &SceneView::neighbourClicked, this, [this](int slot, int neighbourId) {
            m_selection.select(NeighbourKey{slot, static_cast<std::uint16_t>(neighbourId)});
        });
    } else {
        auto *placeholder = new QLabel(this);
        placeholder->setObjectName(QStringLiteral("scenePlaceholder"));
        placeholder->setAlignment(Qt::AlignCenter);
        placeholder->setWordWrap(true);
        placeholder->setText(placeholderReason.isEmpty() ? tr("3D view not available on this platform")
                                                         : tr("3D view not available: %1").arg(placeholderReason));
        placeholder->setAutoFillBackground(true);
        QPalette palette = placeholder->palette();
        palette.setColor(QPalette::Window, SceneView::backgroundTopColor());
        palette.setColor(QPalette::WindowText, QColor(220, 222, 226));
        placeholder->setPalette(palette);
        setCentralWidget(placeholder);
    }

    createSceneToolBar();
    createDocks();
    createConfigEditor();

    m_connectionStatus = new QLabel(this);
    m_connectionStatus->setObjectName(QStringLiteral("connectionStatus"));
    m_connectionStatus->setToolTip(tr("Where the data comes from, how many of the boards are connected (or replaying) "
                                      "and how many neighbours were heard in the last 2 s"));
    statusBar()->addWidget(m_connectionStatus, 1);
    m_counters = new LinkCounters(this);
    statusBar()->addPermanentWidget(m_counters);

    createMenus();
    createRecordingAndReplay();
    createToolsMenu();
    arrangeDefaultLayout();

    connect(&m_selection, &NeighbourSelection::selectionChanged, this, [this] {
        m_autoSelected = true;
        refreshViews();
    });
    connect(&m_selection, &NeighbourSelection::frameSlotChanged, this, [this] {
        updateFrameBoards();
        refreshViews();
    });
    connect(&m_pipeline, &PipelineHost::portsListed, m_connections, &ConnectionsPanel::setPorts);
    connect(m_connections, &ConnectionsPanel::refreshPortsRequested, &m_pipeline, &PipelineHost::listPorts);
    connect(m_connections, &ConnectionsPanel::connectRequested, this, &MainWindow::connectPort);
    connect(m_connections, &ConnectionsPanel::disconnectRequested, this, [this](int slot) {
        if (m_configEditor->confirmBoardDisconnect(slot))
            m_pipeline.closeBoard(slot);
    });
    connect(m_connections, &ConnectionsPanel::moveRequested, &m_pipeline, &PipelineHost::moveBoard);

    m_refreshTimer.setInterval(kRefreshIntervalMs);
    connect(&m_refreshTimer, &QTimer::timeout, this, &MainWindow::refreshViews);
    m_refreshTimer.start();
    m_portsTimer.setInterval(kPortsRefreshMs);
    connect(&m_portsTimer, &QTimer::timeout, &m_pipeline, &PipelineHost::listPorts);
    m_portsTimer.start();
    m_pipeline.listPorts();
    updateStatus();
}

MainWindow::~MainWindow() = default;

QDockWidget *MainWindow::addDock(QWidget *widget, const QString &title, const QString &objectName,
                                 Qt::DockWidgetArea area)
{
    auto *dock = new QDockWidget(title, this);
    dock->setObjectName(objectName);
    dock->setWidget(widget);
    addDockWidget(area, dock);
    m_docks.push_back(dock);
    return dock;
}

template <typename T>
void MainWindow::addView(T *view, const QString &key)
{
    m_views.push_back(View{key, [view](const StationSnapshot &snapshot) { view->refresh(snapshot); }});
    m_layout.addView({key, [view] { return view->saveSettings(); },
                      [view](const QVariantMap &settings) { view->restoreSettings(settings); }});
}

void MainWindow::createDocks()
{
    // Left: where the data comes from and how healthy it is.
    m_connections = new ConnectionsPanel(this);
    m_connectionsDock = addDock(WindowLayout::scrollable(m_connections), tr("Connections"),
                                QStringLiteral("connectionsDock"), Qt::LeftDockWidgetArea);
    addView(m_connections, QStringLiteral("connections"));
    auto *health = new BoardHealthView(this);
    m_healthDock = addDock(health, tr("Board health"), QStringLiteral("boardHealthDock"), Qt::LeftDockWidgetArea);
    addView(health, QStringLiteral("boardHealth"));
    splitDockWidget(m_connectionsDock, m_healthDock, Qt::Vertical);

    // Right: the numbers of the neighbours and of the selected one's solve.
    auto *table = new NeighbourTable(m_selection, this);
    QDockWidget *tableDock =
        addDock(table, tr("Neighbours"), QStringLiteral("neighbourTableDock"), Qt::RightDockWidgetArea);
    addView(table, QStringLiteral("neighbourTable"));
    auto *masked = new MaskedRowsView(m_selection, this);
    m_maskedDock = addDock(masked, tr("Masked rows"), QStringLiteral("maskedRowsDock"), Qt::RightDockWidgetArea);
    addView(masked, QStringLiteral("maskedRows"));
    splitDockWidget(tableDock, m_maskedDock, Qt::Vertical);
    m_pairsTable = new ArrayPairsTable(this);
    m_pairsTable->setObjectName(QStringLiteral("arrayPairsTable"));
    m_pairsDock = addDock(m_pairsTable, tr("Array pairs"), QStringLiteral("arrayPairsDock"), Qt::RightDockWidgetArea);
    tabifyDockWidget(m_maskedDock, m_pairsDock);
    m_maskedDock->raise();

    // Bottom, full width: the time series.
    m_phases = new PairPhaseChart(m_state, m_selection, this);
    m_phasesDock = addDock(m_phases, tr("Pair phases"), QStringLiteral("pairPhaseDock"), Qt::BottomDockWidgetArea);
    addView(m_phases, QStringLiteral("pairPhases"));
    auto *rangeRate = new RangeRateChart(m_state, m_selection, this);
    m_rangeRateDock =
        addDock(rangeRate, tr("Range and rate"), QStringLiteral("rangeRateDock"), Qt::BottomDockWidgetArea);
    addView(rangeRate, QStringLiteral("rangeRate"));
    splitDockWidget(m_phasesDock, m_rangeRateDock, Qt::Horizontal);

    // The raw stream shares the health panel's place: the two charts need
    // the bottom's whole width at 1600 px.
    auto *log = new LogPanel(this);
    m_logDock = addDock(log, tr("Log"), QStringLiteral("logDock"), Qt::LeftDockWidgetArea);
    addView(log, QStringLiteral("log"));
    tabifyDockWidget(m_healthDock, m_logDock);
    auto *inspector = new MessageInspector(this);
    QDockWidget *inspectorDock =
        addDock(inspector, tr("Messages"), QStringLiteral("messageInspectorDock"), Qt::LeftDockWidgetArea);
    addView(inspector, QStringLiteral("messageInspector"));
    tabifyDockWidget(m_logDock, inspectorDock);
    m_healthDock->raise();
}

void MainWindow::createConfigEditor()
{
    // Bottom, behind Range and rate: the board configuration editor. Right,
    // behind Masked rows: what its unwritten edits would do to those rows.
    m_configEditor = new ConfigEditor(m_selection, this);
    m_configDock = addDock(WindowLayout::scrollable(m_configEditor), tr("Board configuration"),
                           QStringLiteral("boardConfigDock"), Qt::BottomDockWidgetArea);
    addView(m_configEditor, QStringLiteral("configEditor"));
    tabifyDockWidget(m_rangeRateDock, m_configDock);
    m_rangeRateDock->raise();
    auto *whatIf = new WhatIfView(m_configEditor->document(), m_selection, this);
    m_whatIfDock = addDock(whatIf, tr("What-if"), QStringLiteral("whatIfDock"), Qt::RightDockWidgetArea);
    addView(whatIf, QStringLiteral("whatIf"));
    tabifyDockWidget(m_pairsDock, m_whatIfDock);
    m_maskedDock->raise();
    connect(whatIf, &WhatIfView::previewRequested, &m_pipeline.estimation(), &EstimationService::setWhatIf);

    // The editor never talks to a board: its requests go to the board's
    // parameter model, and only their outcomes come back to it.
    m_configEditor->document().observe(m_pipeline.parameters());

    if (m_sceneView) {
        // A small 3D view of the array being edited, looking at it from
        // above and in front so that all four antennas and six pairs show,
        // fitted to it.
        auto *preview = new SceneView;
        preview->setObjectName(QStringLiteral("geometryPreview"));
        CameraState camera;
        camera.position = {1.7, -1.2, 1.3};
        camera.viewUp = {0.0, 0.0, 1.0};
        preview->setCameraState(camera);
        preview->setFitsArray(true);
        GeometryEditor *geometry = m_configEditor->geometryEditor();
        connect(geometry, &GeometryEditor::previewArrayChanged, preview, &SceneView::setArray);
        geometry->setPreviewWidget(preview);
    }
}

void MainWindow::closeEvent(QCloseEvent *event)
{
    if (m_configEditor->confirmDiscardPending(tr("Quit")))
        event->accept();
    else
        event->ignore();
}

void MainWindow::createSceneToolBar()
{
    m_sceneToolBar = addToolBar(tr("3D view"));
    m_sceneToolBar->setObjectName(QStringLiteral("sceneToolBar"));
    // Offered while the selected neighbour is another board's, which the
    // frame shown cannot draw; first, so the toolbar's overflow never hides it.
    m_frameSwitch = m_sceneToolBar->addAction(QString(), this, [this] {
        if (m_selection.selected())
            m_selection.setFrameSlot(m_selection.selected()->slot);
    });
    m_frameSwitch->setObjectName(QStringLiteral("frameSwitchAction"));
    m_frameSwitch->setText(tr("Show the hearing board's frame"));
    m_frameSwitch->setToolTip(
        tr("The selected neighbour is heard by another board: show the 3D view in that board's frame"));
    m_frameSwitch->setVisible(false);
    m_sceneToolBar->addWidget(new QLabel(tr(" Frame of "), m_sceneToolBar));
    m_frameBoard = new QComboBox(m_sceneToolBar);
    m_frameBoard->setObjectName(QStringLiteral("frameBoardCombo"));
    m_frameBoard->setToolTip(tr("Which board's frame the 3D view shows"));
    m_frameBoard->setSizeAdjustPolicy(QComboBox::AdjustToContents);
    m_frameBoard->setMinimumContentsLength(18);
    m_sceneToolBar->addWidget(m_frameBoard);
    connect(m_frameBoard, &QComboBox::activated, this, &MainWindow::chooseFrame);
    createSwarmControls();
    m_sceneToolBar->addSeparator();
    m_sceneToolBar->addWidget(new QLabel(tr(" Trail "), m_sceneToolBar));
    m_trailSeconds = new QDoubleSpinBox(m_sceneToolBar);
    m_trailSeconds->setObjectName(QStringLiteral("trailSecondsSpin"));
    m_trailSeconds->setRange(0.0, StationOptions::kMaxTrailS);
    m_trailSeconds->setDecimals(0);
    m_trailSeconds->setSingleStep(5.0);
    m_trailSeconds->setSuffix(tr(" s"));
    m_trailSeconds->setValue(kDefaultTrailS);
    m_trailSeconds->setToolTip(tr("Length of the neighbours' trails in the 3D view (0: none)"));
    m_sceneToolBar->addWidget(m_trailSeconds);
    m_sceneToolBar->addSeparator();
}

void MainWindow::createMenus()
{
    QMenu *fileMenu = menuBar()->addMenu(tr("&File"));
    fileMenu->setObjectName(QStringLiteral("fileMenu"));
    QAction *saveLayout = fileMenu->addAction(tr("&Save layout…"), this, &MainWindow::promptSaveLayout);
    saveLayout->setObjectName(QStringLiteral("saveLayoutAction"));
    saveLayout->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
    saveLayout->setStatusTip(tr("Save window geometry, panels, camera and view settings to a file"));
    QAction *loadLayout = fileMenu->addAction(tr("&Load layout…"), this, &MainWindow::promptLoadLayout);
    loadLayout->setObjectName(QStringLiteral("loadLayoutAction"));
    loadLayout->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O));
    loadLayout->setStatusTip(tr("Restore window geometry, panels, camera and view settings from a file"));
    QMenu *exportMenu = fileMenu->addMenu(tr("&Export view as PNG"));
    exportMenu->setObjectName(QStringLiteral("exportViewMenu"));
    for (const ExportableView &view : exportableViews()) {
        QAction *action = exportMenu->addAction(tr("%1…").arg(view.title), this, [this, view] {
            // The picture of the moment the user asked, not of after the dialog.
            ViewExport::promptSavePng(this, view.fileName, view.picture());
        });
        action->setObjectName(QStringLiteral("exportView_%1").arg(view.fileName));
    }
    fileMenu->addSeparator();
    QAction *openConfig = fileMenu->addAction(tr("&Open board config…"), this, [this] {
        m_configDock->show();
        m_configDock->raise();
        m_configEditor->promptOpenFile();
    });
    openConfig->setObjectName(QStringLiteral("openBoardConfigAction"));
    openConfig->setStatusTip(tr("Open a board config file in the configuration editor (with a board: as a diff)"));
    QAction *saveConfig = fileMenu->addAction(tr("Save board &config…"), m_configEditor, &ConfigEditor::promptSaveFile);
    saveConfig->setObjectName(QStringLiteral("saveBoardConfigAction"));
    saveConfig->setStatusTip(tr("Save the configuration editor's values to a board config file"));
    fileMenu->addSeparator();
    QAction *quit = fileMenu->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setObjectName(QStringLiteral("quitAction"));
    quit->setShortcut(QKeySequence::Quit);
    quit->setMenuRole(QAction::QuitRole);

    QMenu *viewMenu = menuBar()->addMenu(tr("&View"));
    viewMenu->setObjectName(QStringLiteral("viewMenu"));
    QAction *reset = viewMenu->addAction(tr("&Reset view"));
    reset->setObjectName(QStringLiteral("resetViewAction"));
    reset->setShortcut(QKeySequence(Qt::Key_Home));
    QAction *top = viewMenu->addAction(tr("&Top"));
    top->setObjectName(QStringLiteral("topViewAction"));
    top->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_1));
    QAction *front = viewMenu->addAction(tr("&Front"));
    front->setObjectName(QStringLiteral("frontViewAction"));
    front->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_2));
    QAction *side = viewMenu->addAction(tr("&Side"));
    side->setObjectName(QStringLiteral("sideViewAction"));
    side->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_3));
    QAction *deselect = viewMenu->addAction(tr("&Clear selection"));
    deselect->setObjectName(QStringLiteral("clearSelectionAction"));
    deselect->setShortcut(QKeySequence(Qt::Key_Escape));
    connect(deselect, &QAction::triggered, this, [this] { m_selection.select(std::nullopt); });
    if (m_sceneView) {
        connect(reset, &QAction::triggered, m_sceneView, &SceneView::resetView);
        connect(top, &QAction::triggered, this, [this] { m_sceneView->setViewPreset(ViewPreset::Top); });
        connect(front, &QAction::triggered, this, [this] { m_sceneView->setViewPreset(ViewPreset::Front); });
        connect(side, &QAction::triggered, this, [this] { m_sceneView->setViewPreset(ViewPreset::Side); });
    } else {
        for (QAction *action : {reset, top, front, side})
            action->setEnabled(false);
    }
    reset->setToolTip(tr("Reset the 3D view to look at the frame board (Home)"));
    top->setToolTip(tr("Look at the frame board from above (Ctrl+1)"));
    front->setToolTip(tr("Look at the frame board from the front (Ctrl+2)"));
    side->setToolTip(tr("Look at the frame board from the side (Ctrl+3)"));
    for (QAction *action : {reset, top, front, side})
        m_sceneToolBar->addAction(action);
    viewMenu->addSeparator();
    createEstimatorMenu(viewMenu);
    m_filteredTracks = viewMenu->addAction(tr("F&iltered tracks"));
    m_filteredTracks->setObjectName(QStringLiteral("filteredTracksAction"));
    m_filteredTracks->setCheckable(true);
    m_filteredTracks->setStatusTip(tr("Draw each neighbour at its Kalman-filtered position, with the trail along the "
                                      "track (off: the raw estimates)"));
    m_ellipsoids = viewMenu->addAction(tr("Uncertainty &ellipsoids"));
    m_ellipsoids->setObjectName(QStringLiteral("ellipsoidsAction"));
    m_ellipsoids->setCheckable(true);
    m_ellipsoids->setEnabled(false);
    m_ellipsoids->setStatusTip(tr("Draw the 95 % ellipsoid of each filtered position"));
    connect(m_filteredTracks, &QAction::toggled, m_ellipsoids, &QAction::setEnabled);
    for (QAction *action : {m_filteredTracks, m_ellipsoids}) {
        action->setToolTip(action->statusTip());
        connect(action, &QAction::toggled, this, [this] { refreshViews(); });
        m_sceneToolBar->addAction(action);
    }
    if (m_sceneView) {
        auto *saveScene = new QAction(tr("Save as PNG…"), m_sceneView);
        saveScene->setObjectName(QStringLiteral("saveScenePngAction"));
        connect(saveScene, &QAction::triggered, this,
                [this] { ViewExport::promptSavePng(this, QStringLiteral("3d-view"), grabSceneImage()); });
        auto *separator = new QAction(m_sceneView);
        separator->setSeparator(true);
        m_sceneView->setContextActions({saveScene, separator, reset, top, front, side});
    }
    viewMenu->addSeparator();
    m_panelsMenu = viewMenu->addMenu(tr("&Panels"));
    m_panelsMenu->setObjectName(QStringLiteral("panelsMenu"));
    for (QDockWidget *dock : m_docks)
        m_panelsMenu->addAction(dock->toggleViewAction());
    m_panelsMenu->addSeparator();
    m_panelsMenu->addAction(m_sceneToolBar->toggleViewAction());
    createLayoutActions(viewMenu);
    createFoxgloveServing(viewMenu);

    QMenu *helpMenu = menuBar()->addMenu(tr("&Help"));
    helpMenu->setObjectName(QStringLiteral("helpMenu"));
    createHelpActions(helpMenu);
    QAction *about = helpMenu->addAction(tr("&About ReLoki Station"), this, &MainWindow::showAbout);
    about->setObjectName(QStringLiteral("aboutAction"));
    about->setMenuRole(QAction::AboutRole);
}

void MainWindow::createEstimatorMenu(QMenu *viewMenu)
{
    QMenu *menu = viewMenu->addMenu(tr("E&stimator"));
    menu->setObjectName(QStringLiteral("estimatorMenu"));
    m_estimators = new QActionGroup(this);
    m_estimators->setExclusive(true);
    const std::pair<StationMethod, QString> choices[]{
        {StationMethod::BoardSetting, tr("Station, the board's incidence model")},
        {StationMethod::Exact, tr("Station, exact incidence")},
        {StationMethod::Paper, tr("Station, the paper's incidence")},
        {StationMethod::Ml, tr("Station, maximum likelihood")},
        {StationMethod::Board, tr("The board's own estimate")},
    };
    for (const auto &[method, title] : choices) {
        QAction *action = menu->addAction(title);
        action->setObjectName(QStringLiteral("estimator_%1").arg(QLatin1String(stationMethodName(method))));
        action->setCheckable(true);
        action->setChecked(method == StationMethod::BoardSetting);
        action->setData(static_cast<int>(method));
        m_estimators->addAction(action);
    }
    connect(m_estimators, &QActionGroup::triggered, this,
            [this](QAction *action) { setStationMethod(static_cast<StationMethod>(action->data().toInt())); });
    menu->addSeparator();
    QAction *open = menu->addAction(tr("&Correction table…"), this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Open a correction table"), QString(),
                                                          tr("Correction tables (*.json);;All files (*)"));
        if (!path.isEmpty())
            openCorrectionTable(path);
    });
    open->setObjectName(QStringLiteral("openCorrectionAction"));
    open->setStatusTip(tr("Correct the station's estimates of the board a direction-dependent table was learned on "
                          "(reloki correction learn); one table per board"));
    m_noCorrection = menu->addAction(tr("&No correction"), this, [this] {
        m_pipeline.estimation().clearCorrections();
        m_noCorrection->setEnabled(false);
        statusBar()->showMessage(tr("Estimates without a correction table"), kStatusMessageMs);
    });
    m_noCorrection->setObjectName(QStringLiteral("noCorrectionAction"));
    m_noCorrection->setEnabled(false);
}

void MainWindow::setStationMethod(StationMethod method)
{
    for (QAction *action : m_estimators->actions())
        if (static_cast<StationMethod>(action->data().toInt()) == method)
            action->setChecked(true);
    m_pipeline.estimation().setStationMethod(method);
}

StationMethod MainWindow::stationMethod() const
{
    const QAction *checked = m_estimators->checkedAction();
    return checked ? static_cast<StationMethod>(checked->data().toInt()) : StationMethod::BoardSetting;
}

void MainWindow::openCorrectionTable(const QString &path)
{
    // The file is read on a pool thread; the pipeline thread checks it
    // against each board's array.
    runInBackground(
        this, [path] { return loadCorrectionFile(path.toStdString()); },
        [this, path](Result<CorrectionTable> table) {
            if (!table) {
                const QString message = QString::fromStdString(table.error());
                emit correctionTableFailed(message);
                QMessageBox::warning(this, tr("Correction table"), message);
                return;
            }
            const std::optional<CorrectionBoard> board = table->board();
            m_pipeline.estimation().addCorrection(std::make_shared<const CorrectionTable>(std::move(table).value()));
            m_noCorrection->setEnabled(true);
            statusBar()->showMessage(
                board ? tr("Correcting board %1's estimates with %2 (the log says which boards it fits)")
                            .arg(board->id)
                            .arg(path)
                      : tr("Correcting the estimates with %1 (the log says which boards it fits)").arg(path),
                kStatusMessageMs);
            emit correctionTableApplied(path);
        });
}

void MainWindow::createRecordingAndReplay()
{
    auto *recordingMenu = new QMenu(tr("&Recording"), this);
    recordingMenu->setObjectName(QStringLiteral("recordingMenu"));
    QMenu *helpMenu = findChild<QMenu *>(QStringLiteral("helpMenu"));
    menuBar()->insertMenu(helpMenu ? helpMenu->menuAction() : nullptr, recordingMenu);
    m_recording = new RecordingController(m_pipeline.recording(), *this, *recordingMenu);

    // A recording opens in a window of its own, beside the live one.
    auto *openRecording = new QAction(tr("Open &recording…"), this);
    openRecording->setObjectName(QStringLiteral("openRecordingAction"));
    openRecording->setStatusTip(tr("Replay a session recording in a new station window"));
    connect(openRecording, &QAction::triggered, this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Open recording"), m_recording->folder(),
                                                          tr("Session recordings (*.db);;All files (*)"));
        if (path.isEmpty())
            return;
        if (!QProcess::startDetached(QCoreApplication::applicationFilePath(), {QStringLiteral("--replay"), path}))
            statusBar()->showMessage(tr("Cannot start a replay window for %1").arg(path), kStatusErrorMs);
    });
    QMenu *fileMenu = findChild<QMenu *>(QStringLiteral("fileMenu"));
    QAction *first = fileMenu->actions().value(0);
    fileMenu->insertAction(first, openRecording);
    fileMenu->insertSeparator(first);

    if (m_options.replaying()) {
        m_replay = new ReplayController(m_pipeline.replay(), *this, m_options.replayFile);
        m_recording->setUnavailable(tr("A replay is not recorded again"));
    }
}

void MainWindow::setBoardArray(const ArrayGeometry &array, const QString &source)
{
    m_pairsTable->setArray(array);
    m_pairsTable->setSource(source);
    if (m_sceneView)
        m_sceneView->setArray(array);
}

TrackDisplay MainWindow::trackDisplay() const
{
    const bool filtered = m_filteredTracks->isChecked();
    return {filtered, filtered && m_ellipsoids->isChecked()};
}

double MainWindow::trailSeconds() const { return m_trailSeconds->value(); }

void MainWindow::setTrailSeconds(double seconds) { m_trailSeconds->setValue(seconds); }

void MainWindow::setSourceDescription(const QString &description)
{
    m_sourceDescription = description;
    setWindowTitle(tr("ReLoki Station — %1").arg(description));
}

void MainWindow::refreshViews()
{
    // One snapshot per tick, shared by every view, so they all agree.
    if (m_refreshing)
        return;
    m_refreshing = true;
    const auto trailUs = static_cast<qint64>(std::llround(trailSeconds() * 1e6));
    // A replay's "now" is the recording's time replayed up to.
    m_snapshot = m_state.snapshot(m_replay ? m_replay->positionUs() : hostTimeUs(), trailUs);
    selectFirstNeighbour();
    if (m_phases && m_selection.selected()) {
        for (const BoardView &board : m_snapshot.boards) {
            if (board.slot == m_selection.selected()->slot)
                m_phases->setThresholdDeg(board.thresholdDeg);
        }
    }
    // The 3D view first: its frame is rendered while the other views
    // refresh (on a software rasteriser, on its own threads).
    updateFrameBoards();
    updateFrameArray();
    refreshScene();
    if (m_sceneView)
        m_sceneView->renderAhead();
    for (const View &view : m_views)
        view.refresh(m_snapshot);
    if (m_calibration->isVisible())
        m_calibration->refresh(m_snapshot);
    if (m_sweep->isVisible())
        m_sweep->refresh(m_snapshot);
    reportErrors();
    updateStatus();
    m_refreshing = false;
    qint64 newestSampleHostUs = 0;
    for (const NeighbourView &n : m_snapshot.neighbours)
        newestSampleHostUs = std::max(newestSampleHostUs, n.lastSeenHostUs);
    emit refreshed(m_snapshot.takenHostUs, newestSampleHostUs);
}

void MainWindow::selectFirstNeighbour()
{
    // A first run shows a neighbour's phases and rows at once; after that
    // the choice is the user's, including choosing none.
    if (m_autoSelected || m_selection.selected())
        return;
    std::optional<NeighbourKey> first;
    for (const NeighbourView &view : m_snapshot.neighbours) {
        if (view.slot == m_selection.frameSlot() && (!first || view.neighbourId < first->neighbourId))
            first = NeighbourKey{view.slot, view.neighbourId};
    }
    if (!first)
        return;
    m_autoSelected = true;
    m_selection.select(first);
}

void MainWindow::updateFrameBoards()
{
    // The combo is rebuilt only when the boards or their names change, so
    // an open popup is not reset 30 times a second.
    QString key;
    for (const BoardView &board : m_snapshot.boards)
        key += QString::number(board.slot) + QLatin1Char(':') + boardTitle(board) + board.link + QLatin1Char(';');
    if (key != m_frameBoardsKey) {
        m_frameBoardsKey = key;
        m_frameBoard->clear();
        for (const BoardView &board : m_snapshot.boards)
            m_frameBoard->addItem(board.info ? tr("%1 — %2").arg(boardTitle(board), board.link) : boardTitle(board),
                                  board.slot);
        addSwarmFrames();
    }
    const int index = frameIndex();
    if (index != m_frameBoard->currentIndex())
        m_frameBoard->setCurrentIndex(index);
    const std::optional<NeighbourKey> &selected = m_selection.selected();
    // The swarm frame draws every board's neighbours: none is elsewhere.
    const bool elsewhere = selected && selected->slot != m_selection.frameSlot() && !m_swarmReference;
    if (elsewhere) {
        const QString hearing = boardName(m_snapshot, selected->slot);
        m_frameSwitch->setText(tr("Show %1's frame").arg(hearing));
        m_frameSwitch->setToolTip(tr("Neighbour %1 is heard by %2, not by %3: show the 3D view in %2's frame")
                                      .arg(selected->neighbourId)
                                      .arg(hearing, boardName(m_snapshot, m_selection.frameSlot())));
    }
    m_frameSwitch->setVisible(elsewhere);

    if (m_sceneView) {
        const int slot = m_selection.frameSlot();
        const auto board = std::find_if(m_snapshot.boards.begin(), m_snapshot.boards.end(),
                                        [slot](const BoardView &b) { return b.slot == slot; });
        if (m_swarmReference) {
            m_sceneView->setCaption(swarmCaption());
        } else if (board == m_snapshot.boards.end()) {
            m_sceneView->setCaption(tr("No board yet"));
        } else {
            int shown = 0;
            for (const NeighbourView &n : m_snapshot.neighbours)
                shown += n.slot == slot &&
                         double(m_snapshot.takenHostUs - n.lastSeenHostUs) / 1e6 < SceneNeighbours::kVanishAfterS;
            m_sceneView->setCaption(tr("Frame of %1 (%2) — %n neighbour(s)", nullptr, shown)
                                        .arg(boardName(*board), boardStateName(board->state)));
        }
    }
}

void MainWindow::updateFrameArray()
{
    const int slot = m_selection.frameSlot();
    for (const BoardView &board : m_snapshot.boards) {
        if (board.slot != slot || !board.info)
            continue;
        if (m_shownInfoSlot == slot && m_shownInfo == board.info)
            return;
        m_shownInfoSlot = slot;
        m_shownInfo = board.info;
        if (const Result<ArrayGeometry> array = boardArray(*board.info)) {
            setBoardArray(*array, tr("reported by %1").arg(boardName(board)));
        } else {
            statusBar()->showMessage(tr("%1 reports an array the station cannot draw: %2")
                                         .arg(boardTitle(board), QString::fromStdString(array.error())),
                                     kStatusErrorMs);
        }
        return;
    }
}

void MainWindow::reportErrors()
{
    // Once per distinct error: the session reports once per connect cycle,
    // and the log panel keeps the history.
    for (const BoardView &board : m_snapshot.boards) {
        QString &reported = m_reportedErrors[board.slot];
        if (board.lastError == reported)
            continue;
        reported = board.lastError;
        if (!board.lastError.isEmpty())
            statusBar()->showMessage(tr("%1 (%2): %3").arg(boardTitle(board), board.link, board.lastError),
                                     kStatusErrorMs);
    }
}

void MainWindow::updateStatus()
{
    int connected = 0;
    int replaying = 0;
    std::uint64_t frames = 0;
    std::uint64_t bytes = 0;
    std::uint64_t errors = 0;
    std::uint64_t gaps = 0;
    for (const BoardView &board : m_snapshot.boards) {
        connected += board.state == BoardState::Connected;
        replaying += board.state == BoardState::Replaying;
        frames += board.counters.frames;
        bytes += board.counters.bytes;
        errors += board.counters.crcErrors + board.counters.malformed;
        gaps += board.counters.seqGaps;
    }
    // A board that is away hears no one, however recent its last sample.
    int live = 0;
    for (const NeighbourView &n : m_snapshot.neighbours)
        live += !boardAway(m_snapshot, n.slot) &&
                double(m_snapshot.takenHostUs - n.lastSeenHostUs) / 1e6 < SceneNeighbours::kStaleAfterS;

    const QString source = !m_sourceDescription.isEmpty()
                               ? m_sourceDescription.left(1).toUpper() + m_sourceDescription.mid(1)
                           : m_options.replaying() ? tr("Replay of %1").arg(m_options.replayFile)
                           : m_options.simulated() ? tr("Simulated boards (paper scenario)")
                                                   : tr("Ports %1").arg(m_options.ports.join(QStringLiteral(", ")));
    const int boards = int(m_snapshot.boards.size());
    const QString text = (m_replay ? tr("%1 — %2 of %n board(s) replaying, %3 live neighbour(s)", nullptr, boards)
                                   : tr("%1 — %2 of %n board(s) connected, %3 live neighbour(s)", nullptr, boards))
                             .arg(source)
                             .arg(m_replay ? replaying : connected)
                             .arg(live);
    if (m_connectionStatus->text() != text)
        m_connectionStatus->setText(text);

    m_counters->setTotals(frames, bytes, errors, gaps);
}

void MainWindow::connectPort(const SerialPortDescription &port)
{
    SerialLinkSettings settings;
    settings.portName = port.systemPath.isEmpty() ? port.portName : port.systemPath;
    settings.usbSerial = port.serialNumber;
    m_pipeline.addSerialBoard(settings);
    statusBar()->showMessage(tr("Connecting to %1…").arg(settings.portName), 3000);
}

QString MainWindow::connectionStatusText() const { return m_connectionStatus->text(); }

QImage MainWindow::grabWindowImage()
{
    // The 3D view paints its frame like any widget, so it is in the grab.
    return grab().toImage();
}

QImage MainWindow::grabSceneImage() { return m_sceneView ? m_sceneView->grabFramebuffer() : QImage(); }

std::vector<MainWindow::ExportableView> MainWindow::exportableViews()
{
    std::vector<ExportableView> views;
    if (m_sceneView)
        views.push_back({tr("3D view"), QStringLiteral("3d-view"), [this] { return grabSceneImage(); }});
    const auto addChart = [&views](const QString &title, TimeChartView *view) {
        views.push_back({title, view->exportName(), [view] { return view->exportPicture(); }});
    };
    addChart(tr("Pair phases"), m_phases->chartView());
    if (auto *rangeRate = findChild<RangeRateChart *>(QStringLiteral("rangeRateChart"))) {
        addChart(tr("Range"), rangeRate->rangeView());
        addChart(tr("RPP rate"), rangeRate->rateView());
    }
    return views;
}

void MainWindow::showAbout()
{
    QMessageBox::about(this, tr("About ReLoki Station"),
                       tr("<p><b>ReLoki Station %1</b></p>"
                          "<p>Ground station for ReLoki UWB relative-localisation boards: range and "
                          "phase-difference-of-arrival bearing from a four-antenna array.</p>")
                           .arg(QCoreApplication::applicationVersion()));
}

} // namespace reloki
