#pragma once

#include "BoardEstimator.h"
#include "BoardPresence.h"
#include "NeighbourTracks.h"
#include "BoardSession.h"
#include "Link.h"
#include "StationState.h"
#include "SwarmFeed.h"

#include <QObject>
#include <QPointer>

#include <memory>
#include <optional>
#include <vector>

namespace reloki {

class Recorder;

/// From board frames to station data: one BoardSession and one
/// BoardEstimator per connected board; every RPP is recomputed from its raw
/// phases and stored, with the board's own estimate beside it, in the
/// StationState the views read. Lives in the pipeline thread.
class Pipeline : public QObject {
    Q_OBJECT
public:
    explicit Pipeline(StationState &state, QObject *parent = nullptr);
    ~Pipeline() override;

    /// Takes a link, opens it and returns the board's slot.
    int addBoard(std::unique_ptr<Link> link, BoardSessionOptions options = {});
    void closeAll();
    /// The board in `slot` reconnects on `port` from now on (false: its
    /// link has no port).
    bool moveBoard(int slot, const QString &port);

    /// The recording tap: while set, every board (now and added later) and
    /// every frame with its sample go to `recorder` by copy, and each board
    /// is asked for its parameter list so the file holds a snapshot. The
    /// recorder must live in this thread; nullptr ends the tap.
    void setRecorder(Recorder *recorder);

    int boardCount() const { return static_cast<int>(m_boards.size()); }
    BoardSession &session(int slot) { return *m_boards.at(static_cast<std::size_t>(slot))->session; }
    const BoardEstimator &estimator(int slot) const { return m_boards.at(static_cast<std::size_t>(slot))->estimator; }
    /// Re-estimation: values that win over the board's own parameters in the
    /// station's recomputation for `slot` (BoardEstimator::setParameterOverrides;
    /// on false, estimator(slot).lastError() says why).
    bool setParameterOverrides(int slot, const ParameterValues &overrides)
    {
        return m_boards.at(static_cast<std::size_t>(slot))->estimator.setParameterOverrides(overrides);
    }
    /// Re-estimation with a direction-dependent correction for `slot`
    /// (BoardEstimator::setCorrection); nullptr ends it.
    void setCorrection(int slot, std::shared_ptr<const CorrectionTable> table)
    {
        m_boards.at(static_cast<std::size_t>(slot))->estimator.setCorrection(std::move(table));
    }

    /// How every board's RPPs are estimated from now on, boards added later
    /// included (the window's Estimator selector), and the correction
    /// around them for every board (nullptr: none).
    void setStationMethod(StationMethod method)
    {
        m_method = method;
        for (auto &board : m_boards)
            board->estimator.setMethod(method);
    }
    /// The correction tables opened (the window's Estimation menu). Each
    /// board, boards added later included, is corrected with the newest
    /// table that names it (by USB serial), else the newest that names no
    /// board; a table replaces an earlier one naming the same board (or,
    /// naming none, an earlier one naming none). Each board says in the log
    /// whether a table applies to it, and if not, why.
    void addCorrection(std::shared_ptr<const CorrectionTable> table);
    /// Every board estimates uncorrected from now on.
    void clearCorrections();

    /// How every board's neighbours are tracked from now on, boards added
    /// later included (NeighbourTracks: the filter and the noise it assumes);
    /// the tracks so far start afresh.
    void setTracking(const TrackerConfig &config, double rangeSigmaM, double bearingSigmaRad);
    /// The filtered tracks of `slot`'s neighbours.
    const NeighbourTracks &tracks(int slot) const { return m_boards.at(static_cast<std::size_t>(slot))->tracks; }

    /// The swarm frame (nullopt: off, the default): every board's samples
    /// from now on, in the order they come, go into one SwarmFeed, and each
    /// update's poses into the StationState, to the recording tap and out
    /// of swarmUpdated(). Another reference board or upright setting starts
    /// a new feed; the same ones keep the feed there is.
    void setSwarm(const std::optional<SwarmFeedSettings> &settings);
    /// The swarm frame's feed, or nullptr while it is off.
    const SwarmFeed *swarm() const { return m_swarm ? &*m_swarm : nullptr; }
    /// The swarm starts afresh in the same frame, what it showed dropped: a
    /// replay opened or went back in time.
    void restartSwarm();
    /// At the end of the estimates (a replay's end): the update of those
    /// after the last one, handed on as every update is.
    void finishSwarm();

    /// The configuration editor's what-if preview for `slot`'s samples
    /// (BoardEstimator::setWhatIf); every other board's preview ends.
    void setWhatIf(int slot, const std::optional<EstimationSettings> &settings, std::uint64_t generation)
    {
        for (std::size_t n = 0; n < m_boards.size(); ++n)
            m_boards[n]->estimator.setWhatIf(int(n) == slot ? settings : std::nullopt, generation);
    }

signals:
    /// Emitted for every new sample (the recorder and tests listen; views
    /// poll the state instead).
    void sampleAdded(const reloki::NeighbourSample &sample);
    /// Emitted for every swarm update: one pose per board known.
    void swarmUpdated(const std::vector<reloki::SwarmPose> &poses);
    /// A board was given `slot` (addBoard), after the pipeline's own
    /// connections to its session, so a watcher of its frames sees each
    /// frame after the pipeline has estimated it.
    void boardAdded(int slot);

private:
    struct Board {
        std::unique_ptr<BoardSession> session;
        BoardEstimator estimator;
        NeighbourTracks tracks;
        BoardView view;
        qint64 lastPublishedUs = 0;
        /// The port is open (handshaking, connected or stale).
        bool linkOpen = false;
        /// An open port went away and has not opened again: a gap.
        bool linkLost = false;
        /// When the lost port opened again, until the recording is told
        /// (markLinkBack at the first frame after it, see followLink).
        std::optional<qint64> linkBackUs;
        /// Says when the board goes away and comes back.
        BoardPresence presence;
    };
    void onFrame(int slot, const BoardFrame &frame);
    /// A board that answers on a new connection but has a slot of its own,
    /// not live (same board id and USB serial: it came back under another
    /// port name), goes back to that slot, and the new connection closes.
    void takeBackIntoItsSlot(int slot);
    void publishBoard(int slot);
    /// Marks the recording where an open port goes away and where it opens again.
    void followLink(int slot, BoardState state);
    /// Tells the recording of a pending link_back, at `hostUs` at the latest.
    void markLinkBack(int slot, qint64 hostUs);
    /// Logs, in plain words, a board going away or coming back.
    void sayPresence(int slot, BoardState state);
    void log(int slot, proto::Severity severity, const QString &text);
    void recordBoard(int slot);
    void logCorrection(int slot);
    void publishSwarm(const std::vector<SwarmPose> &poses);
    /// The table for a board of this USB serial (empty: unknown yet); when
    /// every table names another board, the newest, whose mismatch the
    /// board's estimator then reports.
    std::shared_ptr<const CorrectionTable> correctionFor(const std::string &usbSerial) const;

    StationState &m_state;
    std::vector<std::unique_ptr<Board>> m_boards;
    QPointer<Recorder> m_recorder;
    StationMethod m_method = StationMethod::BoardSetting;
    NeighbourTracks m_tracking;                                        ///< empty: what each board's tracks start as
    std::vector<std::shared_ptr<const CorrectionTable>> m_corrections; ///< opened, oldest first
    std::optional<SwarmFeed> m_swarm;
};

} // namespace reloki

Q_DECLARE_METATYPE(reloki::NeighbourSample)
Q_DECLARE_METATYPE(std::vector<reloki::SwarmPose>)
