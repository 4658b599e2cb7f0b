#include "ArrayLayer.h"

#include "ArrayGeometry.h"
#include "NiceNumbers.h"
#include "SceneText.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkMatrix4x4.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTubeFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace reloki {

namespace {

constexpr int kLabelFontPx = 14;
constexpr int kCaptionFontPx = 13;
// Dashes per ambiguous baseline; odd so both ends show a dash.
constexpr int kDashSegments = 9;

constexpr double kAntennaColour[3]{1.00, 0.80, 0.28};
constexpr double kPairColour[3]{0.82, 0.88, 0.96};
constexpr double kAmbiguousColour[3]{1.00, 0.55, 0.12};

vtkSmartPointer<vtkPolyData> segments(const Eigen::Vector3d &from, const Eigen::Vector3d &to, bool dashed)
{
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    const int pieces = dashed ? kDashSegments : 1;
    for (int i = 0; i < pieces; i += dashed ? 2 : 1) {
        const Eigen::Vector3d a = from + (to - from) * (double(i) / pieces);
        const Eigen::Vector3d b = from + (to - from) * (double(i + 1) / pieces);
        const vtkIdType ids[2]{points->InsertNextPoint(a.data()), points->InsertNextPoint(b.data())};
        lines->InsertNextCell(2, ids);
    }
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetLines(lines);
    return poly;
}

std::string kindTitle(ArrayKind kind)
{
    switch (kind) {
    case ArrayKind::Rta:
        return "RTA";
    case ArrayKind::Orthogonal:
        return "orthogonal";
    case ArrayKind::Custom:
        break;
    }
    return "custom";
}

std::string formatted(const char *format, double a, double b = 0.0, double c = 0.0)
{
    char buffer[128];
    std::snprintf(buffer, sizeof buffer, format, a, b, c);
    return buffer;
}

} // namespace

double ArrayLayer::displayScaleFor(const ArrayGeometry &array)
{
    double extent = 0.0;
    for (const Eigen::Vector3d &p : array.positions())
        extent = std::max(extent, p.norm());
    if (!(extent > 0.0))
        return 1.0;
    const double raw = kTargetExtentM / extent;
    if (raw <= 1.0)
        return 1.0;
    return niceNumberAtMost(raw);
}

ArrayLayer::ArrayLayer()
{
    m_caption->SetTextScaleModeToNone();
    m_caption->GetTextProperty()->SetColor(0.85, 0.87, 0.90);
    m_caption->GetTextProperty()->SetFontSize(kCaptionFontPx);
    m_caption->SetVisibility(false);
}

ArrayLayer::~ArrayLayer() = default;

void ArrayLayer::addTo(vtkRenderer *renderer)
{
    m_renderer = renderer;
    for (const auto &prop : m_props)
        renderer->AddViewProp(prop);
    renderer->AddActor2D(m_caption);
}

void ArrayLayer::clear()
{
    if (m_renderer) {
        for (const auto &prop : m_props)
            m_renderer->RemoveViewProp(prop);
    }
    m_props.clear();
    m_labels.clear();
}

void ArrayLayer::setArray(const ArrayGeometry &array)
{
    clear();
    m_scale = displayScaleFor(array);

    const auto &lengths = array.baselineLengths();
    const double shortest = lengths.minCoeff();
    const double longest = lengths.maxCoeff();
    // Sizes follow the drawn array, so a custom array of any size keeps its
    // proportions: spheres a fraction of the shortest drawn baseline.
    const double sphereRadius = 0.09 * shortest * m_scale;
    // Thicker than the axis shafts, so a baseline along an axis (the
    // orthogonal array's) still shows.
    const double tubeRadius = 0.25 * sphereRadius;

    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d &p : array.positions())
        centroid += p / double(kAntennaCount);
    m_centre = {centroid.x() * m_scale, centroid.y() * m_scale, centroid.z() * m_scale};
    m_radius = 0.0;
    for (const Eigen::Vector3d &p : array.positions())
        m_radius = std::max(m_radius, (p - centroid).norm() * m_scale);
    m_radius += 3.5 * sphereRadius; // the labels sit 2.6 radii out

    for (std::size_t i = 0; i < kAntennaCount; ++i) {
        const Eigen::Vector3d p = array.positions()[i] * m_scale;
        auto sphere = vtkSmartPointer<vtkSphereSource>::New();
        sphere->SetCenter(p.x(), p.y(), p.z());
        sphere->SetRadius(sphereRadius);
        sphere->SetThetaResolution(24);
        sphere->SetPhiResolution(16);
        auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
        mapper->SetInputConnection(sphere->GetOutputPort());
        auto actor = vtkSmartPointer<vtkActor>::New();
        actor->SetMapper(mapper);
        actor->GetProperty()->SetColor(kAntennaColour[0], kAntennaColour[1], kAntennaColour[2]);
        actor->GetProperty()->SetSpecular(0.4);
        actor->GetProperty()->SetSpecularPower(30.0);
        m_props.push_back(actor);

        // Labels push outwards from the array's centre; an antenna at the
        // centre (none of the built-in arrays has one) gets its label above.
        Eigen::Vector3d outward = array.positions()[i] - centroid;
        outward = outward.norm() > 1e-12 ? outward.normalized() : Eigen::Vector3d::UnitZ();
        const Eigen::Vector3d at = p + outward * (2.6 * sphereRadius);
        auto label = makeWorldLabel("A" + std::to_string(i + 1), {at.x(), at.y(), at.z()},
                                    {kAntennaColour[0], kAntennaColour[1], kAntennaColour[2]});
        m_labels.push_back(label);
        m_props.push_back(label);
    }

    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const AntennaPair &ab = kAntennaPairs[pair];
        const bool ambiguous = array.isAmbiguous(pair);
        auto tube = vtkSmartPointer<vtkTubeFilter>::New();
        tube->SetInputData(segments(array.positions()[ab.o] * m_scale, array.positions()[ab.n] * m_scale, ambiguous));
        tube->SetRadius(ambiguous ? 0.8 * tubeRadius : tubeRadius);
        tube->SetNumberOfSides(12);
        tube->CappingOn();
        auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
        mapper->SetInputConnection(tube->GetOutputPort());
        auto actor = vtkSmartPointer<vtkActor>::New();
        actor->SetMapper(mapper);
        const double *colour = ambiguous ? kAmbiguousColour : kPairColour;
        actor->GetProperty()->SetColor(colour[0], colour[1], colour[2]);
        m_props.push_back(actor);
    }

    const double lambdaMm = array.carrier().wavelength() * 1e3;
    std::string caption = "Antenna array (" + kindTitle(array.kind()) + ", channel " +
                          std::to_string(array.carrier().channel) + formatted(", lambda %.1f mm", lambdaMm);
    caption += shortest == longest ? formatted(", baselines %.1f mm", shortest * 1e3)
                                   : formatted(", baselines %.1f-%.1f mm", shortest * 1e3, longest * 1e3);
    caption += formatted(") drawn x%g about the origin", m_scale);
    if (std::any_of(array.ambiguousPairs().begin(), array.ambiguousPairs().end(), [](bool b) { return b; }))
        caption += "\nDashed orange: ambiguous pair (longer than lambda/2, never used by the bearing solve)";
    m_caption->SetInput(caption.c_str());
    m_caption->SetVisibility(!m_posed);

    setPixelScale(m_pixelScale);
    if (m_posed)
        applyPose();
    if (!m_shown)
        setShown(false);
    if (m_renderer) {
        for (const auto &prop : m_props)
            m_renderer->AddViewProp(prop);
    }
}

void ArrayLayer::setPose(const Eigen::Isometry3d &pose, bool settled)
{
    m_posed = true;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            m_pose->SetElement(r, c, pose.matrix()(r, c));
    m_pose->Modified();
    m_settled = settled;
    m_caption->SetVisibility(false);
    applyPose();
}

void ArrayLayer::applyPose()
{
    for (const auto &prop : m_props) {
        if (auto *actor = vtkActor::SafeDownCast(prop)) {
            actor->SetUserMatrix(m_pose);
            if (m_settled)
                actor->GetProperty()->SetRepresentationToSurface();
            else
                actor->GetProperty()->SetRepresentationToWireframe();
        }
    }
    for (const auto &label : m_labels)
        label->SetVisibility(false);
}

void ArrayLayer::setShown(bool shown)
{
    m_shown = shown;
    for (const auto &prop : m_props)
        prop->SetVisibility(shown);
    m_caption->SetVisibility(shown && !m_posed && m_caption->GetInput() && *m_caption->GetInput());
}

void ArrayLayer::removeFrom(vtkRenderer *renderer)
{
    for (const auto &prop : m_props)
        renderer->RemoveViewProp(prop);
    renderer->RemoveActor2D(m_caption);
    m_renderer = nullptr;
}

void ArrayLayer::setPixelScale(double scale)
{
    m_pixelScale = scale;
    for (const auto &label : m_labels)
        label->GetTextProperty()->SetFontSize(static_cast<int>(std::lround(kLabelFontPx * scale)));
    m_caption->GetTextProperty()->SetFontSize(static_cast<int>(std::lround(kCaptionFontPx * scale)));
}

} // namespace reloki
