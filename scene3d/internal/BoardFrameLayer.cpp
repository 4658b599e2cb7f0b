#include "BoardFrameLayer.h"

#include "Angles.h"
#include "SceneText.h"

#include <vtkActor.h>
#include <vtkAxesActor.h>
#include <vtkCaptionActor2D.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <cmath>
#include <numbers>
#include <string>

namespace reloki {

namespace {

constexpr int kRingSegments = 192;
// Rings sit a hair above the grid so the two never z-fight where they cross.
constexpr double kRingLiftM = 0.003;
// Ring labels on the front-right diagonal: in view from the default camera
// and clear of the axes.
constexpr double kRingLabelAzimuthRad = degToRad(-35.0);

constexpr int kRingLabelFontPx = 13;
constexpr int kAxisLabelFontPx = 17;
constexpr int kCaptionFontPx = 13;
constexpr double kGridLineWidthPx = 1.0;
constexpr double kRingLineWidthPx = 2.0;

vtkSmartPointer<vtkPolyData> gridLines()
{
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    const int steps =
        static_cast<int>(std::lround(2.0 * BoardFrameLayer::kGridHalfExtentM / BoardFrameLayer::kGridStepM));
    const double h = BoardFrameLayer::kGridHalfExtentM;
    for (int i = 0; i <= steps; ++i) {
        const double c = -h + i * BoardFrameLayer::kGridStepM;
        const vtkIdType a = points->InsertNextPoint(c, -h, 0.0);
        const vtkIdType b = points->InsertNextPoint(c, h, 0.0);
        const vtkIdType e = points->InsertNextPoint(-h, c, 0.0);
        const vtkIdType f = points->InsertNextPoint(h, c, 0.0);
        const vtkIdType first[2]{a, b};
        const vtkIdType second[2]{e, f};
        lines->InsertNextCell(2, first);
        lines->InsertNextCell(2, second);
    }
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetLines(lines);
    return poly;
}

vtkSmartPointer<vtkPolyData> ringLines()
{
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    for (int ring = 1; ring <= BoardFrameLayer::kRingCount; ++ring) {
        const double r = ring * BoardFrameLayer::kRingStepM;
        lines->InsertNextCell(kRingSegments + 1);
        vtkIdType first = -1;
        for (int s = 0; s < kRingSegments; ++s) {
            const double phi = 2.0 * std::numbers::pi * s / kRingSegments;
            const vtkIdType id = points->InsertNextPoint(r * std::cos(phi), r * std::sin(phi), kRingLiftM);
            if (s == 0)
                first = id;
            lines->InsertCellPoint(id);
        }
        lines->InsertCellPoint(first);
    }
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetLines(lines);
    return poly;
}

void setAxisColour(vtkAxesActor *axes, int axis, double r, double g, double b)
{
    vtkProperty *shaft = axis == 0   ? axes->GetXAxisShaftProperty()
                         : axis == 1 ? axes->GetYAxisShaftProperty()
                                     : axes->GetZAxisShaftProperty();
    vtkProperty *tip = axis == 0   ? axes->GetXAxisTipProperty()
                       : axis == 1 ? axes->GetYAxisTipProperty()
                                   : axes->GetZAxisTipProperty();
    vtkCaptionActor2D *caption = axis == 0   ? axes->GetXAxisCaptionActor2D()
                                 : axis == 1 ? axes->GetYAxisCaptionActor2D()
                                             : axes->GetZAxisCaptionActor2D();
    shaft->SetColor(r, g, b);
    tip->SetColor(r, g, b);
    vtkTextProperty *text = caption->GetCaptionTextProperty();
    text->SetColor(r, g, b);
    text->BoldOn();
    text->ItalicOff();
    text->ShadowOn();
    // Without this the caption text scales with the caption box and ends up
    // tiny or huge depending on the window size.
    caption->GetTextActor()->SetTextScaleModeToNone();
}

} // namespace

BoardFrameLayer::BoardFrameLayer()
{
    auto gridMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    gridMapper->SetInputData(gridLines());
    m_grid->SetMapper(gridMapper);
    m_grid->GetProperty()->SetColor(0.36, 0.39, 0.43);
    m_grid->GetProperty()->SetLighting(false);
    m_grid->PickableOff();

    auto ringMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    ringMapper->SetInputData(ringLines());
    m_rings->SetMapper(ringMapper);
    m_rings->GetProperty()->SetColor(0.45, 0.68, 0.80);
    m_rings->GetProperty()->SetLighting(false);
    m_rings->PickableOff();

    for (int ring = 1; ring <= kRingCount; ++ring) {
        const double r = ring * kRingStepM;
        // Just outside the ring, so the label never sits on the line.
        const double at = r + 0.12;
        m_ringLabels.push_back(
            makeWorldLabel(std::to_string(ring) + " m",
                           {at * std::cos(kRingLabelAzimuthRad), at * std::sin(kRingLabelAzimuthRad), kRingLiftM},
                           {0.62, 0.80, 0.90}));
    }

    m_axes->SetTotalLength(kAxisLengthM, kAxisLengthM, kAxisLengthM);
    m_axes->SetShaftTypeToCylinder();
    m_axes->SetCylinderRadius(0.006);
    m_axes->SetConeRadius(0.35);
    // Shaft and tip must add up to 1, or a gap opens below the cone.
    m_axes->SetNormalizedShaftLength(0.9, 0.9, 0.9);
    m_axes->SetNormalizedTipLength(0.1, 0.1, 0.1);
    m_axes->SetNormalizedLabelPosition(1.08, 1.08, 1.08);
    m_axes->SetXAxisLabelText("x");
    m_axes->SetYAxisLabelText("y");
    m_axes->SetZAxisLabelText("z");
    setAxisColour(m_axes, 0, 0.90, 0.22, 0.20);
    setAxisColour(m_axes, 1, 0.30, 0.82, 0.30);
    setAxisColour(m_axes, 2, 0.30, 0.50, 1.00);
    m_axes->PickableOff();

    m_caption->SetInput("Board frame: x forward (red), y left (green), z up (blue); "
                        "grid 1 m, rings 1-8 m");
    m_caption->SetTextScaleModeToNone();
    m_caption->GetTextProperty()->SetColor(0.85, 0.87, 0.90);

    setPixelScale(1.0);
}

BoardFrameLayer::~BoardFrameLayer() = default;

void BoardFrameLayer::addTo(vtkRenderer *renderer)
{
    renderer->AddActor(m_grid);
    renderer->AddActor(m_rings);
    renderer->AddActor(m_axes);
    for (const auto &label : m_ringLabels)
        renderer->AddActor2D(label);
    renderer->AddActor2D(m_caption);
}

void BoardFrameLayer::setPixelScale(double scale)
{
    const auto px = [scale](int size) { return static_cast<int>(std::lround(size * scale)); };
    for (const auto &label : m_ringLabels)
        label->GetTextProperty()->SetFontSize(px(kRingLabelFontPx));
    for (vtkCaptionActor2D *caption :
         {m_axes->GetXAxisCaptionActor2D(), m_axes->GetYAxisCaptionActor2D(), m_axes->GetZAxisCaptionActor2D()})
        caption->GetCaptionTextProperty()->SetFontSize(px(kAxisLabelFontPx));
    m_caption->GetTextProperty()->SetFontSize(px(kCaptionFontPx));
    m_grid->GetProperty()->SetLineWidth(float(kGridLineWidthPx * scale));
    m_rings->GetProperty()->SetLineWidth(float(kRingLineWidthPx * scale));
}

} // namespace reloki
