#include "SceneText.h"

#include <vtkCoordinate.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

namespace reloki {

vtkSmartPointer<vtkTextActor> makeWorldLabel(const std::string &text, const std::array<double, 3> &at,
                                             const std::array<double, 3> &rgb)
{
    auto label = vtkSmartPointer<vtkTextActor>::New();
    label->SetInput(text.c_str());
    label->SetTextScaleModeToNone();
    label->GetPositionCoordinate()->SetCoordinateSystemToWorld();
    label->GetPositionCoordinate()->SetValue(at[0], at[1], at[2]);
    vtkTextProperty *property = label->GetTextProperty();
    property->SetColor(rgb[0], rgb[1], rgb[2]);
    property->SetJustificationToCentered();
    property->SetVerticalJustificationToCentered();
    property->BoldOn();
    property->ShadowOn();
    label->PickableOff();
    return label;
}

} // namespace reloki
