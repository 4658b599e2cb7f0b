#pragma once

#include <Eigen/Core>
#include <QColor>
#include <QtGlobal>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace reloki {

/// One neighbour as the 3D view draws it, in the frame board's coordinates
/// (metres). A plain value: the window builds these from a snapshot.
struct NeighbourMarker {
    struct TrailPoint {
        Eigen::Vector3d position = Eigen::Vector3d::Zero();
        double ageS = 0.0; ///< seconds before the snapshot
        /// When it was measured (host us); 0 when unknown. Trails with
        /// times are decimated incrementally: only points newer than the
        /// last kept one are looked at.
        qint64 hostTimeUs = 0;
    };

    int slot = 0; ///< the receiving board
    std::uint16_t neighbourId = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    QColor colour;
    std::vector<TrailPoint> trail; ///< oldest first
    double trailSpanS = 10.0;      ///< a trail point this old is fully faded
    double staleFactor = 0.0;      ///< 0 fresh .. 1 about to vanish
    bool selected = false;
    /// False: no "#id" label unless selected, where something else already
    /// names the neighbour (in the swarm frame, a placed board's own label).
    bool labelled = true;
    /// The position's covariance (m^2): draws its 95 % ellipsoid around the marker.
    std::optional<Eigen::Matrix3d> covariance;

    // What hovering shows.
    bool hasBearing = true; ///< false: drawn at its last known position
    double rangeM = 0.0;
    double azimuthDeg = 0.0;
    double elevationDeg = 0.0;
    double rateHz = 0.0;
    double ageS = 0.0; ///< since the last sample
    /// Set when the receiving board is not live: what hovering says instead
    /// of a rate and age, e.g. "board 3 away (reconnecting), last seen 12 s ago".
    std::string away;
};

} // namespace reloki
