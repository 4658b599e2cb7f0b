#pragma once

// Internal to scene3d (includes VTK): never include from outside scene3d/.

#include <vtkSmartPointer.h>

#include <array>
#include <string>

class vtkTextActor;

namespace reloki {

/// A text label anchored at a point of the board frame (metres), drawn as
/// an overlay in screen space, centred on the point. vtkBillboardTextActor3D
/// would be depth-tested, but VTK 9.1 draws it speckled on Mesa.
vtkSmartPointer<vtkTextActor> makeWorldLabel(const std::string &text, const std::array<double, 3> &at,
                                             const std::array<double, 3> &rgb);

} // namespace reloki
