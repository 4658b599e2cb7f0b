#pragma once

#include "ScenarioConfig.h"
#include "SwarmFeed.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace reloki::sim {

/// How a simulated swarm is run and compared (`reloki swarm --simulate`).
struct SwarmEvaluationSettings {
    ScenarioConfig scenario;
    double durationS = 60.0;
    /// The reference board; nullopt: the scenario's static receiver.
    std::optional<std::uint16_t> referenceBoardId;
    bool upright = false;
    /// Every board's per-pair biases cancel its cable offsets, as a
    /// calibration leaves them.
    bool calibrated = true;
};

/// A board's true pose in the reference board's frame.
struct SwarmTruth {
    Eigen::Vector3d positionM = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/// One board's pose of one update and the truth at its time.
struct SwarmRow {
    SwarmPose pose;
    SwarmTruth truth;
};

/// The swarm's poses against the truth (docs/swarm.md).
struct SwarmFigures {
    std::size_t boards = 0;
    std::uint16_t referenceBoardId = 0;
    std::size_t updates = 0;
    /// The position error of the boards placed (status ok or
    /// underdetermined, the reference left out), RMS.
    double positionRmsM = 0.0;
    /// The same boards at the same updates placed from the reference board's
    /// own latest estimate of each alone (range times bearing), RMS.
    double singleBoardPositionRmsM = 0.0;
    std::size_t comparedPoses = 0;
    /// positionRmsM / singleBoardPositionRmsM (0 without a single-board figure).
    double ratio() const { return singleBoardPositionRmsM > 0.0 ? positionRmsM / singleBoardPositionRmsM : 0.0; }
    /// The angle of the rotation between estimated and true orientation,
    /// degrees, of the boards with status ok (0 when none).
    double orientationErrorMedianDeg = 0.0;
    double orientationErrorP90Deg = 0.0;
};

/// Runs every board of the scenario through the station's live pipeline
/// (each on a port of its own) as fast as the computer allows, with the
/// pipeline's swarm frame on (Pipeline::setSwarm), and compares its poses
/// with the simulator's.
class SwarmEvaluation {
public:
    explicit SwarmEvaluation(const SwarmEvaluationSettings &settings);
    ~SwarmEvaluation();
    SwarmEvaluation(const SwarmEvaluation &) = delete;
    SwarmEvaluation &operator=(const SwarmEvaluation &) = delete;

    /// The scenario's boards, the static receiver first.
    const std::vector<std::uint16_t> &boards() const;
    std::uint16_t referenceBoardId() const;

    /// The whole duration, or up to a stop request: then the simulated
    /// time reached. Each update's rows go to `onRows` as they come.
    std::optional<double> run(const std::atomic<bool> &stopRequested,
                              const std::function<void(const std::vector<SwarmRow> &)> &onRows);
    SwarmFigures figures() const;

private:
    struct Run;
    std::unique_ptr<Run> m_run;
};

} // namespace reloki::sim
