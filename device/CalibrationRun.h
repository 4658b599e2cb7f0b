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

/// One calibration capture on a board of the pipeline (pipeline thread):
/// every RPP sample of the board and every sweep cell marker go to a
/// CalibrationCollector; progress is reported a few times a second; once
/// complete the biases, the bearing error before and after and the range
/// offset are computed with the board's settings of that moment. It ends
/// with exactly one finished() or failed(); a board that goes away, a
/// second neighbour nobody chose, or a sweep against a fixed pose fail it.
class CalibrationRun : public QObject {
    Q_OBJECT
public:
    static constexpr int kProgressIntervalMs = 200;

    CalibrationRun(int slot, BoardSession &session, const BoardEstimator &estimator,
                   CalibrationCollectorOptions options, QObject *parent = nullptr);

    /// Starts collecting with the board's parameters as read (for the
    /// range offset in force and whether the board sends phases at all).
    void start(const ParameterValues &boardValues);
    /// Feed: every sample the pipeline makes (other slots are ignored).
    void addSample(const NeighbourSample &sample);
    /// Ends the run with failed(reason) unless it has ended already.
    void fail(const QString &reason);

    bool isRunning() const { return m_running; }
    CalibrationProgress progress() const;

signals:
    void progressed(const reloki::CalibrationProgress &progress);
    void finished(const reloki::CalibrationResult &result);
    void failed(const QString &reason);

private:
    void onFrame(const BoardFrame &frame);
    void onState(BoardState state);

    int m_slot;
    BoardSession &m_session;
    const BoardEstimator &m_estimator;
    CalibrationCollector m_collector;
    ParameterValues m_boardValues;
    QTimer m_progressTimer;
    QString m_lastError;
    bool m_running = false;
    bool m_ended = false;
};

} // namespace reloki

Q_DECLARE_METATYPE(reloki::CalibrationProgress)
Q_DECLARE_METATYPE(reloki::CalibrationResult)
