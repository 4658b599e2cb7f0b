#include "SceneNeighbours.h"

#include "Angles.h"
#include "AwayText.h"
#include "Direction.h"
#include "StationColours.h"

#include <algorithm>
#include <cmath>

namespace reloki {

namespace {

bool finite(const Eigen::Vector3d &v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

} // namespace

std::vector<NeighbourMarker> SceneNeighbours::markers(const StationSnapshot &snapshot, int frameSlot,
                                                      const std::optional<NeighbourKey> &selected, double trailS,
                                                      TrackDisplay display)
{
    std::vector<NeighbourMarker> markers;
    const qint64 now = snapshot.takenHostUs;
    const BoardView *away = boardAway(snapshot, frameSlot);
    for (const NeighbourView &view : snapshot.neighbours) {
        if (view.slot != frameSlot)
            continue;
        const double ageS = std::max(0.0, double(now - view.lastSeenHostUs) / 1e6);
        if (ageS >= kVanishAfterS)
            continue;
        NeighbourMarker marker;
        marker.slot = view.slot;
        marker.neighbourId = view.neighbourId;
        // What a board that is not live reported is its last known, greyed.
        marker.colour = away ? kStaleColour : StationColours::neighbour(NeighbourKey{view.slot, view.neighbourId});
        if (away)
            marker.away =
                QStringLiteral("%1, %2").arg(awayText(*away), lastSeenText(view.lastSeenHostUs, now)).toStdString();
        marker.trailSpanS = trailS;
        marker.staleFactor = std::clamp((ageS - kStaleAfterS) / (kVanishAfterS - kStaleAfterS), 0.0, 1.0);
        marker.selected = selected && selected->slot == view.slot && selected->neighbourId == view.neighbourId;
        marker.ageS = ageS;
        marker.rateHz = view.rateHz;
        marker.rangeM = view.latest.rangeM;

        // Bad samples (NaN, no bearing) never reach the scene as positions.
        const std::optional<TrackState> &track = view.latest.track;
        const bool onTrack = display.filtered && track && finite(track->position);
        const auto trailPosition = [onTrack](const NeighbourView::TrailPoint &p) {
            return onTrack ? p.filtered : p.position;
        };
        if (onTrack) {
            // The track goes on through a sample without a bearing (predicted).
            marker.position = track->position;
            marker.hasBearing = view.latest.hasBearing();
            if (track->position.norm() > 0.0) {
                const AzEl azEl = azElFromDirection(track->position.normalized());
                marker.azimuthDeg = radToDeg(azEl.azimuth);
                marker.elevationDeg = radToDeg(azEl.elevation);
            }
            marker.rangeM = track->position.norm();
            if (display.ellipsoids && track->positionCovariance.allFinite())
                marker.covariance = track->positionCovariance;
        } else if (view.latest.hasBearing() && finite(view.latest.position)) {
            marker.position = view.latest.position;
            marker.azimuthDeg = radToDeg(view.latest.station.azEl.azimuth);
            marker.elevationDeg = radToDeg(view.latest.station.azEl.elevation);
        } else {
            const auto last = std::find_if(view.trail.rbegin(), view.trail.rend(),
                                           [](const NeighbourView::TrailPoint &p) { return finite(p.position); });
            if (last == view.trail.rend())
                continue;
            marker.position = last->position;
            marker.hasBearing = false;
        }
        marker.trail.reserve(view.trail.size());
        for (const NeighbourView::TrailPoint &point : view.trail) {
            const Eigen::Vector3d &position = trailPosition(point);
            if (!finite(position))
                continue;
            marker.trail.push_back({position, std::max(0.0, double(now - point.hostTimeUs) / 1e6), point.hostTimeUs});
        }
        markers.push_back(std::move(marker));
    }
    return markers;
}

} // namespace reloki
