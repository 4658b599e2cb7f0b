#pragma once

// Internal to scene3d (includes VTK): never include from outside scene3d/.

#include "ArrayLayer.h"
#include "NeighbourLayer.h"
#include "SwarmBoardMarker.h"

#include <vtkNew.h>

#include <map>
#include <memory>
#include <vector>

class vtkActor;
class vtkPolyData;
class vtkRenderer;
class vtkSphereSource;

namespace reloki {

/// The swarm frame's boards: each board's array (an ArrayLayer) at its
/// estimated pose with a small sphere at its origin in the board's colour,
/// its position's uncertainty as a wireframe sphere of one standard
/// deviation, and its trail; one actor for all trails. Entries are kept per
/// board and moved in place, so a refresh rebuilds an array only when the
/// board reports another.
class SwarmLayer {
public:
    SwarmLayer();
    ~SwarmLayer();
    SwarmLayer(const SwarmLayer &) = delete;
    SwarmLayer &operator=(const SwarmLayer &) = delete;

    void addTo(vtkRenderer *renderer);
    /// False when they draw as the ones drawn now (nothing to render again).
    bool setBoards(const std::vector<SwarmBoardMarker> &boards);
    void setPixelScale(double scale);
    const std::vector<SwarmBoardMarker> &boards() const { return m_boards; }
    /// One label per board, beside it: its id (and why its pose is not whole).
    std::vector<NeighbourLayer::Label> labels() const;

private:
    struct Entry;
    void updateEntry(Entry &entry, const SwarmBoardMarker &board);
    void updateTrails();

    vtkRenderer *m_renderer = nullptr;
    vtkNew<vtkSphereSource> m_originSphere;
    vtkNew<vtkSphereSource> m_unitSphere; ///< scaled to each board's uncertainty
    vtkNew<vtkActor> m_trails;
    vtkNew<vtkPolyData> m_trailData;
    std::map<std::uint16_t, std::unique_ptr<Entry>> m_entries;
    std::vector<SwarmBoardMarker> m_boards;
    double m_pixelScale = 1.0;
};

} // namespace reloki
