#pragma once

// Internal to scene3d (includes VTK): never include from outside scene3d/.

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <vector>

class vtkActor;
class vtkAxesActor;
class vtkRenderer;
class vtkTextActor;

namespace reloki {

/// The fixed furniture of the board frame at true scale: x/y/z axes
/// (red, green, blue, labelled), the ground grid in the z = 0 plane, range
/// rings with their labels and a caption naming the frame convention.
class BoardFrameLayer {
public:
    /// Rings at 1..8 m: the paper's reception becomes spotty from 8 m.
    static constexpr int kRingCount = 8;
    static constexpr double kRingStepM = 1.0;
    static constexpr double kGridHalfExtentM = 8.0;
    static constexpr double kGridStepM = 1.0;
    /// Longer than the enlarged array (about 0.7 m), so the axes show past it.
    static constexpr double kAxisLengthM = 1.5;

    BoardFrameLayer();
    ~BoardFrameLayer();
    BoardFrameLayer(const BoardFrameLayer &) = delete;
    BoardFrameLayer &operator=(const BoardFrameLayer &) = delete;

    void addTo(vtkRenderer *renderer);
    /// Text sizes and line widths are given for 96 dpi; scale them by the
    /// device pixel ratio.
    void setPixelScale(double scale);
    /// The frame convention's caption, which SceneView lays out.
    vtkTextActor *caption() const { return m_caption.Get(); }

private:
    vtkNew<vtkActor> m_grid;
    vtkNew<vtkActor> m_rings;
    vtkNew<vtkAxesActor> m_axes;
    std::vector<vtkSmartPointer<vtkTextActor>> m_ringLabels;
    vtkNew<vtkTextActor> m_caption;
};

} // namespace reloki
