#pragma once

#include "NeighbourMarker.h"
#include "NeighbourSelection.h"
#include "StationState.h"

#include <optional>
#include <vector>

namespace reloki {

/// How the 3D view draws the tracks (View menu, saved in the layout).
struct TrackDisplay {
    /// The filtered track's positions (NeighbourTracks) instead of the
    /// raw estimates, for the marker and its trail.
    bool filtered = false;
    /// The filtered position's 95 % uncertainty ellipsoid.
    bool ellipsoids = false;
};

/// From a snapshot to what the 3D view draws for one board's frame.
struct SceneNeighbours {
    /// A neighbour silent this long starts to fade...
    static constexpr double kStaleAfterS = 2.0;
    /// ...and is not drawn any more once silent this long.
    static constexpr double kVanishAfterS = 10.0;

    /// Markers for the neighbours of `frameSlot`: at the latest position
    /// with a bearing (or the last trail point, marked, when the latest
    /// sample has none; not drawn when there is neither), trails with ages
    /// relative to the snapshot, stale factor, selection; greyed while
    /// `frameSlot`'s board is not live. Filtered: at the
    /// track's position once it has one, the trail along the track.
    static std::vector<NeighbourMarker> markers(const StationSnapshot &snapshot, int frameSlot,
                                                const std::optional<NeighbourKey> &selected, double trailS,
                                                TrackDisplay display = {});
};

} // namespace reloki
