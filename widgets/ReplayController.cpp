#include "ReplayController.h"

#include "ReplayMarkers.h"
#include "ReplayService.h"
#include "ReplayTimeline.h"
#include "SessionSchema.h"

#include <QAction>
#include <QComboBox>
#include <QFileInfo>
#include <QKeySequence>
#include <QLabel>
#include <QMainWindow>
#include <QSlider>
#include <QStatusBar>
#include <QToolBar>

#include <algorithm>
#include <iterator>

namespace reloki {

namespace {

constexpr int kStatusMessageMs = 15000;
constexpr int kNormalSpeedIndex = 3;

/// A marker's tick: notes amber, a sweep's blue, a link lost red and back green.
QColor markerColour(const std::string &kind)
{
    if (kind == session::kMarkerUser)
        return QColor(0xf0, 0xa0, 0x00);
    if (kind == session::kMarkerLinkLost)
        return QColor(0xd0, 0x30, 0x30);
    if (kind == session::kMarkerLinkBack)
        return QColor(0x30, 0xa0, 0x40);
    if (kind == session::kMarkerSweepCell || kind == session::kMarkerRigCell || kind == session::kMarkerSweepCellEnd ||
        kind == session::kMarkerSweepPlan)
        return QColor(0x30, 0x80, 0xe0);
    return QColor(0x90, 0x90, 0x90);
}

} // namespace

ReplayController::ReplayController(ReplayService &replay, QMainWindow &window, const QString &path)
    : QObject(&window), m_service(replay), m_window(window), m_path(path)
{
    m_bar = new QToolBar(tr("Replay"), &window);
    m_bar->setObjectName(QStringLiteral("replayBar"));
    window.addToolBarBreak();
    window.addToolBar(Qt::TopToolBarArea, m_bar);

    m_playAction = m_bar->addAction(tr("Play"), this, &ReplayController::togglePlaying);
    m_playAction->setObjectName(QStringLiteral("replayPlayAction"));
    m_playAction->setShortcut(QKeySequence(Qt::Key_Space));
    m_stepAction = m_bar->addAction(tr("Step"), this, &ReplayController::step);
    m_stepAction->setObjectName(QStringLiteral("replayStepAction"));
    m_stepAction->setShortcut(QKeySequence(Qt::Key_Right));
    m_stepAction->setToolTip(tr("Pause and deliver up to the next RPP (Right)"));

    m_slider = new ReplayTimeline(m_bar);
    m_slider->setObjectName(QStringLiteral("replaySlider"));
    m_slider->setMinimumWidth(420);
    m_slider->setRange(0, 0);
    m_slider->setTracking(false); // seek on release, not for every pixel dragged
    m_slider->setToolTip(tr("Position in the recording: drag to seek"));
    m_bar->addWidget(m_slider);
    connect(m_slider, &QSlider::valueChanged, this, [this](int ms) {
        if (!m_movingSlider)
            seek(m_startUs + qint64(ms) * 1000);
    });
    connect(m_slider, &ReplayTimeline::markerClicked, this, [this](int index) {
        if (index >= 0 && static_cast<std::size_t>(index) < m_markers.size())
            seek(m_markers[static_cast<std::size_t>(index)].hostUs);
    });
    m_position = new QLabel(m_bar);
    m_position->setObjectName(QStringLiteral("replayPositionLabel"));
    m_position->setMinimumWidth(120);
    m_bar->addWidget(m_position);

    m_loopAction = m_bar->addAction(tr("Loop"));
    m_loopAction->setObjectName(QStringLiteral("replayLoopAction"));
    m_loopAction->setCheckable(true);
    m_loopAction->setToolTip(tr("Start again from the beginning at the end"));
    connect(m_loopAction, &QAction::toggled, &m_service, &ReplayService::setLoop);

    m_bar->addWidget(new QLabel(tr(" Speed "), m_bar));
    m_speed = new QComboBox(m_bar);
    m_speed->setObjectName(QStringLiteral("replaySpeedCombo"));
    for (const double speed : kSpeeds)
        m_speed->addItem(speed > 0.0 ? tr("%1x").arg(speed) : tr("max"), speed);
    m_speed->setCurrentIndex(kNormalSpeedIndex);
    m_speed->setToolTip(tr("Replay speed (plus/minus); max: as fast as possible"));
    m_bar->addWidget(m_speed);
    connect(m_speed, &QComboBox::currentIndexChanged, this, &ReplayController::applySpeed);

    // Window-wide keys; a text field still takes its own keys first.
    QAction *faster = addShortcut(QStringLiteral("replayFasterAction"), QKeySequence(Qt::Key_Plus));
    faster->setShortcuts({QKeySequence(Qt::Key_Plus), QKeySequence(Qt::Key_Equal)}); // '+' unshifted
    connect(faster, &QAction::triggered, this, [this] { changeSpeed(1); });
    connect(addShortcut(QStringLiteral("replaySlowerAction"), QKeySequence(Qt::Key_Minus)), &QAction::triggered, this,
            [this] { changeSpeed(-1); });
    connect(addShortcut(QStringLiteral("replayBackAction"), QKeySequence(Qt::Key_Left)), &QAction::triggered, this,
            [this] { seek(m_positionUs - kBackStepUs); });
    connect(addShortcut(QStringLiteral("replayJumpBackAction"), QKeySequence(Qt::SHIFT | Qt::Key_Left)),
            &QAction::triggered, this, [this] { seek(m_positionUs - kJumpUs); });
    connect(addShortcut(QStringLiteral("replayJumpForwardAction"), QKeySequence(Qt::SHIFT | Qt::Key_Right)),
            &QAction::triggered, this, [this] { seek(m_positionUs + kJumpUs); });

    for (QAction *action : {m_playAction, m_stepAction, m_loopAction})
        action->setEnabled(false);
    m_slider->setEnabled(false);
    m_position->setText(tr("opening…"));

    connect(&replay, &ReplayService::opened, this, &ReplayController::onOpened);
    connect(&replay, &ReplayService::positionChanged, this, &ReplayController::onPosition);
    connect(&replay, &ReplayService::markersRead, this, &ReplayController::onMarkers);
    connect(&replay, &ReplayService::playingChanged, this, [this](bool playing) {
        m_playing = playing;
        updatePlayAction();
    });
    connect(&replay, &ReplayService::finished, this, [this] {
        m_window.statusBar()->showMessage(tr("Replay finished: the end of %1").arg(m_path), kStatusMessageMs);
        emit finished();
    });
    connect(&replay, &ReplayService::failed, this, [this](const QString &message) {
        m_lastError = message;
        m_window.statusBar()->showMessage(tr("Replay: %1").arg(message), kStatusMessageMs);
        emit failed(message);
    });
    replay.open(path);
}

QAction *ReplayController::addShortcut(const QString &objectName, const QKeySequence &keys)
{
    auto *action = new QAction(&m_window);
    action->setObjectName(objectName);
    action->setShortcut(keys);
    action->setShortcutContext(Qt::WindowShortcut);
    m_window.addAction(action);
    return action;
}

void ReplayController::onOpened(const QString &path, qint64 startUs, qint64 endUs)
{
    m_open = true;
    m_path = path;
    m_startUs = startUs;
    m_endUs = endUs;
    m_positionUs = startUs;
    m_movingSlider = true;
    m_slider->setRange(0, static_cast<int>(std::max<qint64>(0, (endUs - startUs) / 1000)));
    m_slider->setValue(0);
    m_movingSlider = false;
    for (QAction *action : {m_playAction, m_stepAction, m_loopAction})
        action->setEnabled(true);
    m_slider->setEnabled(true);
    onPosition(startUs);
    m_window.statusBar()->showMessage(tr("Replaying %1 (%2 s)").arg(path, recordingSecondsText(endUs - startUs)), 5000);
    emit opened();
    m_service.play();
}

QSlider *ReplayController::slider() const { return m_slider; }

void ReplayController::onMarkers(const std::vector<SessionMarker> &markers)
{
    m_markers = markers;
    std::vector<ReplayTimeline::Marker> ticks;
    ticks.reserve(markers.size());
    for (const SessionMarker &marker : markers) {
        const qint64 intoUs = std::clamp<qint64>(marker.hostUs - m_startUs, 0, m_endUs - m_startUs);
        ticks.push_back({static_cast<int>(intoUs / 1000),
                         tr("%1 — %2 s").arg(markerTitle(marker), recordingSecondsText(intoUs)),
                         markerColour(marker.kind)});
    }
    m_slider->setMarkers(std::move(ticks));
}

void ReplayController::onPosition(qint64 positionUs)
{
    m_positionUs = positionUs;
    if (!m_slider->isSliderDown()) {
        m_movingSlider = true;
        m_slider->setValue(static_cast<int>((positionUs - m_startUs) / 1000));
        m_movingSlider = false;
    }
    m_position->setText(
        tr("%1 / %2 s").arg(recordingSecondsText(positionUs - m_startUs), recordingSecondsText(m_endUs - m_startUs)));
    emit positionChanged(positionUs);
}

void ReplayController::togglePlaying()
{
    if (!m_open)
        return;
    if (m_playing)
        m_service.pause();
    else
        m_service.play();
}

void ReplayController::seek(qint64 hostUs)
{
    if (m_open)
        m_service.seek(std::clamp(hostUs, m_startUs, m_endUs));
}

void ReplayController::step()
{
    if (m_open)
        m_service.step();
}

void ReplayController::changeSpeed(int delta)
{
    m_speed->setCurrentIndex(std::clamp(m_speed->currentIndex() + delta, 0, m_speed->count() - 1));
}

void ReplayController::applySpeed(int index)
{
    const double speed = m_speed->itemData(index).toDouble();
    if (speed > 0.0)
        m_service.setSpeed(speed);
    else
        m_service.setAsFastAsPossible(true);
}

void ReplayController::updatePlayAction()
{
    m_playAction->setText(m_playing ? tr("Pause") : tr("Play"));
    m_playAction->setToolTip(m_playing ? tr("Pause the replay (Space)") : tr("Play the replay (Space)"));
}

} // namespace reloki
