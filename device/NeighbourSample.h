#pragma once

#include "BearingEstimator.h"
#include "Messages.h"
#include "NeighbourTracker.h"

#include <Eigen/Core>
#include <QtGlobal>

#include <array>
#include <cstdint>
#include <optional>

namespace reloki {

/// One RPP from a neighbour as the station sees it: what the board
/// measured and reported, and the station's own recomputation from the raw
/// phases. A value type: it crosses threads by copy.
struct NeighbourSample {
    qint64 hostTimeUs = 0;
    std::uint64_t deviceTimeUs = 0;
    int slot = 0;              ///< which connected board (station-side index)
    std::uint16_t boardId = 0; ///< the receiving board, when known
    std::uint16_t neighbourId = 0;
    std::uint16_t rppSeq = 0;
    bool twrOk = false;
    double rangeM = 0.0;
    std::array<double, 4> phaseRad{}; ///< atan2(Q, I) - SFD angle, per antenna
    std::array<float, 4> rxPowerDbm{};
    std::array<float, 4> firstPathPowerDbm{};
    BearingEstimate station;                            ///< the station's recomputation
    Eigen::Vector3d position = Eigen::Vector3d::Zero(); ///< range * u; zero without a bearing
    proto::BoardBearingStatus boardStatus = proto::BoardBearingStatus::NoMeasurement;
    std::uint8_t boardMask = 0;
    double boardAzimuthRad = 0.0;
    double boardElevationRad = 0.0;
    bool newSegment = false; ///< the first sample after the board rebooted
    /// The neighbour's filtered track after this sample (NeighbourTracks,
    /// in the pipeline thread): empty before its first position.
    std::optional<TrackState> track;
    TrackOutcome trackOutcome = TrackOutcome::Rejected;
    /// The what-if preview: the same phases estimated with the
    /// configuration editor's unwritten edits (BoardEstimator::setWhatIf),
    /// and which version of the edits that was; empty when none is asked.
    std::optional<BearingEstimate> whatIf;
    std::uint64_t whatIfGeneration = 0;

    bool hasBearing() const { return twrOk && station.hasBearing(); }
    /// The reading's first-path gap (firstPathGapDb in CorrectionTable.h)
    /// from its powers; nullopt when no antenna reported both.
    std::optional<double> firstPathGapDb() const;
    /// The board's mask or bearing status differs from the station's.
    bool boardDisagrees() const;
};

} // namespace reloki
