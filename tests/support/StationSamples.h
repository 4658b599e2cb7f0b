#pragma once

// Realistic station content for widget tests: samples estimated by the
// real BearingEstimator from ideal phases of a direction, board views with
// an RTA board's info, and logs.

#include "Angles.h"
#include "ArrayGeometry.h"
#include "BearingEstimator.h"
#include "Carrier.h"
#include "Direction.h"
#include "MeasurementModel.h"
#include "StationState.h"

#include <cmath>
#include <limits>

namespace reloki::test {

inline ArrayGeometry rtaGeometry()
{
    auto geometry = ArrayGeometry::rta(*Carrier::forChannel(5));
    if (!geometry)
        qFatal("rta: %s", geometry.error().c_str());
    return *geometry;
}

inline proto::BoardInfo rtaBoardInfo(std::uint16_t boardId = 3)
{
    proto::BoardInfo info;
    info.boardId = boardId;
    info.usbSerial = "RLK-" + std::to_string(boardId);
    info.firmwareVersion = {1, 2, 3};
    const auto positions = rtaGeometry().positions();
    for (std::size_t n = 0; n < 4; ++n)
        for (std::size_t axis = 0; axis < 3; ++axis)
            info.antennaPositionsMm[n][axis] =
                static_cast<float>(positions[n](static_cast<Eigen::Index>(axis)) * 1000.0);
    return info;
}

inline BoardView connectedBoard(int slot, std::uint16_t boardId = 3)
{
    BoardView board;
    board.slot = slot;
    board.link = QStringLiteral("simulated board %1").arg(boardId);
    board.state = BoardState::Connected;
    board.info = rtaBoardInfo(boardId);
    return board;
}

/// A sample from a neighbour at (az, el) and `rangeM`, estimated with
/// `thresholdDeg`; the board's own estimate agrees unless told otherwise.
inline NeighbourSample sampleAt(int slot, std::uint16_t neighbourId, qint64 hostTimeUs, double azDeg, double elDeg,
                                double rangeM, double thresholdDeg = 165.0)
{
    const ArrayGeometry geometry = rtaGeometry();
    EstimatorConfig config;
    config.thresholdRad = degToRad(thresholdDeg);
    const BearingEstimator estimator(geometry, config);
    const Eigen::Vector3d u = directionFromAzEl(degToRad(azDeg), degToRad(elDeg));
    NeighbourSample s;
    s.hostTimeUs = hostTimeUs;
    s.deviceTimeUs = static_cast<std::uint64_t>(hostTimeUs);
    s.slot = slot;
    s.boardId = 3;
    s.neighbourId = neighbourId;
    s.twrOk = true;
    s.rangeM = rangeM;
    s.phaseRad = idealPhasesOfArrival(geometry, u, 0.4);
    s.station = estimator.estimate(s.phaseRad);
    s.position = relativePosition(rangeM, s.station);
    s.boardStatus = s.station.hasBearing() ? proto::BoardBearingStatus::Ok : proto::BoardBearingStatus::TooFewRows;
    s.boardMask = s.station.mask;
    s.boardAzimuthRad = s.station.azEl.azimuth;
    s.boardElevationRad = s.station.azEl.elevation;
    return s;
}

/// A sample without raw I/Q: the station cannot recompute (bad_input).
inline NeighbourSample sampleWithoutIq(int slot, std::uint16_t neighbourId, qint64 hostTimeUs, double rangeM)
{
    NeighbourSample s = sampleAt(slot, neighbourId, hostTimeUs, 0.0, 0.0, rangeM);
    s.phaseRad.fill(std::numeric_limits<double>::quiet_NaN());
    s.station = BearingEstimator(rtaGeometry(), EstimatorConfig{}).estimate(s.phaseRad);
    s.position = Eigen::Vector3d::Zero();
    return s;
}

} // namespace reloki::test
