#pragma once

#include "BoardEstimator.h"
#include "Messages.h"
#include "NeighbourTracker.h"
#include "ScenarioConfig.h"
#include "TrackComparison.h"

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace reloki::sim {

class SimulatedBoard;

/// The board's low-pass weight the comparison uses by default.
inline constexpr double kDefaultLowpassAlpha = 0.3;

/// What `reloki calibrate --write` leaves on a simulated board: the
/// per-pair biases that cancel its cable offsets, as parameter writes.
std::vector<proto::Message> calibrationWrites(const SimulatedBoard &board);

/// How the paper scenario's receiver is tracked and compared (`reloki track`).
struct TrackingEvaluationSettings {
    ScenarioConfig scenario;
    double durationS = 60.0;
    double rangeSigmaM = kDefaultRangeSigmaM;
    double bearingSigmaRad = kDefaultBearingSigmaRad;
    /// The weight of a new bearing in the board's low-pass filter compared with.
    double lowpassAlpha = kDefaultLowpassAlpha;
    TrackerConfig tracker;
    StationMethod method = StationMethod::BoardSetting;
    std::shared_ptr<const CorrectionTable> correction; ///< nullptr: none
    /// The receiver's per-pair biases cancel its cable offsets, as a
    /// calibration leaves them; false: the factory biases (zero).
    bool calibrated = true;
};

/// The errors of one neighbour's (or all neighbours') positions against the truth.
struct TrackErrorFigures {
    double rawRmsM = 0.0;
    double filteredRmsM = 0.0;
    double lowpassRmsM = 0.0;
    double lagUs = 0.0;    ///< of the filtered track
    double rawLagUs = 0.0; ///< of the raw estimates
    double periodUs = 0.0; ///< between the neighbour's RPPs

    /// The filtered track's and the low-pass filter's RMS over the raw
    /// estimates' (0 without raw error).
    double ratio() const { return rawRmsM > 0.0 ? filteredRmsM / rawRmsM : 0.0; }
    double lowpassRatio() const { return rawRmsM > 0.0 ? lowpassRmsM / rawRmsM : 0.0; }
    /// The filtered track's lag in RPP periods (0 without a period).
    double lagPeriods() const { return periodUs > 0.0 ? lagUs / periodUs : 0.0; }
};

struct NeighbourTrackFigures {
    std::uint16_t id = 0;
    std::uint64_t rpps = 0;
    std::uint64_t withoutBearing = 0;
    std::size_t points = 0;
    TrackErrorFigures figures;
    TrackCounters counters;
};

struct TrackingEvaluationResult {
    std::uint16_t receiver = 0;
    std::size_t neighboursHeard = 0;
    /// Every neighbour with a point, by id.
    std::vector<NeighbourTrackFigures> neighbours;
    /// RMS over every point; the lag and period of the neighbour whose lag is
    /// the most RPP periods.
    TrackErrorFigures overall;
    std::size_t points = 0;
    std::uint64_t gated = 0;
    std::uint64_t restarts = 0;
    /// Filtered RMS at most half the raw estimates', lag within one RPP period.
    bool targetMet = false;
    /// Why the correction table was not applied to the receiver (another
    /// array or channel); nullopt when it was or there is none.
    std::optional<std::string> correctionProblem;
};

/// Runs the scenario's static receiver through the station's live
/// pipeline (its estimator and its neighbour tracks, fed as a port would
/// feed them) as fast as the computer allows, and compares every RPP's raw
/// estimate, filtered track and the board's low-pass filter with the
/// simulator's truth.
class TrackingEvaluation {
public:
    explicit TrackingEvaluation(const TrackingEvaluationSettings &settings);
    ~TrackingEvaluation();
    TrackingEvaluation(const TrackingEvaluation &) = delete;
    TrackingEvaluation &operator=(const TrackingEvaluation &) = delete;

    /// The whole duration, or up to a stop request: then the simulated time
    /// reached (a stopped run compares nothing: the comparison after a long
    /// run takes longer than a stopped command may).
    std::optional<double> run(const std::atomic<bool> &stopRequested);
    /// The comparison of what run() tracked; only the correction problem
    /// when there is one (the figures would not be the table's).
    TrackingEvaluationResult result() const;

private:
    struct Receiver;
    std::unique_ptr<Receiver> m_receiver;
};

} // namespace reloki::sim
