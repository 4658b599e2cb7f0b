#pragma once

// Internal to scene3d (includes VTK): never include from outside scene3d/.

#include "NeighbourMarker.h"

#include <Eigen/Core>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

class vtkActor;
class vtkCellPicker;
class vtkPolyData;
class vtkRenderer;
class vtkSphereSource;

namespace reloki {

/// The frame board's neighbours: a sphere in the neighbour's colour with
/// its id beside it, a trail fading with age (a per-vertex colour ramp
/// towards the background), stale neighbours translucent, the selected one
/// inside a white halo, and, when the marker carries a covariance, its
/// 95 % ellipsoid as a wireframe in the neighbour's colour. Actors are kept per neighbour and updated in place,
/// so a 30 Hz refresh allocates only the trail points; all trails are one actor.
///
/// The ids are not VTK text: a vtkTextActor that moves renders its text
/// afresh every frame, and 16 moving labels cost about 10 ms a frame on a
/// software rasteriser. labels() says what to write where, and the view
/// paints it over the frame.
class NeighbourLayer {
public:
    using Key = std::pair<int, std::uint16_t>; ///< slot, neighbour id

    /// A neighbour's id label: left-aligned at `at` (board frame, metres),
    /// vertically centred on it, bold, with a shadow.
    struct Label {
        Eigen::Vector3d at;
        std::string text;
        double rgb[3];
        double opacity;
        double fontPx; ///< in logical pixels
    };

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
    /// One label per drawn neighbour, in the order of the markers.
    std::vector<Label> labels() const;

private:
    struct Entry;
    void updateEntry(Entry &entry, const NeighbourMarker &marker);
    void updateEllipsoid(Entry &entry, const NeighbourMarker &marker, const double (&rgb)[3]);
    void updateTrails();

    vtkRenderer *m_renderer = nullptr;
    vtkNew<vtkSphereSource> m_sphere;
    vtkNew<vtkSphereSource> m_haloSphere;
    vtkNew<vtkSphereSource> m_unitSphere; ///< scaled into each ellipsoid
    vtkNew<vtkCellPicker> m_picker;
    vtkNew<vtkActor> m_trails;
    vtkNew<vtkPolyData> m_trailData;
    std::map<Key, std::unique_ptr<Entry>> m_entries;
    std::vector<NeighbourMarker> m_markers;
    double m_pixelScale = 1.0;
};

} // namespace reloki
