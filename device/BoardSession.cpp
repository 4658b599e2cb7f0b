#include "BoardSession.h"

#include "Frame.h"

#include <QLoggingCategory>

#include <algorithm>

Q_LOGGING_CATEGORY(lcBoard, "reloki.device.board", QtWarningMsg)

namespace reloki {

namespace {
constexpr int kTickMs = 100;
} // namespace

QString boardStateName(BoardState state)
{
    switch (state) {
    case BoardState::Connecting:
        return QStringLiteral("connecting");
    case BoardState::Handshaking:
        return QStringLiteral("handshaking");
    case BoardState::Connected:
        return QStringLiteral("connected");
    case BoardState::Stale:
        return QStringLiteral("stale");
    case BoardState::Reconnecting:
        return QStringLiteral("reconnecting");
    case BoardState::Incompatible:
        return QStringLiteral("incompatible");
    case BoardState::Replaying:
        return QStringLiteral("replaying");
    case BoardState::Closed:
        break;
    }
    return QStringLiteral("closed");
}

BoardSession::BoardSession(std::unique_ptr<Link> link, BoardSessionOptions options, QObject *parent)
    : QObject(parent), m_link(std::move(link)), m_options(options)
{
    qRegisterMetaType<BoardFrame>();
    qRegisterMetaType<proto::BoardInfo>();
    qRegisterMetaType<BoardState>();
    connect(m_link.get(), &Link::opened, this, &BoardSession::onOpened);
    connect(m_link.get(), &Link::bytesReceived, this, &BoardSession::onBytes);
    connect(m_link.get(), &Link::errorOccurred, this, &BoardSession::onLinkError);
    connect(m_link.get(), &Link::warning, this, &BoardSession::warning);
    m_tick.setInterval(kTickMs);
    connect(&m_tick, &QTimer::timeout, this, &BoardSession::onTick);
    m_reconnectTimer.setSingleShot(true);
    connect(&m_reconnectTimer, &QTimer::timeout, this, [this] {
        if (m_state == BoardState::Reconnecting)
            m_link->open();
    });
    m_hostClock.start();
}

BoardSession::~BoardSession() { close(); }

void BoardSession::start()
{
    m_backoffMs = m_options.reconnectInitialMs;
    setState(BoardState::Connecting);
    m_tick.start();
    m_link->open();
}

void BoardSession::close()
{
    if (m_state == BoardState::Closed)
        return;
    m_tick.stop();
    m_reconnectTimer.stop();
    setState(BoardState::Closed);
    m_link->close();
}

bool BoardSession::movePort(const QString &port)
{
    if (!m_link->movePort(port))
        return false;
    m_errorReported = false;
    if (m_state == BoardState::Closed || m_state == BoardState::Incompatible) {
        start();
        return true;
    }
    m_tick.start();
    m_backoffMs = m_options.reconnectInitialMs;
    scheduleReconnect();
    return true;
}

std::optional<std::uint16_t> BoardSession::send(const proto::Message &message)
{
    const std::uint16_t seq = m_txSeq;
    const std::vector<std::uint8_t> frame =
        proto::encodeFrame(message, seq, static_cast<std::uint64_t>(m_hostClock.nsecsElapsed() / 1000));
    if (!m_link->write(QByteArray(reinterpret_cast<const char *>(frame.data()), static_cast<qsizetype>(frame.size()))))
        return std::nullopt;
    ++m_txSeq;
    return seq;
}

void BoardSession::setState(BoardState state)
{
    if (state == m_state)
        return;
    m_state = state;
    emit stateChanged(state);
}

void BoardSession::onOpened()
{
    if (m_state == BoardState::Closed || m_state == BoardState::Incompatible)
        return;
    if (m_state == BoardState::Reconnecting)
        ++m_reconnects;
    m_backoffMs = m_options.reconnectInitialMs;
    m_decoder.resetStream();
    m_sinceValidFrame.start();
    m_sinceOpened.start();
    m_frameSinceOpened = false;
    m_noFramesReported = false;
    setState(BoardState::Handshaking);
    send(proto::BoardInfoRequest{});
    m_sinceHandshakeRequest.start();
}

void BoardSession::onBytes(const QByteArray &bytes, qint64 hostTimeUs)
{
    if (m_state == BoardState::Closed || m_state == BoardState::Incompatible)
        return;
    m_decoder.feed(
        std::span(reinterpret_cast<const std::uint8_t *>(bytes.constData()), static_cast<std::size_t>(bytes.size())),
        [&](proto::DecodedFrame &&frame) { onFrame(std::move(frame), hostTimeUs); });
}

void BoardSession::onFrame(proto::DecodedFrame &&frame, qint64 hostTimeUs)
{
    m_sinceValidFrame.start();
    m_frameSinceOpened = true;
    if (frame.newSegment) {
        qCInfo(lcBoard) << m_link->description() << "board rebooted";
        emit boardRebooted();
        if (m_state != BoardState::Incompatible) {
            setState(BoardState::Handshaking);
            send(proto::BoardInfoRequest{});
            m_sinceHandshakeRequest.start();
        }
    }
    if (const auto *info = std::get_if<proto::BoardInfo>(&frame.message))
        onBoardInfo(*info);
    if (m_state == BoardState::Incompatible || m_state == BoardState::Closed)
        return;
    if (m_state == BoardState::Stale)
        setState(BoardState::Connected);
    emit frameReceived(BoardFrame{hostTimeUs, std::move(frame)});
}

void BoardSession::onBoardInfo(const proto::BoardInfo &info)
{
    if (proto::protocolMajor(info.protocolVersion) != proto::protocolMajor(proto::kProtocolVersion)) {
        const QString message =
            QStringLiteral(
                "%1: board %2 speaks protocol %3, this station speaks %4; update the board's firmware or the station")
                .arg(m_link->description())
                .arg(info.boardId)
                .arg(QString::fromStdString(proto::protocolVersionText(info.protocolVersion)),
                     QString::fromStdString(proto::protocolVersionText(proto::kProtocolVersion)));
        m_tick.stop();
        m_reconnectTimer.stop();
        setState(BoardState::Incompatible);
        m_link->close();
        emit errorOccurred(message);
        return;
    }
    if (m_boardInfo && (m_boardInfo->boardId != info.boardId || m_boardInfo->usbSerial != info.usbSerial)) {
        emit warning(QStringLiteral("%1: a different board answered (id %2, serial %3; was id %4, serial %5)")
                         .arg(m_link->description())
                         .arg(info.boardId)
                         .arg(QString::fromStdString(info.usbSerial))
                         .arg(m_boardInfo->boardId)
                         .arg(QString::fromStdString(m_boardInfo->usbSerial)));
    }
    m_boardInfo = info;
    if (!info.usbSerial.empty())
        m_link->rememberUsbSerial(QString::fromStdString(info.usbSerial));
    m_everConnected = true;
    m_errorReported = false; // a new connect cycle may report again
    setState(m_options.replay ? BoardState::Replaying : BoardState::Connected);
    emit boardInfoReceived(info);
}

void BoardSession::onLinkError(const QString &message)
{
    if (m_state == BoardState::Closed || m_state == BoardState::Incompatible)
        return;
    reportOnce(message);
    scheduleReconnect();
}

void BoardSession::scheduleReconnect()
{
    setState(BoardState::Reconnecting);
    m_link->close();
    m_reconnectTimer.start(m_backoffMs);
    m_backoffMs = std::min(m_backoffMs * 2, m_options.reconnectMaxMs);
}

void BoardSession::reportOnce(const QString &message)
{
    if (m_errorReported)
        return;
    m_errorReported = true;
    emit errorOccurred(message);
}

void BoardSession::checkForFrames()
{
    if (m_frameSinceOpened || m_noFramesReported || !m_sinceOpened.isValid() ||
        m_sinceOpened.elapsed() < m_options.noFramesWarnMs)
        return;
    m_noFramesReported = true;
    const proto::LinkCounters &c = m_decoder.counters();
    emit noFramesFromPort(QStringLiteral("%1: no frames from this port for %2 s: is a ReLoki board on it? (%3 "
                                         "byte(s) received, %4 of them garbage, %5 bad frame(s))")
                              .arg(m_link->description())
                              .arg(m_sinceOpened.elapsed() / 1000)
                              .arg(c.bytes)
                              .arg(c.droppedBytes)
                              .arg(c.crcErrors + c.malformed + c.oversizeFrames));
}

void BoardSession::onTick()
{
    if ((m_state == BoardState::Handshaking || m_state == BoardState::Stale) && !m_options.replay)
        checkForFrames();
    switch (m_state) {
    case BoardState::Handshaking:
        if (m_sinceHandshakeRequest.elapsed() >= m_options.handshakeRetryMs) {
            send(proto::BoardInfoRequest{});
            m_sinceHandshakeRequest.start();
        }
        [[fallthrough]];
    case BoardState::Connected:
        if (!m_options.replay && m_sinceValidFrame.isValid() && m_sinceValidFrame.elapsed() >= m_options.staleAfterMs)
            setState(BoardState::Stale);
        break;
    case BoardState::Stale:
        if (m_sinceHandshakeRequest.elapsed() >= m_options.handshakeRetryMs) {
            // A rebooted or replugged board may have missed the first request.
            send(proto::BoardInfoRequest{});
            m_sinceHandshakeRequest.start();
        }
        break;
    case BoardState::Replaying:
    case BoardState::Connecting:
    case BoardState::Reconnecting:
    case BoardState::Incompatible:
    case BoardState::Closed:
        break;
    }
}

} // namespace reloki
