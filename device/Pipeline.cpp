#include "Pipeline.h"

#include "Angles.h"
#include "HostClock.h"
#include "Recorder.h"

#include <algorithm>

namespace reloki {

namespace {
constexpr qint64 kPublishIntervalUs = 20'000;
} // namespace

Pipeline::Pipeline(StationState &state, QObject *parent) : QObject(parent), m_state(state)
{
    qRegisterMetaType<NeighbourSample>();
    qRegisterMetaType<std::vector<SwarmPose>>();
}

Pipeline::~Pipeline() { closeAll(); }

int Pipeline::addBoard(std::unique_ptr<Link> link, BoardSessionOptions options)
{
    const int slot = static_cast<int>(m_boards.size());
    auto board = std::make_unique<Board>();
    board->session = std::make_unique<BoardSession>(std::move(link), options);
    board->view.slot = slot;
    board->view.link = board->session->linkDescription();
    board->estimator.setMethod(m_method);
    board->estimator.setCorrection(correctionFor({}));
    board->tracks = m_tracking;
    BoardSession *session = board->session.get();
    connect(session, &BoardSession::frameReceived, this,
            [this, slot](const BoardFrame &frame) { onFrame(slot, frame); });
    connect(session, &BoardSession::stateChanged, this, [this, slot](BoardState state) {
        followLink(slot, state);
        sayPresence(slot, state);
        publishBoard(slot);
    });
    connect(session, &BoardSession::boardInfoReceived, this, [this, slot] { takeBackIntoItsSlot(slot); });
    connect(session, &BoardSession::boardRebooted, this, [this, slot] {
        m_state.startNewSegment(slot);
        log(slot, proto::Severity::Warning, QStringLiteral("board rebooted: a new segment starts"));
    });
    connect(session, &BoardSession::errorOccurred, this, [this, slot, session](const QString &message) {
        Board &lost = *m_boards[static_cast<std::size_t>(slot)];
        // The error that ends a live board's connection is the detail of
        // the plain words that say so, as the state changes.
        if (lost.presence.takeError(session->state(), message))
            return;
        lost.view.lastError = message;
        log(slot, proto::Severity::Error, message);
        publishBoard(slot);
    });
    connect(session, &BoardSession::warning, this,
            [this, slot](const QString &message) { log(slot, proto::Severity::Warning, message); });
    connect(session, &BoardSession::noFramesFromPort, this, [this, slot](const QString &message) {
        m_boards[static_cast<std::size_t>(slot)]->view.lastError = message;
        log(slot, proto::Severity::Warning, message);
        publishBoard(slot);
    });
    m_boards.push_back(std::move(board));
    publishBoard(slot);
    session->start();
    recordBoard(slot);
    emit boardAdded(slot);
    return slot;
}

bool Pipeline::moveBoard(int slot, const QString &port)
{
    if (slot < 0 || slot >= boardCount() || !session(slot).movePort(port))
        return false;
    Board &board = *m_boards[static_cast<std::size_t>(slot)];
    board.view.link = board.session->linkDescription();
    board.view.lastError.clear();
    log(slot, proto::Severity::Info, QStringLiteral("reconnecting on %1").arg(port));
    publishBoard(slot);
    return true;
}

void Pipeline::takeBackIntoItsSlot(int slot)
{
    const std::optional<proto::BoardInfo> &info = session(slot).boardInfo();
    if (!info || info->usbSerial.empty())
        return;
    for (int home = 0; home < boardCount(); ++home) {
        const BoardSession &other = session(home);
        const BoardState state = other.state();
        const bool away = state == BoardState::Reconnecting || state == BoardState::Stale ||
                          state == BoardState::Connecting || state == BoardState::Handshaking;
        if (home == slot || !away || !other.boardInfo() || other.boardInfo()->boardId != info->boardId ||
            other.boardInfo()->usbSerial != info->usbSerial)
            continue;
        const QString port = session(slot).linkDescription();
        session(slot).close();
        m_boards[static_cast<std::size_t>(slot)]->view.handedToSlot = home;
        publishBoard(slot);
        log(home, proto::Severity::Info,
            QStringLiteral("board %1 (USB serial %2) is back on %3: it takes its place again")
                .arg(info->boardId)
                .arg(QString::fromStdString(info->usbSerial), port));
        moveBoard(home, port);
        return;
    }
}

void Pipeline::setRecorder(Recorder *recorder)
{
    m_recorder = recorder;
    for (int slot = 0; slot < boardCount(); ++slot)
        recordBoard(slot);
}

void Pipeline::recordBoard(int slot)
{
    if (!m_recorder)
        return;
    BoardSession &board = session(slot);
    m_recorder->recordBoard(slot, board.linkDescription(), board.boardInfo());
    if (board.state() == BoardState::Connected || board.state() == BoardState::Stale)
        board.send(proto::ParamListRequest{});
}

void Pipeline::closeAll()
{
    for (auto &board : m_boards)
        board->session->close();
}

void Pipeline::onFrame(int slot, const BoardFrame &boardFrame)
{
    Board &board = *m_boards[static_cast<std::size_t>(slot)];
    const proto::DecodedFrame &frame = boardFrame.frame;
    if (board.linkBackUs)
        markLinkBack(slot, boardFrame.hostTimeUs);
    board.view.lastFrameHostUs = boardFrame.hostTimeUs;
    m_state.countMessage(slot, boardFrame.hostTimeUs, frame);
    if (const auto *rpp = std::get_if<proto::RppReport>(&frame.message)) {
        NeighbourSample sample = board.estimator.estimate(*rpp, boardFrame.hostTimeUs, frame.deviceTimeUs);
        sample.slot = slot;
        sample.newSegment = frame.newSegment;
        board.tracks.apply(sample);
        m_state.addSample(sample);
        // The update a sample completes is of the samples before it.
        if (m_swarm)
            publishSwarm(m_swarm->add(sample));
        emit sampleAdded(sample);
        if (m_recorder)
            m_recorder->recordFrame(slot, boardFrame, &sample);
    } else if (m_recorder) {
        m_recorder->recordFrame(slot, boardFrame);
    }
    if (const auto *info = std::get_if<proto::BoardInfo>(&frame.message)) {
        // Which table the board has, and whether it applies.
        auto applied = [&board] {
            return std::pair{board.estimator.correction(), board.estimator.correctionProblem().has_value()};
        };
        const auto before = applied();
        board.estimator.setBoardInfo(*info);
        // Its serial may pick another of the tables opened (a table set
        // for the slot alone, by a re-estimation, stays), another array may
        // no longer be the table's (or now be it).
        if (!m_corrections.empty())
            board.estimator.setCorrection(correctionFor(info->usbSerial));
        if (applied() != before)
            logCorrection(slot);
        // A board (re)connected or rebooted: its parameters may be new.
        if (m_recorder)
            board.session->send(proto::ParamListRequest{});
        if (!board.estimator.lastError().empty())
            log(slot, proto::Severity::Error, QString::fromStdString(board.estimator.lastError()));
    } else if (const auto *value = std::get_if<proto::ParamValue>(&frame.message)) {
        if (!board.estimator.setParameter(value->name, value->value))
            log(slot, proto::Severity::Warning,
                QStringLiteral("the station cannot use %1 for its recomputation: %2")
                    .arg(QString::fromStdString(value->name), QString::fromStdString(board.estimator.lastError())));
    } else if (const auto *health = std::get_if<proto::Health>(&frame.message)) {
        board.view.health = *health;
    } else if (const auto *line = std::get_if<proto::LogLine>(&frame.message)) {
        log(slot, line->severity, QString::fromStdString(line->text));
    }
    // Counters change with every frame; views refresh at most 60 times a
    // second, so publishing them more often only costs copies.
    if (!std::holds_alternative<proto::RppReport>(frame.message) ||
        boardFrame.hostTimeUs - board.lastPublishedUs >= kPublishIntervalUs) {
        board.lastPublishedUs = boardFrame.hostTimeUs;
        publishBoard(slot);
    }
}

void Pipeline::followLink(int slot, BoardState state)
{
    Board &board = *m_boards[static_cast<std::size_t>(slot)];
    switch (state) {
    case BoardState::Handshaking:
    case BoardState::Replaying:
    case BoardState::Connected:
    case BoardState::Stale:
        if (board.linkLost)
            board.linkBackUs = hostTimeUs();
        board.linkLost = false;
        board.linkOpen = true;
        break;
    case BoardState::Reconnecting:
        if (board.linkBackUs)
            markLinkBack(slot, *board.linkBackUs);
        // Now is after the last byte the lost port delivered (its bytes
        // come before its error). A port that never opened leaves no gap.
        if (board.linkOpen && m_recorder)
            m_recorder->markLinkLost(slot, board.session->linkDescription(), hostTimeUs());
        board.linkLost = board.linkLost || board.linkOpen;
        board.linkOpen = false;
        break;
    case BoardState::Connecting:
    case BoardState::Incompatible:
    case BoardState::Closed:
        if (board.linkBackUs)
            markLinkBack(slot, *board.linkBackUs);
        board.linkOpen = false;
        break;
    }
}

void Pipeline::markLinkBack(int slot, qint64 hostUs)
{
    // The serial link stamps bytes on its own thread, so the first bytes of
    // the new connection may be stamped before the pipeline hears that the
    // port opened: the mark goes no later than the first frame after it.
    Board &board = *m_boards[static_cast<std::size_t>(slot)];
    if (m_recorder && board.linkBackUs)
        m_recorder->markLinkBack(slot, board.session->linkDescription(), std::min(*board.linkBackUs, hostUs));
    board.linkBackUs.reset();
}

void Pipeline::sayPresence(int slot, BoardState state)
{
    Board &board = *m_boards[static_cast<std::size_t>(slot)];
    const std::optional<proto::BoardInfo> &info = board.session->boardInfo();
    const QString name =
        info ? QStringLiteral("board %1").arg(info->boardId) : QStringLiteral("the board on %1").arg(board.view.link);
    const std::optional<BoardPresence::Line> line =
        board.presence.follow(state, name, hostTimeUs(), board.view.lastFrameHostUs);
    if (!line)
        return;
    if (line->severity >= proto::Severity::Warning)
        board.view.lastError = line->text;
    log(slot, line->severity, line->text);
}

void Pipeline::publishBoard(int slot)
{
    Board &board = *m_boards[static_cast<std::size_t>(slot)];
    board.view.state = board.session->state();
    board.view.info = board.session->boardInfo();
    board.view.counters = board.session->counters();
    board.view.reconnects = board.session->reconnects();
    board.view.thresholdDeg = radToDeg(board.estimator.settings().estimator.thresholdRad);
    m_state.updateBoard(board.view);
}

void Pipeline::setTracking(const TrackerConfig &config, double rangeSigmaM, double bearingSigmaRad)
{
    m_tracking = NeighbourTracks(config, rangeSigmaM, bearingSigmaRad);
    for (auto &board : m_boards)
        board->tracks = m_tracking;
}

void Pipeline::setSwarm(const std::optional<SwarmFeedSettings> &settings)
{
    if (!settings) {
        m_swarm.reset();
        m_state.setSwarm(std::nullopt);
        return;
    }
    const SwarmEstimatorConfig &wanted = settings->estimator;
    if (m_swarm && m_swarm->settings().estimator.referenceBoardId == wanted.referenceBoardId &&
        m_swarm->settings().estimator.upright == wanted.upright)
        return;
    m_swarm.emplace(*settings);
    m_state.setSwarm(wanted.referenceBoardId, wanted.upright);
}

void Pipeline::restartSwarm()
{
    if (!m_swarm)
        return;
    const SwarmFeedSettings settings = m_swarm->settings();
    m_swarm.emplace(settings);
    m_state.setSwarm(settings.estimator.referenceBoardId, settings.estimator.upright);
}

void Pipeline::finishSwarm()
{
    if (m_swarm)
        publishSwarm(m_swarm->finish());
}

void Pipeline::publishSwarm(const std::vector<SwarmPose> &poses)
{
    if (poses.empty())
        return;
    m_state.addSwarmUpdate(poses);
    if (m_recorder)
        m_recorder->recordSwarmPoses(poses);
    emit swarmUpdated(poses);
}

void Pipeline::addCorrection(std::shared_ptr<const CorrectionTable> table)
{
    if (!table)
        return;
    std::erase_if(m_corrections, [&](const auto &opened) { return opened->boardSerial() == table->boardSerial(); });
    m_corrections.push_back(std::move(table));
    for (std::size_t slot = 0; slot < m_boards.size(); ++slot) {
        Board &board = *m_boards[slot];
        const std::optional<proto::BoardInfo> &info = board.view.info;
        board.estimator.setCorrection(correctionFor(info ? info->usbSerial : std::string()));
        logCorrection(static_cast<int>(slot));
    }
}

void Pipeline::clearCorrections()
{
    m_corrections.clear();
    for (auto &board : m_boards)
        board->estimator.setCorrection(nullptr);
}

std::shared_ptr<const CorrectionTable> Pipeline::correctionFor(const std::string &usbSerial) const
{
    for (auto it = m_corrections.rbegin(); it != m_corrections.rend(); ++it)
        if (!usbSerial.empty() && (*it)->boardSerial() == usbSerial)
            return *it;
    for (auto it = m_corrections.rbegin(); it != m_corrections.rend(); ++it)
        if ((*it)->boardSerial().empty())
            return *it;
    // Only other boards' tables: a board that has said its serial gets the
    // newest, so that its estimator says why it does not apply; one that
    // has not, none (a board's table must not touch another board).
    return usbSerial.empty() || m_corrections.empty() ? nullptr : m_corrections.back();
}

void Pipeline::logCorrection(int slot)
{
    const BoardEstimator &estimator = m_boards[static_cast<std::size_t>(slot)]->estimator;
    if (!estimator.correction()) {
        if (!m_corrections.empty())
            log(slot, proto::Severity::Warning,
                QStringLiteral("no correction table is applied to this board until it says its USB serial (the "
                               "tables opened name their boards)"));
        return;
    }
    const std::optional<std::string> &problem = estimator.correctionProblem();
    if (problem)
        log(slot, proto::Severity::Warning,
            QStringLiteral("the correction table is not applied to this board: %1")
                .arg(QString::fromStdString(*problem)));
    else
        log(slot, proto::Severity::Info, QStringLiteral("the correction table corrects this board's estimates"));
}

void Pipeline::log(int slot, proto::Severity severity, const QString &text)
{
    m_state.addLog(StationLogEntry{hostTimeUs(), slot, severity, text});
}

} // namespace reloki
