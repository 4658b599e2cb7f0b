#pragma once

#include "BoardSession.h"
#include "CalibrationCollector.h"
#include "CalibrationResult.h"
#include "NeighbourSample.h"

#include <QMetaType>
#include <QObject>
#include <QString>
#include <QTimer>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>

namespace reloki {

class BoardEstimator;

/// How far a calibration capture is: a value type for the GUI thread.
struct CalibrationProgress {
    int slot = 0;
    std::size_t kept = 0;
    std::size_t readings = 0;     ///< to keep
    std::size_t warmUpTarget = 0; ///< to discard first
    std::size_t cellsSeen = 0;    ///< sweep cell markers so far
    std::optional<std::uint16_t> neighbour;
    std::array<std::size_t, CalibrationCollector::kOutcomeCount> outcomes{}; ///< by CalibrationCollector::Outcome
    std::size_t count(CalibrationCollector::Outcome outcome) const { return outcomes[std::size_t(outcome)]; }
};

/// What a failed capture tells the user to do, in the terms of whoever
/// started it (the window's controls, the command's options). Each text
/// follows the reason as it stands.
struct CalibrationRemedies {
    /// After "report.raw_iq is off, so the board sends no phases to calibrate from; ".
    QString rawIqOff;
    /// After "the board is sweeping (it sends cell markers), which contradicts the fixed pose".
    QString sweepAgainstFixedPose;
    /// After "RPPs come from neighbours A and B: ".
    QString secondNeighbour;
    /// After "...; the board sent no sweep cell markers: " when a capture
    /// from the sweep timed out without one.
    QString noCellMarkers;
};

/// One calibration capture (pipeline thread): every RPP sample of the
/// board and every sweep cell marker go to a CalibrationCollector; progress
/// is reported a few times a second; once complete the biases, the bearing
/// error before and after and the range offset are computed with the
/// board's settings of that moment. It ends with exactly one finished() or
/// failed(); a second neighbour nobody chose, a sweep against a fixed pose
/// or the timeout (when set) fail it.
///
/// On a board of the pipeline the samples are the pipeline's (addSample)
/// and a board that goes away fails the run. On a board session of its
/// own (the command line's), the run estimates the board's RPPs itself,
/// with the board's parameters as read, and leaves a lost port to the
/// session, which reconnects.
class CalibrationRun : public QObject {
    Q_OBJECT
public:
    static constexpr int kProgressIntervalMs = 200;

    CalibrationRun(int slot, BoardSession &session, const BoardEstimator &estimator,
                   CalibrationCollectorOptions options, QObject *parent = nullptr);
    /// A run on a session of its own, estimating with an estimator of its own.
    CalibrationRun(BoardSession &session, CalibrationCollectorOptions options, CalibrationRemedies remedies,
                   QObject *parent = nullptr);
    ~CalibrationRun() override;

    /// The window's remedies (the board configuration, the capture's choices).
    static CalibrationRemedies defaultRemedies();
    /// Fails the run when it is not complete `seconds` after start().
    void setTimeout(double seconds) { m_timeoutS = seconds; }

    /// Starts collecting with the board's parameters as read (for the
    /// range offset in force and whether the board sends phases at all).
    void start(const ParameterValues &boardValues);
    /// Feed: every sample the pipeline makes (other slots are ignored).
    void addSample(const NeighbourSample &sample);
    /// Ends the run with failed(reason) unless it has ended already.
    void fail(const QString &reason);

    bool isRunning() const { return m_running; }
    CalibrationProgress progress() const;
    /// The estimator whose settings the result is computed with.
    const BoardEstimator &estimator() const { return *m_estimator; }

signals:
    void progressed(const reloki::CalibrationProgress &progress);
    void finished(const reloki::CalibrationResult &result);
    void failed(const QString &reason);

private:
    void onFrame(const BoardFrame &frame);
    void onState(BoardState state);
    void onTimeout();
    void addReading(const NeighbourSample &sample);
    /// Sets up the run's own estimator from the board's info and `values`;
    /// false (the run failed) when it cannot give bearings with them.
    bool setUpOwnEstimator(const ParameterValues &values);

    int m_slot;
    BoardSession &m_session;
    std::unique_ptr<BoardEstimator> m_ownEstimator;
    const BoardEstimator *m_estimator;
    CalibrationCollector m_collector;
    CalibrationRemedies m_remedies;
    ParameterValues m_boardValues;
    QTimer m_progressTimer;
    QTimer m_timeoutTimer;
    std::optional<double> m_timeoutS;
    QString m_lastError;
    bool m_running = false;
    bool m_ended = false;
};

} // namespace reloki

Q_DECLARE_METATYPE(reloki::CalibrationProgress)
Q_DECLARE_METATYPE(reloki::CalibrationResult)
