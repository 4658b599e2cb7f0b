#pragma once

// Internal to scene3d (includes VTK): never include from outside scene3d/.

#include "NeighbourMarker.h"

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <map>
#include <optional>
#include <utility>
#include <vector>

class vtkActor;
class vtkCellPicker;
class vtkPolyData;
class vtkRenderer;
class vtkSphereSource;
class vtkTextActor;

namespace reloki {

/// The frame board's neighbours: a sphere in the neighbour's colour with
/// its id beside it, a trail fading with age (a per-vertex colour ramp
/// towards the background), stale neighbours translucent, the selected one
/// inside a white halo, and, when the marker carries a covariance, its
/// 95 % ellipsoid as a wireframe in the neighbour's colour. Actors are kept per neighbour and updated in place,
/// so a 30 Hz refresh allocates only the trail points.
class NeighbourLayer {
public:
    using Key = std::pair<int, std::uint16_t>; ///< slot, neighbour id

    static constexpr double kMarkerRadiusM = 0.13;

    NeighbourLayer();
    ~NeighbourLayer();
    NeighbourLayer(const NeighbourLayer &) = delete;
    NeighbourLayer &operator=(const NeighbourLayer &) = delete;

    void addTo(vtkRenderer *renderer);
    void setMarkers(const std::vector<NeighbourMarker> &markers);
    void setPixelScale(double scale);

    /// The neighbour under display pixel (x, y) (VTK's origin, bottom left),
    /// found by a software ray cast against the marker spheres.
    std::optional<Key> pick(int x, int y);
    const NeighbourMarker *marker(const Key &key) const;
    const std::vector<NeighbourMarker> &markers() const { return m_markers; }

private:
    struct Entry;
    void updateEntry(Entry &entry, const NeighbourMarker &marker);
    void updateEllipsoid(Entry &entry, const NeighbourMarker &marker, const double (&rgb)[3]);

    vtkRenderer *m_renderer = nullptr;
    vtkNew<vtkSphereSource> m_sphere;
    vtkNew<vtkSphereSource> m_haloSphere;
    vtkNew<vtkSphereSource> m_unitSphere; ///< scaled into each ellipsoid
    vtkNew<vtkCellPicker> m_picker;
    std::map<Key, std::unique_ptr<Entry>> m_entries;
    std::vector<NeighbourMarker> m_markers;
    double m_pixelScale = 1.0;
};

} // namespace reloki
