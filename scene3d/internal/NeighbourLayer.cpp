#include "NeighbourLayer.h"

#include "NeighbourTracker.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellPicker.h>
#include <vtkMatrix4x4.h>
#include <vtkOpenGLPolyDataMapper.h>
#include <vtkOpenGLVertexBufferObject.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkUnsignedCharArray.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <string>

namespace reloki {

namespace {

constexpr int kLabelFontPx = 15;
constexpr double kTrailWidthPx = 2.5;
constexpr double kHaloRadiusM = 0.24;
constexpr double kEllipsoidProbability = 0.95;
// Roughly the middle of the background gradient: old trail points ramp
// towards it. A colour ramp, not per-vertex alpha: VTK 9.1 with Mesa drew
// RGBA line scalars with their components shifted (pink and blue trails).
constexpr double kFadeTarget[3]{0.20, 0.21, 0.235};
// A stale marker keeps this much of its opacity just before it vanishes.
constexpr double kStaleMinOpacity = 0.18;

/// Stale markers fade towards kStaleMinOpacity, and their trails and ids with them.
double opacityOf(const NeighbourMarker &marker)
{
    return 1.0 - (1.0 - kStaleMinOpacity) * std::clamp(marker.staleFactor, 0.0, 1.0);
}

unsigned char toByte(double v) { return static_cast<unsigned char>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

} // namespace

struct NeighbourLayer::Entry {
    vtkNew<vtkActor> sphere;
    vtkNew<vtkActor> halo;
    vtkNew<vtkActor> ellipsoid;
    vtkNew<vtkMatrix4x4> ellipsoidMatrix;
};

NeighbourLayer::NeighbourLayer()
{
    m_sphere->SetRadius(kMarkerRadiusM);
    m_sphere->SetThetaResolution(24);
    m_sphere->SetPhiResolution(16);
    m_haloSphere->SetRadius(kHaloRadiusM);
    m_haloSphere->SetThetaResolution(18);
    m_haloSphere->SetPhiResolution(12);
    m_unitSphere->SetRadius(1.0);
    m_unitSphere->SetThetaResolution(20);
    m_unitSphere->SetPhiResolution(12);
    m_picker->PickFromListOn();
    m_picker->SetTolerance(0.004);

    // Every trail in one actor: one buffer upload and one draw a frame
    // whatever the number of neighbours.
    vtkNew<vtkOpenGLPolyDataMapper> trailMapper;
    // Metres near the origin need no shift and scale in float, and deciding
    // on one scans every trail point at every refresh.
    trailMapper->SetVBOShiftScaleMethod(vtkOpenGLVertexBufferObject::DISABLE_SHIFT_SCALE);
    trailMapper->SetInputData(m_trailData);
    trailMapper->SetScalarModeToUsePointData();
    trailMapper->SetColorModeToDirectScalars();
    trailMapper->ScalarVisibilityOn();
    m_trails->SetMapper(trailMapper);
    m_trails->GetProperty()->SetLighting(false);
    m_trails->GetProperty()->SetLineWidth(float(kTrailWidthPx * m_pixelScale));
    m_trails->PickableOff();
    m_trails->SetVisibility(false);
}

NeighbourLayer::~NeighbourLayer()
{
    if (m_renderer) {
        m_renderer->RemoveViewProp(m_trails);
        for (auto &[key, entry] : m_entries) {
            m_renderer->RemoveViewProp(entry->sphere);
            m_renderer->RemoveViewProp(entry->halo);
            m_renderer->RemoveViewProp(entry->ellipsoid);
        }
    }
}

void NeighbourLayer::addTo(vtkRenderer *renderer)
{
    m_renderer = renderer;
    renderer->AddActor(m_trails);
}

void NeighbourLayer::setPixelScale(double scale)
{
    m_pixelScale = scale;
    m_trails->GetProperty()->SetLineWidth(float(kTrailWidthPx * scale));
}

void NeighbourLayer::setMarkers(const std::vector<NeighbourMarker> &markers)
{
    m_markers = markers;
    std::map<Key, std::unique_ptr<Entry>> kept;
    for (const NeighbourMarker &marker : m_markers) {
        const Key key{marker.slot, marker.neighbourId};
        auto found = m_entries.find(key);
        std::unique_ptr<Entry> entry;
        if (found != m_entries.end()) {
            entry = std::move(found->second);
            m_entries.erase(found);
        } else {
            entry = std::make_unique<Entry>();
            auto sphereMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
            sphereMapper->SetInputConnection(m_sphere->GetOutputPort());
            entry->sphere->SetMapper(sphereMapper);
            entry->sphere->GetProperty()->SetSpecular(0.35);
            entry->sphere->GetProperty()->SetSpecularPower(25.0);

            auto haloMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
            haloMapper->SetInputConnection(m_haloSphere->GetOutputPort());
            entry->halo->SetMapper(haloMapper);
            entry->halo->GetProperty()->SetRepresentationToWireframe();
            entry->halo->GetProperty()->SetColor(1.0, 1.0, 1.0);
            entry->halo->GetProperty()->SetLighting(false);
            entry->halo->PickableOff();

            auto ellipsoidMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
            ellipsoidMapper->SetInputConnection(m_unitSphere->GetOutputPort());
            entry->ellipsoid->SetMapper(ellipsoidMapper);
            entry->ellipsoid->SetUserMatrix(entry->ellipsoidMatrix);
            // Lines, not a translucent shell: the marker inside stays clear.
            entry->ellipsoid->GetProperty()->SetRepresentationToWireframe();
            entry->ellipsoid->GetProperty()->SetLighting(false);
            entry->ellipsoid->PickableOff();
            entry->ellipsoid->SetVisibility(false);

            if (m_renderer) {
                m_renderer->AddActor(entry->sphere);
                m_renderer->AddActor(entry->halo);
                m_renderer->AddActor(entry->ellipsoid);
            }
        }
        updateEntry(*entry, marker);
        kept.emplace(key, std::move(entry));
    }
    // What is left vanished from the snapshot.
    if (m_renderer) {
        for (auto &[key, entry] : m_entries) {
            m_renderer->RemoveViewProp(entry->sphere);
            m_renderer->RemoveViewProp(entry->halo);
            m_renderer->RemoveViewProp(entry->ellipsoid);
        }
    }
    m_entries = std::move(kept);

    m_picker->InitializePickList();
    for (auto &[key, entry] : m_entries)
        m_picker->AddPickList(entry->sphere);
    updateTrails();
}

void NeighbourLayer::updateEllipsoid(Entry &entry, const NeighbourMarker &marker, const double (&rgb)[3])
{
    bool shown = false;
    if (marker.covariance && marker.covariance->allFinite()) {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(*marker.covariance);
        if (solver.info() == Eigen::Success && solver.eigenvalues().minCoeff() >= 0.0) {
            // Semi-axes along the eigenvectors: the 95 % region of a 3D Gaussian.
            static const double scale = std::sqrt(chiSquare3Quantile(kEllipsoidProbability));
            const Eigen::Matrix3d axes =
                solver.eigenvectors() * (scale * solver.eigenvalues().cwiseSqrt()).asDiagonal();
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c)
                    entry.ellipsoidMatrix->SetElement(r, c, axes(r, c));
                entry.ellipsoidMatrix->SetElement(r, 3, marker.position[r]);
            }
            entry.ellipsoidMatrix->Modified();
            entry.ellipsoid->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
            shown = true;
        }
    }
    entry.ellipsoid->SetVisibility(shown);
}

void NeighbourLayer::updateEntry(Entry &entry, const NeighbourMarker &marker)
{
    const double rgb[3]{marker.colour.redF(), marker.colour.greenF(), marker.colour.blueF()};
    const double opacity = opacityOf(marker);

    entry.sphere->SetPosition(marker.position.x(), marker.position.y(), marker.position.z());
    entry.sphere->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
    entry.sphere->GetProperty()->SetOpacity(opacity);
    // Without a current bearing the marker stays where it was last seen,
    // drawn as a hollow shell so it does not read as a fix.
    if (marker.hasBearing)
        entry.sphere->GetProperty()->SetRepresentationToSurface();
    else
        entry.sphere->GetProperty()->SetRepresentationToWireframe();

    entry.halo->SetPosition(marker.position.x(), marker.position.y(), marker.position.z());
    entry.halo->SetVisibility(marker.selected);
    entry.halo->GetProperty()->SetOpacity(opacity);

    updateEllipsoid(entry, marker, rgb);
}

void NeighbourLayer::updateTrails()
{
    std::size_t total = 0;
    for (const NeighbourMarker &marker : m_markers)
        total += marker.trail.empty() ? 0 : marker.trail.size() + 1;
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
    colours->SetNumberOfComponents(3);
    points->Allocate(static_cast<vtkIdType>(total));
    colours->Allocate(3 * static_cast<vtkIdType>(total));
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    for (const NeighbourMarker &marker : m_markers) {
        if (marker.trail.empty())
            continue;
        const double rgb[3]{marker.colour.redF(), marker.colour.greenF(), marker.colour.blueF()};
        const double opacity = opacityOf(marker);
        const double span = marker.trailSpanS > 0.0 ? marker.trailSpanS : 1.0;
        const vtkIdType first = points->GetNumberOfPoints();
        const auto addPoint = [&](const Eigen::Vector3d &p, double ageS) {
            const double fresh = std::clamp(1.0 - ageS / span, 0.0, 1.0);
            const double mix = fresh * opacity;
            points->InsertNextPoint(p.data());
            const unsigned char rgb8[3]{toByte(kFadeTarget[0] + (rgb[0] - kFadeTarget[0]) * mix),
                                        toByte(kFadeTarget[1] + (rgb[1] - kFadeTarget[1]) * mix),
                                        toByte(kFadeTarget[2] + (rgb[2] - kFadeTarget[2]) * mix)};
            colours->InsertNextTypedTuple(rgb8);
        };
        for (const NeighbourMarker::TrailPoint &point : marker.trail)
            addPoint(point.position, point.ageS);
        // The trail ends at the marker, so a trail and its marker never part.
        addPoint(marker.position, marker.ageS);
        const vtkIdType n = points->GetNumberOfPoints() - first;
        lines->InsertNextCell(n);
        for (vtkIdType i = 0; i < n; ++i)
            lines->InsertCellPoint(first + i);
    }
    m_trailData->SetPoints(points);
    m_trailData->SetLines(lines);
    m_trailData->GetPointData()->SetScalars(colours);
    m_trailData->Modified();
    m_trails->SetVisibility(lines->GetNumberOfCells() > 0);
}

std::optional<NeighbourLayer::Key> NeighbourLayer::pick(int x, int y)
{
    if (!m_renderer || m_entries.empty())
        return std::nullopt;
    if (m_picker->Pick(x, y, 0.0, m_renderer) == 0)
        return std::nullopt;
    vtkActor *hit = m_picker->GetActor();
    for (auto &[key, entry] : m_entries) {
        if (entry->sphere.GetPointer() == hit)
            return key;
    }
    return std::nullopt;
}

std::vector<NeighbourLayer::Label> NeighbourLayer::labels() const
{
    std::vector<Label> labels;
    labels.reserve(m_markers.size());
    for (const NeighbourMarker &marker : m_markers) {
        Label label;
        label.at =
            marker.position + Eigen::Vector3d(0.0, 0.0, marker.selected ? kHaloRadiusM + 0.08 : 1.6 * kMarkerRadiusM);
        label.text = "#" + std::to_string(marker.neighbourId);
        // Lightened, so the id reads against the dark ground whatever the colour.
        label.rgb[0] = 0.55 + 0.45 * marker.colour.redF();
        label.rgb[1] = 0.55 + 0.45 * marker.colour.greenF();
        label.rgb[2] = 0.55 + 0.45 * marker.colour.blueF();
        label.opacity = opacityOf(marker);
        label.fontPx = (marker.selected ? 1.25 : 1.0) * kLabelFontPx;
        labels.push_back(std::move(label));
    }
    return labels;
}

const NeighbourMarker *NeighbourLayer::marker(const Key &key) const
{
    for (const NeighbourMarker &marker : m_markers) {
        if (marker.slot == key.first && marker.neighbourId == key.second)
            return &marker;
    }
    return nullptr;
}

} // namespace reloki
