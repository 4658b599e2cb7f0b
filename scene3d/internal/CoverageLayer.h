#pragma once

// Internal to scene3d (includes VTK): never include from outside scene3d/.

#include "CoverageCell.h"

#include <vtkNew.h>

#include <string>
#include <vector>

class vtkActor;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkRenderer;
class vtkTextActor;

namespace reloki {

/// A covariance map on a sphere around the board: each cell a patch of the
/// sphere in its colour, unlit so it reads as on the heatmap; cells without
/// a value are holes. Only the inside of the far half is drawn (front faces
/// culled), so the board and its neighbours stay in view from any side;
/// opaque, since blended patches composite washed out in the GL widget.
/// One actor, rebuilt when the map changes.
class CoverageLayer {
public:
    CoverageLayer();
    ~CoverageLayer();
    CoverageLayer(const CoverageLayer &) = delete;
    CoverageLayer &operator=(const CoverageLayer &) = delete;

    void addTo(vtkRenderer *renderer);
    /// Replaces the cells; an empty list hides the sphere.
    void setCells(const std::vector<CoverageCell> &cells, double radiusM, const std::string &caption);
    bool isShown() const { return m_shown; }
    std::size_t cellCount() const { return m_cellCount; }
    void setPixelScale(double scale);
    /// What the sphere shows, which SceneView lays out.
    vtkTextActor *caption() const { return m_caption.Get(); }

private:
    vtkNew<vtkPolyData> m_poly;
    vtkNew<vtkPolyDataMapper> m_mapper;
    vtkNew<vtkActor> m_actor;
    vtkNew<vtkTextActor> m_caption;
    bool m_shown = false;
    std::size_t m_cellCount = 0;
};

} // namespace reloki
