#pragma once

#include "Recorder.h"

#include <QObject>
#include <QString>
#include <QTimer>

#include <functional>
#include <optional>

class QAction;
class QLabel;
class QMainWindow;
class QMenu;

namespace reloki {

class RecordingService;

/// Recording from the window: Record/Stop (Ctrl+R), Add marker… (Ctrl+M)
/// and Recording folder…, and a status-bar indicator with the file, its
/// size and duration (about once a second). The recorder lives in the
/// pipeline thread; this only asks the RecordingService and shows its answers.
/// A write error is shown in the status bar (the log panel has it too),
/// never in a modal dialog, and the live views go on.
class RecordingController : public QObject {
    Q_OBJECT
public:
    static constexpr int kIndicatorIntervalMs = 1000;
    /// QSettings key of the recording folder.
    static QString folderSettingsKey();
    /// Documents/ReLoki, or the application data folder without Documents.
    static QString defaultFolder();

    /// Adds the actions to `menu` and the window's main toolbar area, and
    /// the indicator to its status bar.
    RecordingController(RecordingService &recording, QMainWindow &window, QMenu &menu);

    QAction *recordAction() const { return m_recordAction; }
    QAction *markerAction() const { return m_markerAction; }
    QAction *folderAction() const { return m_folderAction; }
    QLabel *indicator() const { return m_indicator; }

    /// The folder new recordings go to (from QSettings, else the default).
    QString folder() const;
    void setFolder(const QString &folder);
    /// Replaces the note dialog of Add marker… (nullopt: cancelled), so a
    /// test can add a marker without a modal dialog.
    void setNotePrompt(std::function<std::optional<QString>()> prompt) { m_notePrompt = std::move(prompt); }
    /// What new recordings are made with (a test caps the file size to see
    /// the disk-full path).
    void setRecorderOptions(const RecorderOptions &options) { m_recorderOptions = options; }
    /// Recording cannot be started (e.g. while replaying a recording).
    void setUnavailable(const QString &reason);

    bool isRecording() const { return m_recording; }
    /// The file of the running or last recording.
    QString path() const { return m_path; }
    /// Why the last recording stopped or did not start; empty after a clean stop.
    QString lastError() const { return m_lastError; }
    RecorderStats lastStats() const { return m_stats; }

    void toggleRecording();
    void addMarker();

signals:
    void started(const QString &path);
    /// `error` empty: stopped by the user, the file closed cleanly.
    void stopped(const QString &path, const QString &error);

private:
    void onStarted(const QString &path);
    void onStopped(const QString &path, const RecorderStats &stats, const QString &error);
    void chooseFolder();
    void updateActions();
    void updateIndicator();

    RecordingService &m_service;
    QMainWindow &m_window;
    QAction *m_recordAction = nullptr;
    QAction *m_markerAction = nullptr;
    QAction *m_folderAction = nullptr;
    QLabel *m_indicator = nullptr;
    QTimer m_indicatorTimer;
    std::function<std::optional<QString>()> m_notePrompt;
    RecorderOptions m_recorderOptions;
    RecorderStats m_stats;
    QString m_path;
    QString m_lastError;
    QString m_unavailable;
    bool m_recording = false;
    bool m_pending = false; ///< a start or stop asked and not answered yet
};

} // namespace reloki
