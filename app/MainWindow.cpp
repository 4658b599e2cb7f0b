#include "MainWindow.h"

#include "ArrayPairsTable.h"
#include "CameraState.h"
#include "SceneView.h"

#include <QAction>
#include <QCoreApplication>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QKeySequence>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QPixmap>
#include <QSettings>
#include <QStatusBar>

namespace reloki {

namespace {

const QString kFormatKey = QStringLiteral("layout/format");
const QString kGeometryKey = QStringLiteral("window/geometry");
const QString kStateKey = QStringLiteral("window/state");
const QString kCameraKey = QStringLiteral("scene/camera");

QString layoutFileFilter()
{
    return MainWindow::tr("Station layouts (*.ini);;All files (*)");
}

} // namespace

MainWindow::MainWindow(const StationOptions &options, SceneBackend backend, const QString &placeholderReason,
                       QWidget *parent)
    : QMainWindow(parent), m_options(options)
{
    setObjectName(QStringLiteral("stationMainWindow"));
    setWindowTitle(m_options.simulated() ? tr("ReLoki Station — simulated boards")
                                         : tr("ReLoki Station — %1").arg(m_options.ports.join(QStringLiteral(", "))));
    // Docks may share corners with one another; nested docks keep several
    // panels side by side once more of them arrive.
    setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowNestedDocks | QMainWindow::AllowTabbedDocks);

    if (backend == SceneBackend::OpenGl) {
        m_sceneView = new SceneView(this);
        m_sceneView->setObjectName(QStringLiteral("sceneView"));
        setCentralWidget(m_sceneView);
    } else {
        auto *placeholder = new QLabel(this);
        placeholder->setObjectName(QStringLiteral("scenePlaceholder"));
        placeholder->setAlignment(Qt::AlignCenter);
        placeholder->setWordWrap(true);
        placeholder->setText(placeholderReason.isEmpty()
                                 ? tr("3D view not available on this platform")
                                 : tr("3D view not available: %1").arg(placeholderReason));
        placeholder->setAutoFillBackground(true);
        QPalette palette = placeholder->palette();
        palette.setColor(QPalette::Window, SceneView::backgroundTopColor());
        palette.setColor(QPalette::WindowText, QColor(220, 222, 226));
        placeholder->setPalette(palette);
        setCentralWidget(placeholder);
    }

    m_pairsTable = new ArrayPairsTable(this);
    m_pairsTable->setObjectName(QStringLiteral("arrayPairsTable"));
    m_pairsDock = new QDockWidget(tr("Array pairs"), this);
    m_pairsDock->setObjectName(QStringLiteral("arrayPairsDock"));
    m_pairsDock->setWidget(m_pairsTable);
    addDockWidget(Qt::RightDockWidgetArea, m_pairsDock);

    m_connectionStatus = new QLabel(this);
    m_connectionStatus->setObjectName(QStringLiteral("connectionStatus"));
    // Honest about what exists: no board link and no simulator yet.
    if (m_options.ports.isEmpty()) {
        m_connectionStatus->setText(tr("No board connected — simulated boards arrive with the simulator"));
    } else {
        const QString ports = m_options.ports.join(QStringLiteral(", "));
        m_connectionStatus->setText(
            (m_options.ports.size() == 1
                 ? tr("Port %1 requested — no board connected: the serial link arrives in a later release")
                 : tr("Ports %1 requested — no board connected: the serial link arrives in a later release"))
                .arg(ports));
    }
    // A permanent widget, so menu status tips never hide it.
    statusBar()->addWidget(m_connectionStatus, 1);

    createMenus();
    resize(1400, 860);
    resizeDocks({m_pairsDock}, {440}, Qt::Horizontal);
}

MainWindow::~MainWindow() = default;

void MainWindow::setBoardArray(const ArrayGeometry &array, const QString &source)
{
    m_pairsTable->setArray(array);
    m_pairsTable->setSource(source);
    if (m_sceneView)
        m_sceneView->setArray(array);
}

void MainWindow::createMenus()
{
    QMenu *fileMenu = menuBar()->addMenu(tr("&File"));
    fileMenu->setObjectName(QStringLiteral("fileMenu"));
    QAction *saveLayout = fileMenu->addAction(tr("&Save layout…"), this, &MainWindow::promptSaveLayout);
    saveLayout->setObjectName(QStringLiteral("saveLayoutAction"));
    saveLayout->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
    saveLayout->setStatusTip(tr("Save window geometry, panels and camera to a file"));
    QAction *loadLayout = fileMenu->addAction(tr("&Load layout…"), this, &MainWindow::promptLoadLayout);
    loadLayout->setObjectName(QStringLiteral("loadLayoutAction"));
    loadLayout->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O));
    loadLayout->setStatusTip(tr("Restore window geometry, panels and camera from a file"));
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
    if (m_sceneView) {
        connect(reset, &QAction::triggered, m_sceneView, &SceneView::resetView);
        connect(top, &QAction::triggered, this, [this] { m_sceneView->setViewPreset(ViewPreset::Top); });
        connect(front, &QAction::triggered, this, [this] { m_sceneView->setViewPreset(ViewPreset::Front); });
        connect(side, &QAction::triggered, this, [this] { m_sceneView->setViewPreset(ViewPreset::Side); });
    } else {
        for (QAction *action : {reset, top, front, side})
            action->setEnabled(false);
    }
    viewMenu->addSeparator();
    QMenu *panels = viewMenu->addMenu(tr("&Panels"));
    panels->setObjectName(QStringLiteral("panelsMenu"));
    panels->addAction(m_pairsDock->toggleViewAction());

    QMenu *helpMenu = menuBar()->addMenu(tr("&Help"));
    helpMenu->setObjectName(QStringLiteral("helpMenu"));
    QAction *about = helpMenu->addAction(tr("&About ReLoki Station"), this, &MainWindow::showAbout);
    about->setObjectName(QStringLiteral("aboutAction"));
    about->setMenuRole(QAction::AboutRole);
}

QString MainWindow::connectionStatusText() const
{
    return m_connectionStatus->text();
}

void MainWindow::saveLayout(QSettings &settings) const
{
    settings.setValue(kFormatKey, kLayoutFormat);
    settings.setValue(kGeometryKey, saveGeometry());
    settings.setValue(kStateKey, saveState(kStateVersion));
    if (m_sceneView)
        settings.setValue(kCameraKey, m_sceneView->cameraState().toByteArray());
    else if (!m_keptCamera.isEmpty())
        settings.setValue(kCameraKey, m_keptCamera);
    else
        settings.remove(kCameraKey);
}

bool MainWindow::restoreLayout(const QSettings &settings, QString *error)
{
    const auto fail = [error](const QString &message) {
        if (error)
            *error = message;
        return false;
    };
    if (settings.status() != QSettings::NoError)
        return fail(tr("the layout could not be read"));
    if (!settings.contains(kFormatKey))
        return fail(tr("it holds no station layout"));
    bool ok = false;
    const int format = settings.value(kFormatKey).toInt(&ok);
    if (!ok || format != kLayoutFormat)
        return fail(tr("its layout format %1 is not the supported %2")
                        .arg(settings.value(kFormatKey).toString())
                        .arg(kLayoutFormat));

    const QByteArray geometry = settings.value(kGeometryKey).toByteArray();
    const QByteArray state = settings.value(kStateKey).toByteArray();
    const QByteArray cameraBytes = settings.value(kCameraKey).toByteArray();
    std::optional<CameraState> camera;
    if (!cameraBytes.isEmpty()) {
        camera = CameraState::fromByteArray(cameraBytes);
        if (!camera)
            return fail(tr("its camera entry is not valid"));
    }

    // Both Qt calls check their blob before changing anything; only a good
    // panel state followed by bad geometry needs rolling back.
    const QByteArray previousState = saveState(kStateVersion);
    if (!state.isEmpty() && !restoreState(state, kStateVersion))
        return fail(tr("its panel layout is not valid for this version"));
    if (!geometry.isEmpty() && !restoreGeometry(geometry)) {
        restoreState(previousState, kStateVersion);
        return fail(tr("its window geometry is not valid"));
    }
    if (camera) {
        if (m_sceneView)
            m_sceneView->setCameraState(*camera);
        else
            m_keptCamera = cameraBytes;
    }
    return true;
}

bool MainWindow::saveLayoutFile(const QString &path, QString *error) const
{
    QSettings settings(path, QSettings::IniFormat);
    settings.clear();
    saveLayout(settings);
    settings.sync();
    if (settings.status() != QSettings::NoError) {
        if (error)
            *error = tr("Cannot write layout file %1").arg(path);
        return false;
    }
    return true;
}

bool MainWindow::loadLayoutFile(const QString &path, QString *error)
{
    if (!QFileInfo::exists(path)) {
        if (error)
            *error = tr("Layout file %1 does not exist").arg(path);
        return false;
    }
    const QSettings settings(path, QSettings::IniFormat);
    QString reason;
    if (!restoreLayout(settings, &reason)) {
        if (error)
            *error = tr("Cannot use layout file %1: %2").arg(path, reason);
        return false;
    }
    return true;
}

QImage MainWindow::grabWindowImage()
{
    QPixmap pixmap = grab();
    if (m_sceneView && m_sceneView->isVisible()) {
        const QImage scene = m_sceneView->grabFramebuffer();
        QPainter painter(&pixmap);
        painter.drawImage(QRectF(QPointF(m_sceneView->mapTo(this, QPoint(0, 0))), QSizeF(m_sceneView->size())),
                          scene);
    }
    return pixmap.toImage();
}

QImage MainWindow::grabSceneImage()
{
    return m_sceneView ? m_sceneView->grabFramebuffer() : QImage();
}

void MainWindow::promptSaveLayout()
{
    const QString path = QFileDialog::getSaveFileName(this, tr("Save layout"), QString(), layoutFileFilter());
    if (path.isEmpty())
        return;
    QString error;
    if (saveLayoutFile(path, &error))
        statusBar()->showMessage(tr("Layout saved to %1").arg(path), 5000);
    else
        QMessageBox::warning(this, tr("Save layout"), error);
}

void MainWindow::promptLoadLayout()
{
    const QString path = QFileDialog::getOpenFileName(this, tr("Load layout"), QString(), layoutFileFilter());
    if (path.isEmpty())
        return;
    QString error;
    if (loadLayoutFile(path, &error))
        statusBar()->showMessage(tr("Layout loaded from %1").arg(path), 5000);
    else
        QMessageBox::warning(this, tr("Load layout"), error);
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
