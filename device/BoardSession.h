#pragma once

#include "FrameDecoder.h"
#include "Link.h"
#include "Messages.h"

#include <QElapsedTimer>
#include <QMetaType>
#include <QObject>
#include <QString>
#include <QTimer>

#include <memory>
#include <optional>

namespace reloki {

enum class BoardState {
    Connecting,   ///< opening the port
    Handshaking,  ///< open, waiting for board_info
    Connected,    ///< frames arriving
    Stale,        ///< no valid frame for the stale timeout
    Reconnecting, ///< the port went away; retrying with backoff
    Incompatible, ///< the board speaks another protocol major version
    Closed,
    /// A recording's board, its board_info known: it never goes stale (a
    /// paused replay is not a silent board).
    Replaying,
};

QString boardStateName(BoardState state);

/// Whether what a board reports is current: it is connected or replaying.
/// In any other state (stale, reconnecting, closed, ...) the station holds
/// only what the board reported before, which the views show as such.
inline bool boardIsLive(BoardState state) { return state == BoardState::Connected || state == BoardState::Replaying; }

/// One valid frame from a board, with the host time its bytes were read.
struct BoardFrame {
    qint64 hostTimeUs = 0;
    proto::DecodedFrame frame;
};

struct BoardSessionOptions {
    int staleAfterMs = 2000;
    int handshakeRetryMs = 1000;
    int reconnectInitialMs = 100;
    int reconnectMaxMs = 800; ///< keeps a replug reconnected within 2 s
    /// An open port with no valid frame for this long: likely no ReLoki
    /// board behind it (a console port, a terminal nobody writes to).
    int noFramesWarnMs = 5000;
    /// The link plays a recording (ReplayLink): the board is replaying
    /// once its board_info is known, and a pause makes it neither stale nor
    /// a port without frames.
    bool replay = false;
};

/// Everything about one board's connection: the decoder and its counters,
/// the handshake and version check, stale detection, reconnecting with
/// backoff, and the board's identity (id and USB serial), which survives a
/// replug under another port name. Lives in the pipeline thread; emits
/// value types. Never shows a dialog: errors are signals, once per connect
/// cycle.
class BoardSession : public QObject {
    Q_OBJECT
public:
    explicit BoardSession(std::unique_ptr<Link> link, BoardSessionOptions options = {}, QObject *parent = nullptr);
    ~BoardSession() override;

    void start();
    /// Stops for good; returns within the link's shutdown bound.
    void close();
    /// Reconnects on `port` from now on (a board back under another port
    /// name), closed or not; false when the link has no port to move.
    bool movePort(const QString &port);

    /// Sends a host message; returns the frame's sequence number (acks
    /// refer to it), or nullopt when the link refused it (backlog full).
    std::optional<std::uint16_t> send(const proto::Message &message);

    BoardState state() const { return m_state; }
    const std::optional<proto::BoardInfo> &boardInfo() const { return m_boardInfo; }
    const proto::LinkCounters &counters() const { return m_decoder.counters(); }
    int reconnects() const { return m_reconnects; }
    QString linkDescription() const { return m_link->description(); }
    /// The port's link, for a check that shares it (BorrowedLink).
    Link &link() const { return *m_link; }

signals:
    void stateChanged(reloki::BoardState state);
    void boardInfoReceived(const reloki::proto::BoardInfo &info);
    void frameReceived(const reloki::BoardFrame &frame);
    /// The board rebooted (sequence or device time went back): a new segment.
    void boardRebooted();
    void errorOccurred(const QString &message);
    void warning(const QString &message);
    /// The port is open but no valid frame came for noFramesWarnMs: what
    /// arrived instead, in words; once per connect cycle.
    void noFramesFromPort(const QString &message);

private:
    void setState(BoardState state);
    void onOpened();
    void onBytes(const QByteArray &bytes, qint64 hostTimeUs);
    void onLinkError(const QString &message);
    void onFrame(proto::DecodedFrame &&frame, qint64 hostTimeUs);
    void onBoardInfo(const proto::BoardInfo &info);
    void onTick();
    void scheduleReconnect();
    void reportOnce(const QString &message);
    void checkForFrames();

    std::unique_ptr<Link> m_link;
    BoardSessionOptions m_options;
    proto::FrameDecoder m_decoder;
    BoardState m_state = BoardState::Closed;
    std::optional<proto::BoardInfo> m_boardInfo;
    QTimer m_tick;
    QTimer m_reconnectTimer;
    QElapsedTimer m_sinceValidFrame;
    QElapsedTimer m_sinceHandshakeRequest;
    QElapsedTimer m_hostClock;
    QElapsedTimer m_sinceOpened;
    bool m_frameSinceOpened = false;
    bool m_noFramesReported = false;
    int m_backoffMs = 0;
    int m_reconnects = 0;
    bool m_everConnected = false;
    bool m_errorReported = false;
    std::uint16_t m_txSeq = 0;
};

} // namespace reloki

Q_DECLARE_METATYPE(reloki::BoardFrame)
Q_DECLARE_METATYPE(reloki::proto::BoardInfo)
