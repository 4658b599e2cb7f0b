#include "CoverageLayer.h"

#include "Angles.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

namespace reloki {

namespace {

constexpr int kCaptionFontPx = 13;
// Each cell is a grid of flat quads, so a 15 deg patch follows the sphere.
constexpr int kSegments = 4;

} // namespace

CoverageLayer::CoverageLayer()
{
    m_mapper->SetInputData(m_poly);
    m_mapper->SetScalarModeToUseCellData();
    m_mapper->SetColorModeToDirectScalars();
    m_actor->SetMapper(m_mapper);
    // All ambient: a cell keeps the colour the heatmap gives it from every side.
    m_actor->GetProperty()->SetAmbient(1.0);
    m_actor->GetProperty()->SetDiffuse(0.0);
    m_actor->GetProperty()->SetSpecular(0.0);
    // The patches wind outwards: culling their front shows the far inside.
    m_actor->GetProperty()->FrontfaceCullingOn();
    m_actor->PickableOff();
    m_actor->SetVisibility(false);

    m_caption->SetTextScaleModeToNone();
    m_caption->GetTextProperty()->SetColor(0.85, 0.87, 0.90);
    m_caption->GetTextProperty()->SetFontSize(kCaptionFontPx);
    m_caption->SetVisibility(false);
    m_caption->PickableOff();
}

CoverageLayer::~CoverageLayer() = default;

void CoverageLayer::addTo(vtkRenderer *renderer)
{
    renderer->AddActor(m_actor);
    renderer->AddActor2D(m_caption);
}

void CoverageLayer::setCells(const std::vector<CoverageCell> &cells, double radiusM, const std::string &caption)
{
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto polys = vtkSmartPointer<vtkCellArray>::New();
    auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
    colours->SetNumberOfComponents(3);
    colours->SetName("cell colour");
    const double radius = std::isfinite(radiusM) && radiusM > 0.0 ? radiusM : 1.0;
    const auto pointAt = [&](double azDeg, double elDeg) {
        const double az = degToRad(azDeg);
        const double el = degToRad(std::clamp(elDeg, -90.0, 90.0));
        const double xyz[3]{radius * std::cos(el) * std::cos(az), radius * std::cos(el) * std::sin(az),
                            radius * std::sin(el)};
        return points->InsertNextPoint(xyz);
    };
    std::size_t drawn = 0;
    for (const CoverageCell &cell : cells) {
        if (!cell.colour.isValid() || !(cell.widthDeg > 0.0) || !(cell.heightDeg > 0.0))
            continue;
        const double az0 = cell.azimuthDeg - cell.widthDeg / 2.0;
        const double el0 = std::max(-90.0, cell.elevationDeg - cell.heightDeg / 2.0);
        const double el1 = std::min(90.0, cell.elevationDeg + cell.heightDeg / 2.0);
        if (el1 <= el0)
            continue;
        const unsigned char rgb[3]{static_cast<unsigned char>(cell.colour.red()),
                                   static_cast<unsigned char>(cell.colour.green()),
                                   static_cast<unsigned char>(cell.colour.blue())};
        vtkIdType corner[kSegments + 1][kSegments + 1];
        for (int i = 0; i <= kSegments; ++i)
            for (int j = 0; j <= kSegments; ++j)
                corner[i][j] = pointAt(az0 + cell.widthDeg * i / kSegments, el0 + (el1 - el0) * j / kSegments);
        for (int i = 0; i < kSegments; ++i) {
            for (int j = 0; j < kSegments; ++j) {
                const vtkIdType quad[4]{corner[i][j], corner[i + 1][j], corner[i + 1][j + 1], corner[i][j + 1]};
                polys->InsertNextCell(4, quad);
                colours->InsertNextTypedTuple(rgb);
            }
        }
        ++drawn;
    }
    m_poly->Initialize();
    m_poly->SetPoints(points);
    m_poly->SetPolys(polys);
    m_poly->GetCellData()->SetScalars(colours);
    m_poly->Modified();
    m_cellCount = drawn;
    m_shown = drawn > 0;
    m_actor->SetVisibility(m_shown);
    m_caption->SetInput(caption.c_str());
    m_caption->SetVisibility(m_shown && !caption.empty());
}

void CoverageLayer::setPixelScale(double scale)
{
    m_caption->GetTextProperty()->SetFontSize(static_cast<int>(std::lround(kCaptionFontPx * scale)));
}

} // namespace reloki
