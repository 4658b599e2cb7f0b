#pragma once

// Internal to scene3d (includes VTK): never include from outside scene3d/.

#include <Eigen/Geometry>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <array>
#include <vector>

class vtkMatrix4x4;
class vtkProp;
class vtkRenderer;
class vtkTextActor;

namespace reloki {

class ArrayGeometry;

/// The receiving board's antenna array, enlarged about the board origin so
/// that a few centimetres of array read at the metre scale of the rings:
/// a sphere per antenna (labelled A1..A4), a tube per pair baseline, the
/// ambiguous pairs (longer than lambda / 2) dashed in orange, and a caption
/// stating the enlargement.
class ArrayLayer {
public:
    /// The enlarged array reaches about this far from the origin.
    static constexpr double kTargetExtentM = 0.7;

    /// The enlargement for `array`: kTargetExtentM over the largest antenna
    /// distance from the origin, rounded down to 1, 2 or 5 times a power of
    /// ten so the caption reads as a round number; never below 1, so a large
    /// custom array is drawn at true scale.
    static double displayScaleFor(const ArrayGeometry &array);

    ArrayLayer();
    ~ArrayLayer();
    ArrayLayer(const ArrayLayer &) = delete;
    ArrayLayer &operator=(const ArrayLayer &) = delete;

    void addTo(vtkRenderer *renderer);
    void setArray(const ArrayGeometry &array);
    double displayScale() const { return m_scale; }
    /// The sphere holding the drawn array with its antennas' labels (m).
    const std::array<double, 3> &drawnCentre() const { return m_centre; }
    double drawnRadius() const { return m_radius; }
    /// Text sizes are given for 96 dpi; scale them by the device pixel ratio.
    void setPixelScale(double scale);
    /// The array's caption (kind, baselines, enlargement), which SceneView lays out.
    vtkTextActor *caption() const { return m_caption.Get(); }

    /// Draws the array at `pose` (its board's frame into the view's) rather
    /// than at the origin, as the swarm frame draws every board's; and
    /// without the caption and antenna labels, which several arrays would
    /// crowd. `settled` false for a pose not wholly fixed: drawn as
    /// wireframe (opaque: translucency costs a software rasteriser dearly).
    void setPose(const Eigen::Isometry3d &pose, bool settled);
    /// Hides or shows the array and its caption.
    void setShown(bool shown);
    /// Removes every prop from the renderer (the board left the swarm).
    void removeFrom(vtkRenderer *renderer);

private:
    void clear();
    void applyPose();

    vtkRenderer *m_renderer = nullptr;
    std::vector<vtkSmartPointer<vtkProp>> m_props;
    std::vector<vtkSmartPointer<vtkTextActor>> m_labels;
    vtkNew<vtkTextActor> m_caption;
    double m_scale = 1.0;
    std::array<double, 3> m_centre{0.0, 0.0, 0.0};
    double m_radius = 0.0;
    double m_pixelScale = 1.0;
    bool m_posed = false;
    vtkNew<vtkMatrix4x4> m_pose;
    bool m_settled = true;
    bool m_shown = true;
};

} // namespace reloki
