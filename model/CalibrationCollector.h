#pragma once

#include "AntennaPairs.h"
#include "BiasCalibration.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace reloki {

/// Where the calibration source is relative to the board.
struct CalibrationPose {
    std::optional<Eigen::Vector3d> direction; ///< unit vector, board frame
    std::optional<double> distanceM;          ///< true range
};

struct CalibrationCollectorOptions {
    std::size_t readings = 200; ///< readings to keep after the warm-up
    std::size_t warmUp = 10;    ///< first usable readings, discarded
    /// A fixed pose the user gives. Nullopt: the board's sweep cell markers
    /// give the pose of each cell.
    std::optional<CalibrationPose> fixedPose;
    /// Only readings from this neighbour. Nullopt: the first neighbour
    /// heard at a known pose, and readings from another are refused.
    std::optional<std::uint16_t> neighbour;
};

/// Gathers calibration readings from a board's stream: decides for each
/// RPP whether its pose is known (a fixed pose, or the current sweep cell),
/// discards the warm-up, keeps what bias and range-offset calibration
/// need. Plain C++: the command line and an editor's wizard feed it.
class CalibrationCollector {
public:
    enum class Outcome : std::uint8_t {
        Kept,            ///< stored
        WarmUp,          ///< usable, discarded as warm-up
        NoPose,          ///< before the first cell marker of a sweep
        NoMeasurement,   ///< a phase or the range this calibration needs is missing
        OtherNeighbour,  ///< not the neighbour asked for
        SecondNeighbour, ///< another neighbour than the first, none asked for: which one is at the pose?
        Complete,        ///< enough readings already
    };
    static constexpr std::size_t kOutcomeCount = 7;

    explicit CalibrationCollector(CalibrationCollectorOptions options);

    /// A sweep cell starts: the source is at (pan, tilt) = (az, el) and
    /// `trueRangeM`. Returns false, ignoring it, when a fixed pose was
    /// given: a board that sweeps contradicts it.
    bool cellMarker(double panRad, double tiltRad, double trueRangeM);

    /// One RPP from `sourceId`: phases of arrival per antenna (radians, SFD
    /// removed; NaN where missing) and the range when TWR succeeded.
    Outcome reading(std::uint16_t sourceId, const std::array<double, kAntennaCount> &phaseOfArrivalRad,
                    std::optional<double> rangeM);

    bool complete() const { return m_kept >= m_options.readings; }
    /// Whether the pose gives directions (bias calibration) and ranges
    /// (range-offset calibration). In a sweep, both.
    bool calibratesBiases() const;
    bool calibratesRange() const;

    const std::vector<CalibrationReading> &directionReadings() const { return m_directionReadings; }
    const std::vector<RangeReading> &rangeReadings() const { return m_rangeReadings; }

    /// The neighbour the readings come from (once one was heard at a pose).
    std::optional<std::uint16_t> neighbour() const { return m_neighbour; }
    std::size_t kept() const { return m_kept; }
    std::size_t cellsSeen() const { return m_cells; }
    /// Cells that gave at least one kept reading.
    std::size_t cellsUsed() const { return m_cellsUsed; }
    std::size_t count(Outcome outcome) const { return m_counts[static_cast<std::size_t>(outcome)]; }
    const CalibrationCollectorOptions &options() const { return m_options; }

private:
    Outcome classify(std::uint16_t sourceId, const std::array<double, kAntennaCount> &phases,
                     std::optional<double> rangeM);

    CalibrationCollectorOptions m_options;
    std::optional<CalibrationPose> m_pose;
    std::optional<std::uint16_t> m_neighbour;
    std::vector<CalibrationReading> m_directionReadings;
    std::vector<RangeReading> m_rangeReadings;
    std::size_t m_kept = 0;
    std::size_t m_warmedUp = 0;
    std::size_t m_cells = 0;
    std::size_t m_cellsUsed = 0;
    bool m_cellUsed = false;
    std::array<std::size_t, kOutcomeCount> m_counts{};
};

} // namespace reloki
