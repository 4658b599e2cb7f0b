// The station window's layout: the window and its views through
// WindowLayout, and the window's own entries (camera, trail, estimator,
// track display) between them.

#include "MainWindow.h"

#include "CameraState.h"
#include "SceneView.h"

#include <QAction>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>

#include <cmath>

namespace reloki {

namespace {

const QString kCameraKey = QStringLiteral("scene/camera");
const QString kTrailKey = QStringLiteral("scene/trailSeconds");
const QString kFilteredTracksKey = QStringLiteral("scene/filteredTracks");
const QString kEstimatorKey = QStringLiteral("estimate/method");
const QString kEllipsoidsKey = QStringLiteral("scene/ellipsoids");

QString layoutFileFilter() { return MainWindow::tr("Station layouts (*.ini);;All files (*)"); }

} // namespace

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
