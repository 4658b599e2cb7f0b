#pragma once

// Replay: a session recording fed back through the live pipeline. The
// clock and its links are one unit (the clock pushes each board's frames
// into that board's link), so they share this header.

#include "FrameDecoder.h"
#include "Link.h"
#include "Messages.h"
#include "SessionReader.h"

#include <QElapsedTimer>
#include <QPointer>
#include <QTimer>

#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace reloki {

class ReplayLink;

/// Plays a session recording back in host-time order, driving one
/// ReplayLink per recorded board, so several boards replay together, each
/// through its own BoardSession and estimator as a live board would.
///
/// Controls: play, pause, seek, step one RPP, loop, a speed of 0.1x to 10x,
/// or as fast as possible (a chunk of frames per event-loop turn, so the
/// pipeline thread keeps serving its other events). Position and duration
/// are host times of the recording, for a time slider.
///
/// Lives in the pipeline thread with its links and its reader; the controls
/// are slots, so the GUI thread calls them queued.
class ReplayClock : public QObject {
    Q_OBJECT
public:
    static constexpr double kMinSpeed = 0.1;
    static constexpr double kMaxSpeed = 10.0;
    /// Frames delivered per event-loop turn as fast as possible.
    static constexpr int kFramesPerTurn = 256;
    /// Frames read from the file at a time.
    static constexpr int kReadChunk = 2048;

    /// Opens the recording (SessionReader::open) and reads the frames a
    /// seek restores (board_info, param_value). Errors name the file.
    static Result<std::unique_ptr<ReplayClock>> open(const QString &path);
    static Result<std::unique_ptr<ReplayClock>> create(std::unique_ptr<SessionReader> reader);
    ~ReplayClock() override;

    /// The boards of the recording, by slot.
    const std::vector<SessionBoard> &boards() const { return m_boards; }
    /// A link that plays the frames of `slot` (for Pipeline::addBoard).
    /// Frames of slots without an open link are skipped, as a closed
    /// port's bytes are lost.
    std::unique_ptr<ReplayLink> createLink(int slot);

    SessionReader &reader() { return *m_reader; }
    const QString &path() const { return m_reader->path(); }
    /// Host times of the first and the last frame (0 in a file without frames).
    qint64 startUs() const { return m_startUs; }
    qint64 endUs() const { return m_endUs; }
    /// endUs - startUs, saturated: a damaged file's host times may span
    /// more than a qint64 holds.
    qint64 durationUs() const;
    /// The host time replayed up to: every frame before it has been
    /// delivered, none after it.
    qint64 positionUs() const { return m_positionUs; }
    bool isPlaying() const { return m_playing; }
    double speed() const { return m_speed; }
    bool asFastAsPossible() const { return m_asFastAsPossible; }
    bool loops() const { return m_loop; }
    /// Frames read from the file and handed on (to an open link or skipped).
    quint64 framesDelivered() const { return m_framesDelivered; }
    /// Every frame has been delivered.
    bool atEnd();

public slots:
    /// Plays from the position (from the start again when at the end).
    void play();
    void pause();
    /// Goes on from the first frame at or after `hostUs` (clamped to the
    /// recording). Each board's session starts a new stream there, and its
    /// estimator gets the board info and parameter values the recording
    /// held at that point.
    void seek(qint64 hostUs);
    /// Pauses, then delivers the frames up to and including the next RPP
    /// report of a board with an open link.
    void stepRpp();
    /// Times real time, clamped to 0.1 .. 10; ends as-fast-as-possible.
    void setSpeed(double factor);
    void setAsFastAsPossible(bool enabled);
    /// At the end, start again from the beginning instead of finishing.
    void setLoop(bool enabled);

signals:
    /// About 30 times a second at most while playing, and after every
    /// seek, step, pause and the end.
    void positionChanged(qint64 positionUs);
    void playingChanged(bool playing);
    /// A seek (or a loop) moved the position to `positionUs`; the frames
    /// between were not played. Comes before its positionChanged.
    void sought(qint64 positionUs);
    /// The last frame was delivered (not emitted while looping).
    void finished();
    /// Reading the file failed midway (damaged or truncated); the replay
    /// paused. Names the file.
    void errorOccurred(const QString &message);

private:
    friend class ReplayLink;

    /// A board_info or param_value frame a seek may restore.
    struct StateFrame {
        FramePosition position;
        std::uint8_t type = 0;
        std::vector<std::uint8_t> payload;
        std::string parameter; ///< param_value: its name
    };

    explicit ReplayClock(std::unique_ptr<SessionReader> reader);
    void tick();
    const SessionFrame *peek();
    /// Delivers frames up to host time `untilUs`, at most `maxFrames`; with
    /// `stopAfterRpp`, up to and including one RPP report of an open link.
    /// Returns whether that RPP was reached.
    bool deliver(qint64 untilUs, qint64 maxFrames, bool stopAfterRpp);
    void finishOrLoop();
    void reanchor();
    void emitPosition(bool force);
    void fail(const QString &message);
    bool linkOpen(int slot) const;
    bool anyLinkOpening() const;
    /// The latest board_info and the latest value of each parameter of
    /// `slot` among the frames delivered so far.
    std::vector<const StateFrame *> stateOf(int slot) const;
    /// Every frame has been read and delivered (reads nothing, unlike atEnd()).
    bool allRead() const { return m_exhausted && m_next >= m_buffer.size(); }
    /// The next frame of `slot` already read, if any.
    const SessionFrame *nextBufferedFrame(int slot) const;
    void unregisterLink(ReplayLink *link);

    std::unique_ptr<SessionReader> m_reader;
    std::vector<SessionBoard> m_boards;
    std::map<int, std::vector<StateFrame>> m_stateFrames;
    std::map<int, ReplayLink *> m_links;

    std::vector<SessionFrame> m_buffer;
    std::size_t m_next = 0;
    FramePosition m_readPosition;
    FramePosition m_delivered; ///< just after the last frame delivered
    bool m_exhausted = false;
    bool m_failed = false;

    qint64 m_startUs = 0;
    qint64 m_endUs = 0;
    qint64 m_positionUs = 0;
    qint64 m_anchorUs = 0;
    qint64 m_lastEmittedUs = -1;
    QElapsedTimer m_wall;
    QElapsedTimer m_sinceEmit;
    QTimer m_timer;
    double m_speed = 1.0;
    bool m_playing = false;
    bool m_asFastAsPossible = false;
    bool m_loop = false;
    bool m_delivering = false;
    quint64 m_framesDelivered = 0;
};

/// One recorded board as a Link: the frames its ReplayClock delivers come
/// out of bytesReceived() with their recorded host times, so the board's
/// BoardSession, decoder and estimator run exactly as they did live.
///
/// Toward the session it behaves like the board did: the recorded
/// board_info answers the handshake (after a seek the link answers with the
/// board_info and parameter values the recording held there, numbered to
/// continue the stream without a gap); parameter reads are answered from
/// the recording, and writes, saves, resets, reboots and CIR requests get
/// an ack refusing them (a recording cannot change). A seek opens a new
/// stream: the link emits opened() again, so the session starts afresh
/// rather than seeing the jump as a reboot.
class ReplayLink : public Link {
    Q_OBJECT
public:
    ~ReplayLink() override;

    void open() override;
    void close() override;
    bool write(const QByteArray &bytes) override;
    QString description() const override;

    int slot() const { return m_slot; }
    bool isOpen() const { return m_open; }

private:
    friend class ReplayClock;
    struct PendingFrame {
        std::uint8_t type = 0;
        std::vector<std::uint8_t> payload;
    };

    ReplayLink(ReplayClock &clock, int slot, QString description);
    void finishOpen();
    /// A seek: a new stream starts at the clock's position.
    void restart();
    void deliverRecorded(std::span<const SessionFrame> frames);
    void answer(const proto::DecodedFrame &request);
    void queueAck(const proto::DecodedFrame &request, proto::AckCode code, std::string detail);
    void scheduleFlush();
    /// Sends what is owed (restored state, handshake answer, replies) once
    /// the sequence to number it with is known.
    void flushPending(qint64 hostUs);
    void inject(std::uint8_t type, std::span<const std::uint8_t> payload, qint64 hostUs);

    QPointer<ReplayClock> m_clock;
    int m_slot = 0;
    QString m_description;
    proto::FrameDecoder m_hostDecoder;
    std::vector<PendingFrame> m_replies;
    /// Sequence number and device time of the last frame the session saw
    /// since its stream started (unknown until a frame is delivered or the
    /// next recorded one is known).
    std::optional<std::pair<std::uint16_t, std::uint64_t>> m_sequence;
    bool m_open = false;
    bool m_opening = false;
    bool m_restorePending = false;
    bool m_handshakeOpen = false;
    bool m_boardInfoRequested = false;
    bool m_flushScheduled = false;
};

} // namespace reloki
