#include "ReplayLink.h"

#include "Frame.h"
#include "SessionSchema.h"

#include <QFileInfo>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace reloki {

namespace {

constexpr int kPacedTickMs = 10;
constexpr qint64 kPositionIntervalMs = 33;
constexpr auto kBoardInfo = static_cast<std::uint8_t>(proto::MessageType::BoardInfo);
constexpr auto kParamValue = static_cast<std::uint8_t>(proto::MessageType::ParamValue);
constexpr auto kRppReport = static_cast<std::uint8_t>(proto::MessageType::RppReport);

// The decoded message and payload of one recorded frame, or nullopt when its
// bytes do not hold one valid frame.
std::optional<std::pair<proto::DecodedFrame, std::vector<std::uint8_t>>> parseRecordedFrame(const QByteArray &bytes)
{
    const std::span data(reinterpret_cast<const std::uint8_t *>(bytes.constData()),
                         static_cast<std::size_t>(bytes.size()));
    std::optional<proto::DecodedFrame> decoded;
    proto::FrameDecoder decoder;
    decoder.feed(data, [&](proto::DecodedFrame &&frame) {
        if (!decoded)
            decoded = std::move(frame);
    });
    if (!decoded || data.size() < proto::kHeaderBytes + proto::kCrcBytes)
        return std::nullopt;
    std::vector<std::uint8_t> payload(data.begin() + proto::kHeaderBytes, data.end() - proto::kCrcBytes);
    return std::pair(std::move(*decoded), std::move(payload));
}

} // namespace

// ---- ReplayClock -------------------------------------------------------

ReplayClock::ReplayClock(std::unique_ptr<SessionReader> reader) : m_reader(std::move(reader))
{
    m_timer.setTimerType(Qt::PreciseTimer);
    connect(&m_timer, &QTimer::timeout, this, &ReplayClock::tick);
}

ReplayClock::~ReplayClock()
{
    for (auto &[slot, link] : m_links)
        link->m_clock = nullptr;
}

Result<std::unique_ptr<ReplayClock>> ReplayClock::open(const QString &path)
{
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    if (!reader)
        return Error{reader.error()};
    return create(std::move(reader).value());
}

Result<std::unique_ptr<ReplayClock>> ReplayClock::create(std::unique_ptr<SessionReader> reader)
{
    Result<std::vector<SessionBoard>> boards = reader->boards();
    if (!boards)
        return Error{boards.error()};
    Result<std::optional<std::pair<qint64, qint64>>> range = reader->frameTimeRange();
    if (!range)
        return Error{range.error()};
    Result<std::vector<SessionFrame>> stateFrames = reader->framesOfTypes({kBoardInfo, kParamValue});
    if (!stateFrames)
        return Error{stateFrames.error()};
    Result<std::vector<SessionBoardInfo>> boardInfoRows = reader->boardInfos();
    if (!boardInfoRows)
        return Error{boardInfoRows.error()};

    std::unique_ptr<ReplayClock> clock(new ReplayClock(std::move(reader)));
    clock->m_boards = std::move(boards).value();
    if (*range) {
        clock->m_startUs = (*range)->first;
        clock->m_endUs = (*range)->second;
    }
    std::set<int> knownSlots;
    for (const SessionBoard &board : clock->m_boards)
        knownSlots.insert(board.slot);
    // Each slot becomes a board session: the bound on boards holds for the
    // slots the boards table missed too.
    const auto beyondBound = [&](int slot, const std::string &what) -> std::optional<Error> {
        if (slot >= 0 && slot < session::kMaxBoards)
            return std::nullopt;
        return Error{clock->path().toStdString() + ": " + what + " is of slot " + std::to_string(slot) +
                     "; a recording holds at most " + std::to_string(session::kMaxBoards) + " boards (slots 0 to " +
                     std::to_string(session::kMaxBoards - 1) + ")"};
    };
    const auto addState = [&](int slot, StateFrame state) {
        if (knownSlots.insert(slot).second) // a board the boards table missed
            clock->m_boards.push_back({slot, std::nullopt, {}, {}, state.position.hostUs});
        clock->m_stateFrames[slot].push_back(std::move(state));
    };
    std::set<std::pair<int, qint64>> boardInfoFrames; // (slot, host time)
    for (const SessionFrame &frame : *stateFrames) {
        if (std::optional<Error> error = beyondBound(frame.slot, "frame " + std::to_string(frame.id)))
            return *error;
        if (frame.type == kBoardInfo)
            boardInfoFrames.insert({frame.slot, frame.hostUs});
        // A damaged frame is left to the decoder to count when it plays;
        // it is never restored (a fresh CRC would hide the damage).
        auto parsed = parseRecordedFrame(frame.bytes);
        if (!parsed)
            continue;
        StateFrame state{frame.position(), frame.type, std::move(parsed->second), {}};
        if (const auto *value = std::get_if<proto::ParamValue>(&parsed->first.message))
            state.parameter = value->name;
        addState(frame.slot, std::move(state));
    }
    // A board that gave its board_info before the recording started has
    // it only in its row: the row answers its handshake as the frame would
    // (from the row's time on, before any frame of that time). The row of
    // a recorded frame (the same slot and host time) adds nothing to the
    // frame; a damaged row, like a damaged frame, is never restored; a row
    // of no board recorded makes none.
    for (const SessionBoardInfo &row : *boardInfoRows) {
        if (!row.info || !knownSlots.count(row.slot) || boardInfoFrames.count({row.slot, row.hostUs}))
            continue;
        StateFrame state{FramePosition::before(row.hostUs), kBoardInfo, {}, {}};
        proto::encodePayload(*row.info, state.payload);
        addState(row.slot, std::move(state));
    }
    for (auto &[slot, frames] : clock->m_stateFrames)
        std::stable_sort(frames.begin(), frames.end(),
                         [](const StateFrame &a, const StateFrame &b) { return a.position < b.position; });
    std::sort(clock->m_boards.begin(), clock->m_boards.end(),
              [](const SessionBoard &a, const SessionBoard &b) { return a.slot < b.slot; });
    clock->m_positionUs = clock->m_startUs;
    clock->m_readPosition = FramePosition::before(clock->m_startUs);
    clock->m_delivered = clock->m_readPosition;
    return clock;
}

std::unique_ptr<ReplayLink> ReplayClock::createLink(int slot)
{
    // Users know a board by its id; a recording that never got one still
    // tells its boards apart by their order in the file.
    QString board = QStringLiteral("board %1 of the file, not identified").arg(slot + 1);
    for (const SessionBoard &b : m_boards)
        if (b.slot == slot && b.boardId)
            board = QStringLiteral("board %1").arg(*b.boardId);
    std::unique_ptr<ReplayLink> link(new ReplayLink(
        *this, slot, QStringLiteral("replay of %1 (%2)").arg(QFileInfo(m_reader->path()).fileName(), board)));
    m_links[slot] = link.get();
    return link;
}

void ReplayClock::unregisterLink(ReplayLink *link)
{
    const auto it = m_links.find(link->slot());
    if (it != m_links.end() && it->second == link)
        m_links.erase(it);
}

bool ReplayClock::linkOpen(int slot) const
{
    const auto it = m_links.find(slot);
    return it != m_links.end() && it->second->isOpen();
}

bool ReplayClock::anyLinkOpening() const
{
    return std::any_of(m_links.begin(), m_links.end(), [](const auto &entry) { return entry.second->m_opening; });
}

const SessionFrame *ReplayClock::peek()
{
    if (m_next < m_buffer.size())
        return &m_buffer[m_next];
    if (m_exhausted || m_failed)
        return nullptr;
    Result<std::vector<SessionFrame>> frames = m_reader->readFrames(m_readPosition, kReadChunk);
    if (!frames) {
        fail(QString::fromStdString(frames.error()));
        return nullptr;
    }
    m_buffer = std::move(frames).value();
    m_next = 0;
    if (m_buffer.empty()) {
        m_exhausted = true;
        return nullptr;
    }
    // A damaged time index can hand back frames out of host-time order, or
    // the same frames again after the last one read: the replay would go
    // back in time, or round forever.
    FramePosition previous = m_readPosition;
    for (const SessionFrame &frame : m_buffer) {
        if (!(previous < frame.position())) {
            m_buffer.clear();
            fail(QStringLiteral("%1: frame %2 comes out of host-time order (at %3 us, after %4 us): the file's time "
                                "index is damaged")
                     .arg(m_reader->path())
                     .arg(frame.id)
                     .arg(frame.hostUs)
                     .arg(previous.hostUs));
            return nullptr;
        }
        previous = frame.position();
    }
    m_readPosition = m_buffer.back().position();
    return &m_buffer.front();
}

bool ReplayClock::atEnd() { return peek() == nullptr; }

const SessionFrame *ReplayClock::nextBufferedFrame(int slot) const
{
    for (std::size_t i = m_next; i < m_buffer.size(); ++i)
        if (m_buffer[i].slot == slot)
            return &m_buffer[i];
    return nullptr;
}

std::vector<const ReplayClock::StateFrame *> ReplayClock::stateOf(int slot) const
{
    std::vector<const StateFrame *> state;
    const auto it = m_stateFrames.find(slot);
    if (it == m_stateFrames.end())
        return state;
    const StateFrame *boardInfo = nullptr;
    std::map<std::string, const StateFrame *> parameters;
    for (const StateFrame &frame : it->second) {
        if (frame.position > m_delivered)
            break;
        if (frame.type == kBoardInfo)
            boardInfo = &frame;
        else
            parameters[frame.parameter] = &frame;
    }
    if (boardInfo)
        state.push_back(boardInfo);
    for (const auto &[name, frame] : parameters)
        state.push_back(frame);
    return state;
}

bool ReplayClock::deliver(qint64 untilUs, qint64 maxFrames, bool stopAfterRpp)
{
    qint64 count = 0;
    while (count < maxFrames && (m_playing || stopAfterRpp)) {
        const SessionFrame *front = peek();
        if (!front || front->hostUs > untilUs)
            break;
        // Frames one read brought (same board, same host time) go out as
        // one chunk of bytes, as the port delivered them.
        std::size_t end = m_next;
        bool reachedRpp = false;
        while (end < m_buffer.size() && count + static_cast<qint64>(end - m_next) < maxFrames &&
               (end == m_next || (m_buffer[end].slot == front->slot && m_buffer[end].hostUs == front->hostUs))) {
            reachedRpp = m_buffer[end].type == kRppReport && linkOpen(front->slot);
            ++end;
            if (stopAfterRpp && reachedRpp)
                break;
        }
        const std::span<const SessionFrame> group(m_buffer.data() + m_next, end - m_next);
        m_next = end;
        // The link restores state from what came before this group, so the
        // position moves on only once the group is out.
        if (const auto it = m_links.find(group.front().slot); it != m_links.end() && it->second->isOpen())
            it->second->deliverRecorded(group);
        m_delivered = group.back().position();
        m_positionUs = std::max(m_positionUs, group.back().hostUs);
        m_framesDelivered += group.size();
        count += static_cast<qint64>(group.size());
        if (stopAfterRpp && reachedRpp)
            return true;
    }
    return false;
}

qint64 ReplayClock::durationUs() const
{
    qint64 duration = 0;
    return __builtin_sub_overflow(m_endUs, m_startUs, &duration) ? std::numeric_limits<qint64>::max() : duration;
}

void ReplayClock::tick()
{
    if (!m_playing) {
        m_timer.stop();
        return;
    }
    if (anyLinkOpening()) {
        reanchor(); // start timing once every board can hear
        return;
    }
    m_delivering = true;
    if (m_asFastAsPossible) {
        deliver(std::numeric_limits<qint64>::max(), kFramesPerTurn, false);
    } else {
        // Saturated: a damaged file's host times may sit at the end of the range.
        const qint64 aheadUs = std::llround(static_cast<double>(m_wall.nsecsElapsed()) / 1000.0 * m_speed);
        qint64 target = 0;
        if (__builtin_add_overflow(m_anchorUs, aheadUs, &target))
            target = std::numeric_limits<qint64>::max();
        deliver(target, std::numeric_limits<qint64>::max(), false);
        if (m_playing) // a file still being recorded may run past its first end
            m_positionUs = std::max(m_positionUs, std::min(target, m_endUs));
    }
    m_delivering = false;
    if (m_failed || !m_playing)
        return;
    if (atEnd())
        finishOrLoop();
    else
        emitPosition(false);
}

void ReplayClock::finishOrLoop()
{
    if (m_failed)
        return;
    if (m_loop && m_endUs > m_startUs) {
        m_positionUs = m_endUs;
        emitPosition(true); // played to the end before it starts again
        seek(m_startUs);
        return;
    }
    const bool wasPlaying = m_playing;
    m_playing = false;
    m_timer.stop();
    m_positionUs = m_endUs;
    emitPosition(true);
    if (wasPlaying)
        emit playingChanged(false);
    emit finished();
}

void ReplayClock::play()
{
    if (m_playing)
        return;
    if (atEnd() && !m_failed)
        seek(m_startUs);
    if (m_failed) // reading on failed (fail() said why): a seek tries again
        return;
    m_playing = true;
    reanchor();
    m_timer.start(m_asFastAsPossible ? 0 : kPacedTickMs);
    emit playingChanged(true);
}

void ReplayClock::pause()
{
    if (!m_playing)
        return;
    m_playing = false;
    m_timer.stop();
    emitPosition(true);
    emit playingChanged(false);
}

void ReplayClock::seek(qint64 hostUs)
{
    if (m_delivering) { // called from a frame's handler: after the frame
        QTimer::singleShot(0, this, [this, hostUs] { seek(hostUs); });
        return;
    }
    const qint64 target = std::clamp(hostUs, m_startUs, m_endUs);
    m_buffer.clear();
    m_next = 0;
    m_exhausted = false;
    m_failed = false;
    m_readPosition = FramePosition::before(target);
    m_delivered = m_readPosition;
    m_positionUs = target;
    reanchor();
    peek(); // the first chunk: each link learns the sequence it continues
    std::vector<ReplayLink *> links;
    for (const auto &[slot, link] : m_links)
        links.push_back(link);
    for (ReplayLink *link : links)
        link->restart();
    emit sought(target);
    emitPosition(true);
}

void ReplayClock::stepRpp()
{
    if (m_delivering || anyLinkOpening()) { // after the frame, or once every board can hear
        QTimer::singleShot(0, this, &ReplayClock::stepRpp);
        return;
    }
    pause();
    m_delivering = true;
    deliver(std::numeric_limits<qint64>::max(), std::numeric_limits<qint64>::max(), true);
    m_delivering = false;
    if (m_failed)
        return;
    emitPosition(true);
    if (atEnd())
        finishOrLoop();
}

void ReplayClock::setSpeed(double factor)
{
    if (!std::isfinite(factor))
        return;
    m_speed = std::clamp(factor, kMinSpeed, kMaxSpeed);
    setAsFastAsPossible(false);
}

void ReplayClock::setAsFastAsPossible(bool enabled)
{
    m_asFastAsPossible = enabled;
    reanchor();
    if (m_playing)
        m_timer.setInterval(enabled ? 0 : kPacedTickMs);
}

void ReplayClock::setLoop(bool enabled) { m_loop = enabled; }

void ReplayClock::reanchor()
{
    m_anchorUs = m_positionUs;
    m_wall.start();
}

void ReplayClock::emitPosition(bool force)
{
    if (!force && m_sinceEmit.isValid() && m_sinceEmit.elapsed() < kPositionIntervalMs)
        return;
    m_sinceEmit.start();
    if (!force && m_positionUs == m_lastEmittedUs)
        return;
    m_lastEmittedUs = m_positionUs;
    emit positionChanged(m_positionUs);
}

void ReplayClock::fail(const QString &message)
{
    m_failed = true;
    const bool wasPlaying = m_playing;
    m_playing = false;
    m_timer.stop();
    if (wasPlaying)
        emit playingChanged(false);
    emit errorOccurred(message);
}

// ---- ReplayLink --------------------------------------------------------

ReplayLink::ReplayLink(ReplayClock &clock, int slot, QString description)
    : m_clock(&clock), m_slot(slot), m_description(std::move(description))
{}

ReplayLink::~ReplayLink()
{
    if (m_clock)
        m_clock->unregisterLink(this);
}

QString ReplayLink::description() const { return m_description; }

void ReplayLink::open()
{
    if (m_open || m_opening)
        return;
    m_opening = true; // asynchronous like a port: opened() follows
    QTimer::singleShot(0, this, &ReplayLink::finishOpen);
}

void ReplayLink::finishOpen()
{
    if (!m_opening)
        return; // closed meanwhile
    m_opening = false;
    if (!m_clock) {
        emit errorOccurred(m_description + QStringLiteral(": the replay is closed"));
        return;
    }
    m_open = true;
    m_sequence.reset();
    m_restorePending = true; // opened mid-recording: what the board said before
    m_handshakeOpen = true;
    emit opened();
    scheduleFlush();
}

void ReplayLink::close()
{
    m_opening = false;
    if (!m_open)
        return;
    m_open = false;
    m_replies.clear();
    m_boardInfoRequested = false;
    emit closed();
}

void ReplayLink::restart()
{
    if (!m_open)
        return;
    m_sequence.reset();
    m_replies.clear();
    m_restorePending = true;
    m_handshakeOpen = true;
    m_boardInfoRequested = false;
    emit opened(); // the session resets its decoder and handshakes
    if (m_clock)
        flushPending(m_clock->positionUs());
}

bool ReplayLink::write(const QByteArray &bytes)
{
    if (!m_open)
        return false;
    std::vector<proto::DecodedFrame> requests;
    m_hostDecoder.feed(
        std::span(reinterpret_cast<const std::uint8_t *>(bytes.constData()), static_cast<std::size_t>(bytes.size())),
        [&](proto::DecodedFrame &&frame) { requests.push_back(std::move(frame)); });
    for (const proto::DecodedFrame &request : requests)
        answer(request);
    // Replies go out from the event loop, never from inside the session's
    // own call (which may be in the middle of decoding).
    scheduleFlush();
    return true;
}

void ReplayLink::answer(const proto::DecodedFrame &request)
{
    using proto::AckCode;
    if (std::holds_alternative<proto::BoardInfoRequest>(request.message)) {
        // The handshake; later retries (a paused replay looks stale) wait
        // for the recorded frames to bring the session back.
        if (m_handshakeOpen)
            m_boardInfoRequested = true;
        return;
    }
    if (!m_clock)
        return;
    const std::vector<const ReplayClock::StateFrame *> state = m_clock->stateOf(m_slot);
    if (std::holds_alternative<proto::ParamListRequest>(request.message)) {
        bool any = false;
        for (const ReplayClock::StateFrame *frame : state) {
            if (frame->type == kParamValue) {
                m_replies.push_back({frame->type, frame->payload});
                any = true;
            }
        }
        if (!any)
            queueAck(request, AckCode::BadRequest, "the recording holds no parameter values up to here");
    } else if (const auto *get = std::get_if<proto::ParamGet>(&request.message)) {
        const auto found = std::find_if(state.begin(), state.end(), [&](const ReplayClock::StateFrame *frame) {
            return frame->type == kParamValue && frame->parameter == get->name;
        });
        if (found != state.end())
            m_replies.push_back({(*found)->type, (*found)->payload});
        else
            queueAck(request, AckCode::UnknownParameter,
                     "the recording holds no value of " + get->name + " up to here");
    } else if (std::holds_alternative<proto::ParamSet>(request.message) ||
               std::holds_alternative<proto::ParamSave>(request.message) ||
               std::holds_alternative<proto::ParamReset>(request.message) ||
               std::holds_alternative<proto::Reboot>(request.message)) {
        queueAck(request, AckCode::ReadOnly, "a replayed recording cannot be changed");
    } else if (std::holds_alternative<proto::CirRequest>(request.message)) {
        queueAck(request, AckCode::BadRequest, "a replayed recording has no CIR snapshots on request");
    }
}

void ReplayLink::queueAck(const proto::DecodedFrame &request, proto::AckCode code, std::string detail)
{
    PendingFrame reply{static_cast<std::uint8_t>(proto::MessageType::Ack), {}};
    proto::encodePayload(proto::Ack{request.type, request.seq, code, std::move(detail)}, reply.payload);
    m_replies.push_back(std::move(reply));
}

void ReplayLink::scheduleFlush()
{
    if (m_flushScheduled)
        return;
    m_flushScheduled = true;
    QTimer::singleShot(0, this, [this] {
        m_flushScheduled = false;
        if (m_clock && (!m_clock->m_delivering))
            flushPending(m_clock->positionUs());
    });
}

void ReplayLink::flushPending(qint64 hostUs)
{
    if (!m_open || !m_clock || (!m_restorePending && !m_boardInfoRequested && m_replies.empty()))
        return;
    if (!m_sequence) {
        // Number what is sent so that the next recorded frame follows it
        // without a gap; until that frame is known, wait for it.
        if (const SessionFrame *next = m_clock->nextBufferedFrame(m_slot))
            m_sequence.emplace(static_cast<std::uint16_t>(next->seq - 1), static_cast<std::uint64_t>(next->deviceUs));
        else if (m_clock->allRead())
            m_sequence.emplace(0, 0); // nothing follows
        else
            return;
    }
    const std::vector<const ReplayClock::StateFrame *> state = m_clock->stateOf(m_slot);
    for (const ReplayClock::StateFrame *frame : state) {
        const bool isBoardInfo = frame->type == kBoardInfo;
        if (m_restorePending || (isBoardInfo && m_boardInfoRequested)) {
            inject(frame->type, frame->payload, hostUs);
            if (isBoardInfo)
                m_handshakeOpen = false;
        }
    }
    m_restorePending = false;
    m_boardInfoRequested = false;
    const std::vector<PendingFrame> replies = std::exchange(m_replies, {});
    for (const PendingFrame &reply : replies)
        inject(reply.type, reply.payload, hostUs);
}

void ReplayLink::inject(std::uint8_t type, std::span<const std::uint8_t> payload, qint64 hostUs)
{
    std::vector<std::uint8_t> frame;
    proto::encodeRawFrame(type, payload, m_sequence->first, m_sequence->second, frame);
    emit bytesReceived(QByteArray(reinterpret_cast<const char *>(frame.data()), static_cast<qsizetype>(frame.size())),
                       hostUs);
}

void ReplayLink::deliverRecorded(std::span<const SessionFrame> frames)
{
    if (!m_open || frames.empty())
        return;
    if (!m_sequence)
        m_sequence.emplace(static_cast<std::uint16_t>(frames.front().seq - 1),
                           static_cast<std::uint64_t>(frames.front().deviceUs));
    flushPending(frames.front().hostUs);
    QByteArray bytes;
    if (frames.size() == 1) {
        bytes = frames.front().bytes;
    } else {
        qsizetype size = 0;
        for (const SessionFrame &frame : frames)
            size += frame.bytes.size();
        bytes.reserve(size);
        for (const SessionFrame &frame : frames)
            bytes.append(frame.bytes);
    }
    for (const SessionFrame &frame : frames)
        if (frame.type == kBoardInfo)
            m_handshakeOpen = false;
    m_sequence.emplace(frames.back().seq, static_cast<std::uint64_t>(frames.back().deviceUs));
    emit bytesReceived(bytes, frames.front().hostUs);
}

} // namespace reloki
