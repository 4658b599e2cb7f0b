#include "RecordingController.h"

#include "RecordingService.h"

#include <QAction>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QToolBar>

namespace reloki {

namespace {

constexpr int kStatusMessageMs = 15000;

QString sizeText(qint64 bytes)
{
    if (bytes < 1024 * 1024)
        return RecordingController::tr("%1 kB").arg(double(bytes) / 1024.0, 0, 'f', 0);
    return RecordingController::tr("%1 MB").arg(double(bytes) / (1024.0 * 1024.0), 0, 'f', 1);
}

QString durationText(double seconds)
{
    const auto whole = static_cast<qint64>(seconds);
    return QStringLiteral("%1:%2:%3")
        .arg(whole / 3600)
        .arg((whole / 60) % 60, 2, 10, QLatin1Char('0'))
        .arg(whole % 60, 2, 10, QLatin1Char('0'));
}

} // namespace

QString RecordingController::folderSettingsKey() { return QStringLiteral("recording/folder"); }

QString RecordingController::defaultFolder()
{
    const QString documents = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
    if (!documents.isEmpty())
        return QDir(documents).filePath(QStringLiteral("ReLoki"));
    return QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation))
        .filePath(QStringLiteral("recordings"));
}

RecordingController::RecordingController(RecordingService &recording, QMainWindow &window, QMenu &menu)
    : QObject(&window), m_service(recording), m_window(window)
{
    m_recordAction = menu.addAction(tr("&Record"), this, &RecordingController::toggleRecording);
    m_recordAction->setObjectName(QStringLiteral("recordAction"));
    m_recordAction->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
    m_markerAction = menu.addAction(tr("Add &marker…"), this, &RecordingController::addMarker);
    m_markerAction->setObjectName(QStringLiteral("addMarkerAction"));
    m_markerAction->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_M));
    m_markerAction->setToolTip(tr("Add a marker with a note to the recording at this moment"));
    menu.addSeparator();
    m_folderAction = menu.addAction(tr("Recording &folder…"), this, &RecordingController::chooseFolder);
    m_folderAction->setObjectName(QStringLiteral("recordingFolderAction"));

    QToolBar *toolBar = window.addToolBar(tr("Recording"));
    toolBar->setObjectName(QStringLiteral("recordingToolBar"));
    toolBar->addAction(m_recordAction);
    toolBar->addAction(m_markerAction);

    m_indicator = new QLabel(&window);
    m_indicator->setObjectName(QStringLiteral("recordingIndicator"));
    m_indicator->setVisible(false);
    window.statusBar()->addPermanentWidget(m_indicator);

    m_notePrompt = [this]() -> std::optional<QString> {
        bool ok = false;
        const QString note =
            QInputDialog::getText(&m_window, tr("Add marker"), tr("Note:"), QLineEdit::Normal, QString(), &ok);
        if (!ok)
            return std::nullopt;
        return note;
    };

    connect(&recording, &RecordingService::started, this, &RecordingController::onStarted);
    connect(&recording, &RecordingService::stopped, this, &RecordingController::onStopped);
    // A last batch's figures can arrive after the file closed: the closed
    // file's own size stays.
    connect(&recording, &RecordingService::statsChanged, this, [this](const RecorderStats &stats) {
        if (m_recording)
            m_stats = stats;
    });
    m_indicatorTimer.setInterval(kIndicatorIntervalMs);
    connect(&m_indicatorTimer, &QTimer::timeout, this, &RecordingController::updateIndicator);
    updateActions();
}

QString RecordingController::folder() const
{
    const QString stored = QSettings().value(folderSettingsKey()).toString();
    return stored.isEmpty() ? defaultFolder() : stored;
}

void RecordingController::setFolder(const QString &folder)
{
    QSettings().setValue(folderSettingsKey(), folder);
    m_folderAction->setToolTip(tr("New recordings go to %1").arg(folder));
}

void RecordingController::setUnavailable(const QString &reason)
{
    m_unavailable = reason;
    updateActions();
}

void RecordingController::toggleRecording()
{
    if (m_pending || !m_unavailable.isEmpty())
        return;
    m_pending = true;
    if (m_recording) {
        m_service.stop();
    } else {
        m_window.statusBar()->showMessage(tr("Starting a recording in %1…").arg(folder()), 3000);
        m_service.start(folder(), m_recorderOptions);
    }
    updateActions();
}

void RecordingController::addMarker()
{
    if (!m_recording)
        return;
    const std::optional<QString> note = m_notePrompt();
    if (!note || !m_recording)
        return;
    m_service.addMarker(*note);
    m_window.statusBar()->showMessage(note->isEmpty() ? tr("Marker added") : tr("Marker added: %1").arg(*note), 3000);
}

void RecordingController::onStarted(const QString &path)
{
    m_pending = false;
    m_recording = true;
    m_path = path;
    m_lastError.clear();
    m_stats = RecorderStats{};
    m_stats.recording = true;
    m_indicator->setVisible(true);
    m_indicatorTimer.start();
    updateIndicator();
    updateActions();
    m_window.statusBar()->showMessage(tr("Recording to %1").arg(path), 5000);
    emit started(path);
}

void RecordingController::onStopped(const QString &path, const RecorderStats &stats, const QString &error)
{
    m_pending = false;
    m_recording = false;
    if (!path.isEmpty())
        m_path = path;
    m_lastError = error;
    if (stats.bytesOnDisk > 0 || stats.framesWritten > 0)
        m_stats = stats;
    m_stats.recording = false;
    m_indicatorTimer.stop();
    m_indicator->setVisible(false);
    updateActions();
    if (error.isEmpty()) {
        m_window.statusBar()->showMessage(
            tr("Recorded %1 frames (%2, %3) to %4")
                .arg(m_stats.framesWritten)
                .arg(sizeText(m_stats.bytesOnDisk), durationText(m_stats.durationS), m_path),
            kStatusMessageMs);
    } else {
        m_window.statusBar()->showMessage(tr("Recording stopped: %1").arg(error), kStatusMessageMs);
    }
    emit stopped(m_path, error);
}

void RecordingController::chooseFolder()
{
    const QString chosen = QFileDialog::getExistingDirectory(&m_window, tr("Recording folder"), folder());
    if (!chosen.isEmpty())
        setFolder(chosen);
}

void RecordingController::updateActions()
{
    const bool available = m_unavailable.isEmpty();
    m_recordAction->setEnabled(available && !m_pending);
    m_recordAction->setText(m_recording ? tr("Stop &recording") : tr("&Record"));
    m_recordAction->setToolTip(!available    ? m_unavailable
                               : m_recording ? tr("Stop the recording and close its file (Ctrl+R)")
                                             : tr("Record the boards to a new file in %1 (Ctrl+R)").arg(folder()));
    m_markerAction->setEnabled(m_recording);
    m_folderAction->setEnabled(available);
}

void RecordingController::updateIndicator()
{
    // The recorder's figures arrive with each batch; the duration is its
    // own, so the indicator shows what is on disk.
    m_indicator->setText(
        tr("● REC %1  %2  %3")
            .arg(QFileInfo(m_path).fileName(), durationText(m_stats.durationS), sizeText(m_stats.bytesOnDisk)));
    m_indicator->setStyleSheet(QStringLiteral("color: #d03030; font-weight: bold;"));
    m_indicator->setToolTip(tr("Recording to %1: %2 frames, %3 estimates, %4 markers")
                                .arg(m_path)
                                .arg(m_stats.framesWritten)
                                .arg(m_stats.estimatesWritten)
                                .arg(m_stats.markersWritten));
}

} // namespace reloki
