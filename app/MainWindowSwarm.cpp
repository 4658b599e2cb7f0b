// The swarm frame in the station window: the frame selector's "Swarm (in
// board N's frame)" entries, the "Boards are upright" constraint and the
// top-down map; the pipeline places the boards, the window draws them.

#include "MainWindow.h"

#include "EstimationService.h"
#include "PipelineHost.h"
#include "SceneSwarm.h"
#include "SceneView.h"
#include "SwarmPlacement.h"
#include "WindowLayout.h"

#include <QAction>
#include <QComboBox>
#include <QSettings>
#include <QToolBar>

namespace reloki {

namespace {

// The frame selector's entries carry their board's slot (Qt::UserRole);
// a swarm entry carries its reference board's id too.
constexpr int kSwarmReferenceRole = Qt::UserRole + 1;

const QString kSwarmReferenceKey = QStringLiteral("scene/swarmReference");
const QString kUprightBoardsKey = QStringLiteral("scene/uprightBoards");
const QString kTopDownMapKey = QStringLiteral("scene/topDownMap");

} // namespace

void MainWindow::createSwarmControls()
{
    m_uprightBoards = m_sceneToolBar->addAction(tr("Boards are upright"));
    m_uprightBoards->setObjectName(QStringLiteral("uprightBoardsAction"));
    m_uprightBoards->setCheckable(true);
    m_uprightBoards->setToolTip(
        tr("A constraint on the swarm frame, not a guess: every board's roll and pitch are held at zero (boards "
           "standing on a floor, as on robots), which fixes the rotation a board seen by one other board alone "
           "leaves free. Off: all three rotations of every board are estimated."));
    connect(m_uprightBoards, &QAction::toggled, this, [this] { setSwarmReference(m_swarmReference); });

    m_topDownMap = m_sceneToolBar->addAction(tr("Top-down map"));
    m_topDownMap->setObjectName(QStringLiteral("topDownMapAction"));
    m_topDownMap->setCheckable(true);
    m_topDownMap->setToolTip(tr("The 3D view as a map: looking straight down z without perspective, every board "
                                "of the swarm frame in view"));
    connect(m_topDownMap, &QAction::toggled, this, [this](bool on) {
        if (m_sceneView && m_sceneView->isTopDownMap() != on)
            m_sceneView->setTopDownMap(on);
    });
    m_topDownMap->setEnabled(m_sceneView != nullptr);
}

void MainWindow::addSwarmFrames()
{
    for (const BoardView &board : m_snapshot.boards) {
        if (!board.info)
            continue;
        m_frameBoard->addItem(tr("Swarm (in board %1's frame)").arg(board.info->boardId), board.slot);
        m_frameBoard->setItemData(m_frameBoard->count() - 1, board.info->boardId, kSwarmReferenceRole);
        m_frameBoard->setItemData(m_frameBoard->count() - 1,
                                  tr("Every board placed in board %1's frame from the boards' ranges and bearings "
                                     "to one another")
                                      .arg(board.info->boardId),
                                  Qt::ToolTipRole);
    }
}

int MainWindow::frameIndex() const
{
    for (int i = 0; i < m_frameBoard->count(); ++i) {
        const QVariant reference = m_frameBoard->itemData(i, kSwarmReferenceRole);
        if (m_swarmReference ? reference.isValid() && reference.toUInt() == *m_swarmReference
                             : !reference.isValid() && m_frameBoard->itemData(i).toInt() == m_selection.frameSlot())
            return i;
    }
    return -1;
}

void MainWindow::chooseFrame(int index)
{
    if (index < 0)
        return;
    const QVariant reference = m_frameBoard->itemData(index, kSwarmReferenceRole);
    setSwarmReference(reference.isValid() ? std::optional(static_cast<std::uint16_t>(reference.toUInt()))
                                          : std::nullopt);
    // The frame board is the reference board in the swarm frame: its array
    // and its neighbours lead the views that follow one board.
    m_selection.setFrameSlot(m_frameBoard->itemData(index).toInt());
    updateFrameBoards();
    refreshViews();
}

void MainWindow::setSwarmReference(std::optional<std::uint16_t> boardId)
{
    const bool wasOn = m_swarmReference.has_value();
    m_swarmReference = boardId;
    if (!boardId) {
        if (wasOn)
            m_pipeline.estimation().setSwarm(std::nullopt);
        return;
    }
    SwarmFeedSettings settings;
    settings.estimator.referenceBoardId = *boardId;
    settings.estimator.upright = m_uprightBoards->isChecked();
    m_pipeline.estimation().setSwarm(settings);
}

const SwarmView *MainWindow::shownSwarm() const
{
    // Nothing until the first update in this frame: an old frame's poses would mislead.
    if (!m_swarmReference || !m_snapshot.swarm || m_snapshot.swarm->referenceBoardId != *m_swarmReference)
        return nullptr;
    return &*m_snapshot.swarm;
}

void MainWindow::refreshScene()
{
    if (!m_sceneView)
        return;
    if (m_swarmReference) {
        const bool current = shownSwarm() != nullptr;
        m_sceneView->setSwarmBoards(current ? SceneSwarm::boards(m_snapshot) : std::vector<SwarmBoardMarker>{});
        m_sceneView->setNeighbours(
            current ? SceneSwarm::neighbours(m_snapshot, m_selection.selected(), trailSeconds(), trackDisplay())
                    : std::vector<NeighbourMarker>{});
    } else {
        m_sceneView->setSwarmBoards({});
        m_sceneView->setNeighbours(SceneNeighbours::markers(m_snapshot, m_selection.frameSlot(), m_selection.selected(),
                                                            trailSeconds(), trackDisplay()));
    }
    // A camera preset or a layout ends the map.
    if (m_topDownMap->isChecked() != m_sceneView->isTopDownMap())
        m_topDownMap->setChecked(m_sceneView->isTopDownMap());
}

QString MainWindow::swarmCaption() const
{
    const std::uint16_t reference = *m_swarmReference;
    const SwarmView *shown = shownSwarm();
    if (!shown || shown->poses.empty())
        return tr("Swarm in board %1's frame — waiting for the boards' ranges and bearings").arg(reference);
    const SwarmView &swarm = *shown;
    int placed = 0;
    QStringList reasons;
    for (const SwarmPose &pose : swarm.poses) {
        placed += pose.status == SwarmStatus::Ok;
        QString reason = swarmPlacementReason(pose, swarm);
        // Two lines at most each, so the caption fits beside the frame convention.
        if (!reason.isEmpty())
            reasons << reason.replace(QStringLiteral(" ("), QStringLiteral("\n    ("));
    }
    QString caption = tr("Swarm in board %1's frame%2 — %3 of %n board(s) placed", nullptr, int(swarm.poses.size()))
                          .arg(reference)
                          .arg(swarm.upright ? tr(", boards upright") : QString())
                          .arg(placed);
    for (const QString &reason : reasons)
        caption += QLatin1Char('\n') + reason;
    return caption;
}

void MainWindow::saveSwarmSettings(QSettings &settings) const
{
    // 0: one board's frame.
    settings.setValue(kSwarmReferenceKey, m_swarmReference ? int(*m_swarmReference) : 0);
    settings.setValue(kUprightBoardsKey, m_uprightBoards->isChecked());
    settings.setValue(kTopDownMapKey, m_topDownMap->isChecked());
}

bool MainWindow::checkSwarmSettings(const QSettings &settings, QString *error)
{
    const auto fail = [error](const QString &message) {
        if (error)
            *error = message;
        return false;
    };
    for (const QString &key : {kUprightBoardsKey, kTopDownMapKey}) {
        if (const QString problem = WindowLayout::switchProblem(settings, key); !problem.isEmpty())
            return fail(problem);
    }
    if (settings.contains(kSwarmReferenceKey)) {
        bool ok = false;
        const int reference = settings.value(kSwarmReferenceKey).toInt(&ok);
        if (!ok || reference < 0 || reference > 0xffff)
            return fail(tr("its %1 is \"%2\", not a board id (1 to 65535, or 0 for one board's frame)")
                            .arg(kSwarmReferenceKey, settings.value(kSwarmReferenceKey).toString()));
    }
    return true;
}

void MainWindow::restoreSwarmSettings(const QSettings &settings)
{
    if (settings.contains(kUprightBoardsKey))
        m_uprightBoards->setChecked(settings.value(kUprightBoardsKey).toBool());
    if (settings.contains(kSwarmReferenceKey)) {
        bool ok = false;
        const int reference = settings.value(kSwarmReferenceKey).toInt(&ok);
        setSwarmReference(ok && reference > 0 && reference <= 0xffff
                              ? std::optional(static_cast<std::uint16_t>(reference))
                              : std::nullopt);
        // The selector finds the entry once the board is heard.
        m_frameBoardsKey.clear();
    }
    // After the camera, which ends the map.
    if (settings.contains(kTopDownMapKey))
        m_topDownMap->setChecked(settings.value(kTopDownMapKey).toBool());
}

} // namespace reloki
