#pragma once

// Internal to scene3d (includes VTK): never include from outside scene3d/.

#include "NeighbourMarker.h"

#include <Eigen/Core>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

class vtkActor;
class vtkCellArray;
class vtkCellPicker;
class vtkPoints;
class vtkPolyData;
class vtkRenderer;
class vtkSphereSource;
class vtkUnsignedCharArray;

namespace reloki {

/// The frame board's neighbours: a sphere in the neighbour's colour with
/// its id beside it, a trail fading with age (a per-vertex colour ramp
/// towards the background), stale neighbours translucent, the selected one
/// inside a white halo, and, when the marker carries a covariance, its
/// 95 % ellipsoid as a wireframe in the neighbour's colour. Actors are kept per neighbour and updated in place;
/// all trails are one actor, whose arrays are refilled in place.
///
/// A trail keeps only the points a pixel apart at the current camera (a
/// point within a pixel of the previous kept one adds nothing to the line):
/// a trail with times is decimated incrementally, so a refresh looks only at
/// the points newer than its last kept one, and again from its start only
/// when the camera or the view's size changed.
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

    /// What hovering a marker shows: range and bearing, then its rate and
    /// age, or why its board hears nothing.
    static std::string hoverText(const NeighbourMarker &marker);

    NeighbourLayer();
    ~NeighbourLayer();
    NeighbourLayer(const NeighbourLayer &) = delete;
    NeighbourLayer &operator=(const NeighbourLayer &) = delete;

    void addTo(vtkRenderer *renderer);
    /// Whether anything drawn changed (what only hovering shows aside).
    bool setMarkers(const std::vector<NeighbourMarker> &markers);
    void setPixelScale(double scale);
    /// Before a frame: decimates the trails afresh when the camera or the
    /// viewport changed since they were decimated.
    void prepareFrame();
    /// The trail points drawn (every trail's kept points and its end at the
    /// marker), and how many the trail arrays can hold without growing.
    std::size_t trailPointsDrawn() const;
    std::size_t trailPointCapacity() const;

    /// The neighbour under display pixel (x, y) (VTK's origin, bottom left),
    /// found by a software ray cast against the marker spheres.
    std::optional<Key> pick(int x, int y);
    const NeighbourMarker *marker(const Key &key) const;
    const std::vector<NeighbourMarker> &markers() const { return m_markers; }
    /// One label per drawn neighbour, in the order of the markers.
    std::vector<Label> labels() const;

private:
    struct Entry;
    /// What a pixel is at the camera: decimation is redone when it changes.
    struct PixelView {
        double camera[3]{0.0, 0.0, 0.0};
        double viewAngleDeg = 0.0;
        double parallelScale = 0.0;
        bool parallel = false;
        int heightPx = 0;
        bool operator==(const PixelView &other) const;
        /// The length of one pixel at `at` (metres).
        double pixelAt(const Eigen::Vector3d &at) const;
    };
    PixelView currentPixelView() const;
    std::unique_ptr<Entry> makeEntry();
    void updateEntry(Entry &entry, const NeighbourMarker &marker);
    void updateEllipsoid(Entry &entry, const NeighbourMarker &marker, const double (&rgb)[3]);
    void decimateTrail(Entry &entry, const NeighbourMarker &marker, bool afresh);
    void updateTrails();

    vtkRenderer *m_renderer = nullptr;
    vtkNew<vtkSphereSource> m_sphere;
    vtkNew<vtkSphereSource> m_haloSphere;
    vtkNew<vtkSphereSource> m_unitSphere; ///< scaled into each ellipsoid
    vtkNew<vtkCellPicker> m_picker;
    vtkNew<vtkActor> m_trails;
    vtkNew<vtkPolyData> m_trailData;
    vtkNew<vtkPoints> m_trailPoints;
    vtkNew<vtkUnsignedCharArray> m_trailColours;
    vtkNew<vtkCellArray> m_trailLines;
    PixelView m_pixelView;
    std::map<Key, std::unique_ptr<Entry>> m_entries;
    std::vector<NeighbourMarker> m_markers;
    double m_pixelScale = 1.0;
};

} // namespace reloki
