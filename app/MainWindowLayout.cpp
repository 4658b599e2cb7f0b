// The station window's layout: its default arrangement (fitted to the
// screen) and View > Reset layout, the window and its views through
// WindowLayout, and the window's own entries (camera, trail, estimator,
// track display) between them.

#include "MainWindow.h"

#include "BoardHealthView.h"
#include "CameraState.h"
#include "ConnectionsPanel.h"
#include "MaskedRowsView.h"
#include "NeighbourTable.h"
#include "PairPhaseChart.h"
#include "RangeRateChart.h"
#include "SceneView.h"

#include <QAction>
#include <QDoubleSpinBox>
#include <QDockWidget>
#include <QFileDialog>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>

#include <algorithm>
#include <cmath>

namespace reloki {

namespace {

const QString kCameraKey = QStringLiteral("scene/camera");
const QString kTrailKey = QStringLiteral("scene/trailSeconds");
const QString kFilteredTracksKey = QStringLiteral("scene/filteredTracks");
const QString kEstimatorKey = QStringLiteral("estimate/method");
const QString kEllipsoidsKey = QStringLiteral("scene/ellipsoids");

QString layoutFileFilter() { return MainWindow::tr("Station layouts (*.ini);;All files (*)"); }

// The screen the default arrangement is drawn for; a smaller one gets it scaled.
constexpr int kDefaultWidth = 1600;
constexpr int kDefaultHeight = 1000;
// The least height Board health is given below Connections; with less room
// the two share the column as tabs.
constexpr int kHealthMinimumHeight = 160;
// Board health side by side for this many boards where the left column is
// a panel of its own (the paper's three).
constexpr int kHealthBoardsInView = 3;
// A dock's frame around its widget.
constexpr int kDockFrame = 8;

} // namespace

void MainWindow::arrangeDefaultLayout()
{
    // Panels either side of a 3D view that keeps the middle, the charts
    // along the bottom at full width. The window takes the screen's
    // available room, frame included, as a maximised one would (a 1366x768
    // laptop's, a 1920x1080 desktop's), and stays a window the user sizes.
    WindowLayout::setGeometryWithinScreen(
        *this, WindowLayout::centredOnScreen(*this, screen() ? screen()->availableGeometry().size()
                                                             : QSize(kDefaultWidth, kDefaultHeight)));
    const double xScale = std::min(1.0, double(width()) / kDefaultWidth);
    const double yScale = std::min(1.0, double(height()) / kDefaultHeight);
    const auto across = [xScale](int pixels) { return int(std::lround(pixels * xScale)); };
    const auto down = [yScale](int pixels) { return int(std::lround(pixels * yScale)); };
    // The right panels are as wide as the columns users read first; the 3D
    // view gives up what they need.
    int right = across(460);
    if (const auto *table = findChild<NeighbourTable *>(QStringLiteral("neighbourTable")))
        right = std::max(right, table->keyColumnsWidth());
    if (const auto *masked = findChild<MaskedRowsView *>(QStringLiteral("maskedRowsView")))
        right = std::max(right, masked->keyColumnsWidth());
    resizeDocks({m_maskedDock}, {right}, Qt::Horizontal);
    // The charts keep room for readable axes; the 3D view gives it up.
    const int charts = std::max(down(340), 300);
    resizeDocks({m_phasesDock}, {charts}, Qt::Vertical);
    // Range and rate as wide as its header, the phases the rest.
    int rangeRate = across(740);
    if (const auto *chart = qobject_cast<const RangeRateChart *>(m_rangeRateDock->widget()))
        rangeRate = std::max(rangeRate, chart->headerWidth() + kDockFrame);
    const int phases = std::max(width() - rangeRate, m_phases->headerWidth() + kDockFrame);
    resizeDocks({m_phasesDock, m_rangeRateDock}, {phases, rangeRate}, Qt::Horizontal);
    const bool stacked = arrangeLeftColumn(charts);
    // A left column of its own shows Board health's boards and every
    // column of the port list, up to a third of the window.
    int left = across(320);
    if (stacked) {
        if (const auto *health = qobject_cast<const BoardHealthView *>(m_healthDock->widget()))
            left = std::max(left, health->widthFor(kHealthBoardsInView) + kDockFrame);
        left = std::min(std::max(left, m_connections->portColumnsWidth() + 2 * kDockFrame), width() / 3);
    }
    resizeDocks({m_connectionsDock}, {left}, Qt::Horizontal);
    if (m_defaultState.isEmpty())
        m_defaultState = saveState(kStateVersion);
}

bool MainWindow::arrangeLeftColumn(int chartsHeight)
{
    // Connections above Board health when the column holds the whole panel
    // (ports, path field, boards and their buttons) and a useful health
    // table, the log and the message inspector as tabs behind the health.
    // On a smaller screen Connections and Board health share the column as
    // tabs, so that neither needs scrolling to reach what it holds, and the
    // log and the inspector go behind the phase chart, where their lines
    // have the width of the bottom and every tab its whole title.
    const int titleHeight = 2 * fontMetrics().height();
    const int column = height() - menuBar()->sizeHint().height() - m_sceneToolBar->sizeHint().height() -
                       statusBar()->sizeHint().height() - chartsHeight - titleHeight;
    const int connections = m_connections->minimumSizeHint().height() + titleHeight;
    const bool stacked = column >= connections + kHealthMinimumHeight + titleHeight;
    if (stacked) {
        splitDockWidget(m_connectionsDock, m_healthDock, Qt::Vertical);
        tabifyDockWidget(m_healthDock, m_logDock);
    } else {
        tabifyDockWidget(m_connectionsDock, m_healthDock);
        tabifyDockWidget(m_phasesDock, m_logDock);
    }
    if (auto *inspector = findChild<QDockWidget *>(QStringLiteral("messageInspectorDock")))
        tabifyDockWidget(m_logDock, inspector);
    if (stacked) {
        resizeDocks({m_connectionsDock, m_healthDock}, {connections, column - connections}, Qt::Vertical);
        m_healthDock->raise();
    } else {
        m_connectionsDock->raise();
        m_phasesDock->raise();
    }
    return stacked;
}

void MainWindow::createLayoutActions(QMenu *viewMenu)
{
    QAction *reset = viewMenu->addAction(tr("Reset &layout"), this, &MainWindow::resetLayout);
    reset->setObjectName(QStringLiteral("resetLayoutAction"));
    reset->setStatusTip(tr("Put every panel and toolbar back where it was at the first start, sized for this screen"));
}

void MainWindow::resetLayout()
{
    // Floated, closed and moved panels come back; the window fits the
    // screen it is on now.
    setWindowState(windowState() & ~(Qt::WindowMaximized | Qt::WindowFullScreen));
    restoreState(m_defaultState, kStateVersion);
    arrangeDefaultLayout();
}

void MainWindow::saveLayout(QSettings &settings) const
{
    m_layout.saveWindow(settings);
    if (m_sceneView)
        settings.setValue(kCameraKey, m_sceneView->cameraState().toByteArray());
    else if (!m_keptCamera.isEmpty())
        settings.setValue(kCameraKey, m_keptCamera);
    else
        settings.remove(kCameraKey);
    settings.setValue(kTrailKey, trailSeconds());
    settings.setValue(kEstimatorKey, QString::fromLatin1(stationMethodName(stationMethod()).data()));
    settings.setValue(kFilteredTracksKey, m_filteredTracks->isChecked());
    settings.setValue(kEllipsoidsKey, m_ellipsoids->isChecked());
    saveSwarmSettings(settings);
    m_layout.saveViews(settings);
}

bool MainWindow::restoreLayout(const QSettings &settings, QString *error)
{
    const auto fail = [error](const QString &message) {
        if (error)
            *error = message;
        return false;
    };
    if (!m_layout.checkFormat(settings, error))
        return false;

    const QByteArray cameraBytes = settings.value(kCameraKey).toByteArray();
    std::optional<CameraState> camera;
    if (!cameraBytes.isEmpty()) {
        camera = CameraState::fromByteArray(cameraBytes);
        if (!camera)
            return fail(tr("its camera entry is not valid"));
    }
    std::optional<double> trail;
    if (settings.contains(kTrailKey)) {
        bool ok = false;
        const double value = settings.value(kTrailKey).toDouble(&ok);
        if (!ok || !std::isfinite(value) || value < 0.0)
            return fail(tr("its trail length is not valid"));
        trail = value;
    }
    for (const QString &key : {kFilteredTracksKey, kEllipsoidsKey}) {
        if (const QString problem = WindowLayout::switchProblem(settings, key); !problem.isEmpty())
            return fail(problem);
    }
    if (settings.contains(kEstimatorKey) &&
        !stationMethodFromName(settings.value(kEstimatorKey).toString().toStdString()))
        return fail(tr("its %1 \"%2\" is not an estimator the station has (exact or paper)")
                        .arg(kEstimatorKey, settings.value(kEstimatorKey).toString()));
    if (!checkSwarmSettings(settings, error))
        return false;

    if (!m_layout.restoreWindow(settings, error))
        return false;
    if (camera) {
        if (m_sceneView)
            m_sceneView->setCameraState(*camera);
        else
            m_keptCamera = cameraBytes;
    }
    if (trail)
        setTrailSeconds(*trail);
    if (const std::optional<StationMethod> method =
            stationMethodFromName(settings.value(kEstimatorKey).toString().toStdString()))
        setStationMethod(*method);
    if (settings.contains(kFilteredTracksKey))
        m_filteredTracks->setChecked(settings.value(kFilteredTracksKey).toBool());
    if (settings.contains(kEllipsoidsKey))
        m_ellipsoids->setChecked(settings.value(kEllipsoidsKey).toBool());
    restoreSwarmSettings(settings);
    m_layout.restoreViews(settings);
    return true;
}

bool MainWindow::saveLayoutFile(const QString &path, QString *error) const
{
    return WindowLayout::saveFile(
        path, [this](QSettings &settings) { saveLayout(settings); }, error);
}

bool MainWindow::loadLayoutFile(const QString &path, QString *error)
{
    return WindowLayout::loadFile(
        path, [this](const QSettings &settings, QString *reason) { return restoreLayout(settings, reason); }, error);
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

} // namespace reloki
