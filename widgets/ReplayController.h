#pragma once

#include "SessionReader.h"

#include <QObject>
#include <QString>

#include <vector>

class QAction;
class QComboBox;
class QLabel;
class QMainWindow;
class QSlider;
class QToolBar;

namespace reloki {

class ReplayService;
class ReplayTimeline;

/// The replay bar of a window running on a recording: play/pause (Space),
/// a time slider to seek, step one RPP (Right), back a second (Left),
/// seek ±10 s (Shift+Left/Right), loop, and a speed of 0.1x..10x or max
/// (plus/minus). The recording's markers are ticks on the slider (hover:
/// name and time; click: seek there). It opens the recording in the
/// pipeline thread through the ReplayService and starts playing it once
/// open; the clock and its links stay there, every control is a queued call.
class ReplayController : public QObject {
    Q_OBJECT
public:
    /// The speeds the bar offers; 0 stands for as fast as possible.
    static constexpr double kSpeeds[] = {0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 0.0};
    static constexpr qint64 kBackStepUs = 1'000'000;
    static constexpr qint64 kJumpUs = 10'000'000;

    /// Adds the bar to `window`'s toolbar area and opens `path`.
    ReplayController(ReplayService &replay, QMainWindow &window, const QString &path);

    QToolBar *bar() const { return m_bar; }
    QAction *playAction() const { return m_playAction; }
    QAction *stepAction() const { return m_stepAction; }
    QAction *loopAction() const { return m_loopAction; }
    QSlider *slider() const;
    ReplayTimeline *timeline() const { return m_slider; }
    /// The recording's markers, in host-time order (empty until read).
    const std::vector<SessionMarker> &markers() const { return m_markers; }
    QComboBox *speedCombo() const { return m_speed; }

    QString path() const { return m_path; }
    bool isOpen() const { return m_open; }
    bool isPlaying() const { return m_playing; }
    /// The host time of the recording replayed up to (the views' "now").
    qint64 positionUs() const { return m_positionUs; }
    qint64 startUs() const { return m_startUs; }
    qint64 endUs() const { return m_endUs; }
    QString lastError() const { return m_lastError; }

    void togglePlaying();
    void seek(qint64 hostUs);
    void step();
    /// Moves the speed choice by `delta` entries (plus: faster).
    void changeSpeed(int delta);

signals:
    void opened();
    void failed(const QString &message);
    void positionChanged(qint64 positionUs);
    /// The last frame of the recording was delivered (not while looping).
    void finished();

private:
    void onOpened(const QString &path, qint64 startUs, qint64 endUs);
    void onPosition(qint64 positionUs);
    void onMarkers(const std::vector<SessionMarker> &markers);
    void applySpeed(int index);
    void updatePlayAction();
    QAction *addShortcut(const QString &objectName, const QKeySequence &keys);

    ReplayService &m_service;
    QMainWindow &m_window;
    QString m_path;
    QToolBar *m_bar = nullptr;
    QAction *m_playAction = nullptr;
    QAction *m_stepAction = nullptr;
    QAction *m_loopAction = nullptr;
    ReplayTimeline *m_slider = nullptr;
    std::vector<SessionMarker> m_markers;
    QComboBox *m_speed = nullptr;
    QLabel *m_position = nullptr;
    QString m_lastError;
    qint64 m_startUs = 0;
    qint64 m_endUs = 0;
    qint64 m_positionUs = 0;
    bool m_open = false;
    bool m_playing = false;
    bool m_movingSlider = false;
};

} // namespace reloki
