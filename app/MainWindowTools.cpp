// The Tools menu of the station window: calibration, the pan/tilt sweep
// and the covariance maps, each a window of its own whose work is done in
// the pipeline thread.

#include "MainWindow.h"

#include "BoardConformanceDialog.h"
#include "CalibrationService.h"
#include "CalibrationWizard.h"
#include "CovarianceMapView.h"
#include "ParameterService.h"
#include "PipelineHost.h"
#include "SceneCoverage.h"
#include "SceneView.h"
#include "SweepService.h"
#include "SweepWizard.h"
#include "WizardParts.h"

#include <QAction>
#include <QMenu>
#include <QMenuBar>

namespace reloki {

void MainWindow::createToolsMenu()
{
    m_calibration = new CalibrationWizard(this);
    m_calibration->setModal(false);
    // Like the editor, the wizard never talks to a board: the pipeline
    // thread captures and computes, the host brings the outcomes back.
    // The editor observes the same parameter model, so it shows what the
    // wizard writes.
    CalibrationService &calibration = m_pipeline.calibration();
    connect(m_calibration, &CalibrationWizard::startRequested, &calibration, &CalibrationService::start);
    connect(m_calibration, &CalibrationWizard::cancelRequested, &calibration, &CalibrationService::cancel);
    connect(&calibration, &CalibrationService::progressed, m_calibration, &CalibrationWizard::onProgress);
    connect(&calibration, &CalibrationService::finished, m_calibration, &CalibrationWizard::onFinished);
    connect(&calibration, &CalibrationService::failed, m_calibration, &CalibrationWizard::onFailed);
    m_calibration->observe(m_pipeline.parameters());

    QMenu *toolsMenu = new QMenu(tr("&Tools"), this);
    toolsMenu->setObjectName(QStringLiteral("toolsMenu"));
    QMenu *helpMenu = findChild<QMenu *>(QStringLiteral("helpMenu"));
    menuBar()->insertMenu(helpMenu ? helpMenu->menuAction() : nullptr, toolsMenu);
    QAction *calibrate = toolsMenu->addAction(tr("&Calibrate…"), this, &MainWindow::showCalibrationWizard);
    calibrate->setObjectName(QStringLiteral("calibrateAction"));
    calibrate->setStatusTip(
        tr("Calibrate a board's per-pair biases and range offset from readings at known directions"));

    m_covarianceMaps = new CovarianceMapView(this);
    m_covarianceMaps->setWindowFlag(Qt::Window);
    m_covarianceMaps->setWindowTitle(tr("Covariance maps - ReLoki Station"));
    m_covarianceMaps->resize(1180, 640);
    m_covarianceMaps->hide();
    // Its settings live in the layout like every view's; it shows no live data.
    m_layout.addView({QStringLiteral("covarianceMaps"), [maps = m_covarianceMaps] { return maps->saveSettings(); },
                      [maps = m_covarianceMaps](const QVariantMap &settings) { maps->restoreSettings(settings); }});
    // The map on a sphere around the board, while the map window asks for it.
    connect(m_covarianceMaps, &CovarianceMapView::sphereChanged, this, [this] {
        if (!m_sceneView)
            return;
        if (!m_covarianceMaps->isSphereShown()) {
            m_sceneView->setCoverage({}, 1.0, {});
            return;
        }
        const SceneCoverage coverage = sceneCoverageOf(*m_covarianceMaps->heatmap());
        m_sceneView->setCoverage(coverage.cells, coverage.radiusM, coverage.caption);
    });
    QAction *maps = toolsMenu->addAction(tr("Covariance &maps…"), this, &MainWindow::showCovarianceMaps);
    maps->setObjectName(QStringLiteral("covarianceMapsAction"));
    maps->setStatusTip(tr("Heatmaps of recorded pan/tilt sweeps, and two sweeps compared cell by cell"));

    m_sweep = new SweepWizard(this);
    m_sweep->setModal(false);
    // The sweep runs in the pipeline thread, in its own recording.
    SweepService &sweepService = m_pipeline.sweep();
    connect(m_sweep, &SweepWizard::startRequested, &sweepService, &SweepService::start);
    connect(m_sweep, &SweepWizard::captureRequested, &sweepService, &SweepService::captureCell);
    connect(m_sweep, &SweepWizard::pauseRequested, &sweepService, &SweepService::pause);
    connect(m_sweep, &SweepWizard::stopRequested, &sweepService, &SweepService::stop);
    connect(m_sweep, &SweepWizard::rebootRequested, this,
            [this](int slot) { m_pipeline.parameters().board(slot).reboot(this, {}); });
    connect(&sweepService, &SweepService::progressed, m_sweep, &SweepWizard::onProgress);
    connect(&sweepService, &SweepService::failed, m_sweep, &SweepWizard::onFailed);
    connect(&sweepService, &SweepService::stopped, m_sweep, &SweepWizard::onStopped);
    connect(m_sweep, &SweepWizard::openMapRequested, this, [this](const QString &path) {
        showCovarianceMaps();
        m_covarianceMaps->openSweep(path);
    });
    QAction *sweep = toolsMenu->addAction(tr("&Sweep…"), this, &MainWindow::showSweepWizard);
    sweep->setObjectName(QStringLiteral("sweepAction"));
    sweep->setStatusTip(tr("Record a pan/tilt sweep cell by cell for a covariance map, or resume one"));

    auto *conformance = new BoardConformanceDialog(m_pipeline.conformance(), this);
    m_views.push_back(View{QStringLiteral("boardConformance"), [conformance](const StationSnapshot &snapshot) {
                               if (conformance->isVisible())
                                   conformance->refresh(snapshot);
                           }});
    QAction *check = toolsMenu->addAction(tr("&Board conformance…"), this, [this, conformance] {
        const std::optional<NeighbourKey> selected = m_selection.selected();
        conformance->showFor(m_snapshot, selected ? std::optional(selected->slot) : std::nullopt);
    });
    check->setObjectName(QStringLiteral("boardConformanceAction"));
    check->setStatusTip(tr("Check a board against the numbered requirements of docs/protocol.md"));
}

void MainWindow::showSweepWizard() { openWizard(*m_sweep, m_snapshot, m_selection); }

void MainWindow::showCovarianceMaps()
{
    m_covarianceMaps->show();
    m_covarianceMaps->raise();
    m_covarianceMaps->activateWindow();
}

void MainWindow::showCalibrationWizard() { openWizard(*m_calibration, m_snapshot, m_selection); }

} // namespace reloki
