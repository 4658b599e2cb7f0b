#include "NeighbourLayer.h"

#include "NeighbourTracker.h"

#include <vtkActor.h>
#include <vtkCamera.h>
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
#include <cstdio>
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

/// The span of host time a trail point of this age shares with its
/// neighbours (one of them is kept): none for the newest ten seconds, which
/// the eye follows, coarser as the trail fades.
qint64 thinningSpanUs(double ageS)
{
    if (ageS < 10.0)
        return 0;
    return ageS < 30.0 ? 150'000 : 400'000;
}

/// Stale markers fade towards kStaleMinOpacity, and their trails and ids with them.
double opacityOf(const NeighbourMarker &marker)
{
    return 1.0 - (1.0 - kStaleMinOpacity) * std::clamp(marker.staleFactor, 0.0, 1.0);
}

unsigned char toByte(double v) { return static_cast<unsigned char>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

bool sameTrail(const std::vector<NeighbourMarker::TrailPoint> &a, const std::vector<NeighbourMarker::TrailPoint> &b)
{
    return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const auto &p, const auto &q) {
        return p.position == q.position && p.ageS == q.ageS && p.hostTimeUs == q.hostTimeUs;
    });
}

/// Whether `a` and `b` draw alike: what only the hover text shows (rate,
/// range, angles, the marker's own age, why it is away) may differ.
bool drawnAlike(const NeighbourMarker &a, const NeighbourMarker &b)
{
    const bool sameCovariance =
        a.covariance.has_value() == b.covariance.has_value() && (!a.covariance || *a.covariance == *b.covariance);
    return a.slot == b.slot && a.neighbourId == b.neighbourId && a.position == b.position && a.colour == b.colour &&
           a.trailSpanS == b.trailSpanS && a.staleFactor == b.staleFactor && a.selected == b.selected &&
           a.hasBearing == b.hasBearing && sameCovariance && sameTrail(a.trail, b.trail);
}

} // namespace

struct NeighbourLayer::Entry {
    vtkNew<vtkActor> sphere;
    vtkNew<vtkActor> halo;
    vtkNew<vtkActor> ellipsoid;
    vtkNew<vtkMatrix4x4> ellipsoidMatrix;
    /// The trail's points a pixel apart, oldest first.
    std::vector<NeighbourMarker::TrailPoint> trail;
    bool seen = false;
};

bool NeighbourLayer::PixelView::operator==(const PixelView &other) const
{
    return std::equal(std::begin(camera), std::end(camera), std::begin(other.camera)) &&
           viewAngleDeg == other.viewAngleDeg && parallelScale == other.parallelScale && parallel == other.parallel &&
           heightPx == other.heightPx;
}

double NeighbourLayer::PixelView::pixelAt(const Eigen::Vector3d &at) const
{
    if (heightPx <= 0)
        return 0.0;
    if (parallel)
        return 2.0 * parallelScale / heightPx;
    const double depth = (at - Eigen::Vector3d(camera[0], camera[1], camera[2])).norm();
    return 2.0 * depth * std::tan(viewAngleDeg * M_PI / 360.0) / heightPx;
}

NeighbourLayer::PixelView NeighbourLayer::currentPixelView() const
{
    PixelView view;
    if (!m_renderer)
        return view;
    vtkCamera *camera = m_renderer->GetActiveCamera();
    camera->GetPosition(view.camera);
    view.viewAngleDeg = camera->GetViewAngle();
    view.parallel = camera->GetParallelProjection() != 0;
    view.parallelScale = camera->GetParallelScale();
    view.heightPx = m_renderer->GetSize()[1];
    return view;
}

std::string NeighbourLayer::hoverText(const NeighbourMarker &marker)
{
    char buffer[256];
    if (marker.hasBearing)
        std::snprintf(buffer, sizeof buffer, "#%u  range %.2f m  az %.1f\u00b0  el %.1f\u00b0",
                      unsigned(marker.neighbourId), marker.rangeM, marker.azimuthDeg, marker.elevationDeg);
    else
        std::snprintf(buffer, sizeof buffer, "#%u  range %.2f m  no bearing (last position shown)",
                      unsigned(marker.neighbourId), marker.rangeM);
    std::string text = buffer;
    // A board that is away heard nothing since: say so, not a live rate.
    if (!marker.away.empty())
        return text + "\n" + marker.away;
    std::snprintf(buffer, sizeof buffer, "\n%.1f Hz, last sample %.1f s ago", marker.rateHz, marker.ageS);
    return text + buffer;
}

NeighbourLayer::NeighbourLayer()
{
    m_sphere->SetRadius(kMarkerRadiusM);
    // A marker is a dozen pixels across: more facets than these only cost
    // the rasteriser vertices.
    m_sphere->SetThetaResolution(16);
    m_sphere->SetPhiResolution(10);
    m_haloSphere->SetRadius(kHaloRadiusM);
    m_haloSphere->SetThetaResolution(18);
    m_haloSphere->SetPhiResolution(12);
    m_unitSphere->SetRadius(1.0);
    m_unitSphere->SetThetaResolution(20);
    m_unitSphere->SetPhiResolution(12);
    // Made once: the markers' mappers are static (no pipeline update at
    // every render and every bounds query).
    m_sphere->Update();
    m_haloSphere->Update();
    m_unitSphere->Update();
    m_picker->PickFromListOn();
    m_picker->SetTolerance(0.004);

    // Every trail in one actor: one buffer upload and one draw a frame
    // whatever the number of neighbours.
    vtkNew<vtkOpenGLPolyDataMapper> trailMapper;
    // Metres near the origin need no shift and scale in float, and deciding
    // on one scans every trail point at every refresh.
    trailMapper->SetVBOShiftScaleMethod(vtkOpenGLVertexBufferObject::DISABLE_SHIFT_SCALE);
    m_trailColours->SetNumberOfComponents(3);
    m_trailData->SetPoints(m_trailPoints);
    m_trailData->SetLines(m_trailLines);
    m_trailData->GetPointData()->SetScalars(m_trailColours);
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

std::unique_ptr<NeighbourLayer::Entry> NeighbourLayer::makeEntry()
{
    auto entry = std::make_unique<Entry>();
    auto sphereMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    sphereMapper->SetInputConnection(m_sphere->GetOutputPort());
    sphereMapper->StaticOn();
    entry->sphere->SetMapper(sphereMapper);
    entry->sphere->GetProperty()->SetSpecular(0.35);
    entry->sphere->GetProperty()->SetSpecularPower(25.0);

    auto haloMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    haloMapper->SetInputConnection(m_haloSphere->GetOutputPort());
    haloMapper->StaticOn();
    entry->halo->SetMapper(haloMapper);
    entry->halo->GetProperty()->SetRepresentationToWireframe();
    entry->halo->GetProperty()->SetColor(1.0, 1.0, 1.0);
    entry->halo->GetProperty()->SetLighting(false);
    entry->halo->PickableOff();

    auto ellipsoidMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    ellipsoidMapper->SetInputConnection(m_unitSphere->GetOutputPort());
    ellipsoidMapper->StaticOn();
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
    return entry;
}

bool NeighbourLayer::setMarkers(const std::vector<NeighbourMarker> &markers)
{
    const bool changed = !std::equal(markers.begin(), markers.end(), m_markers.begin(), m_markers.end(), drawnAlike);
    // Assigned in place: the markers' vectors keep their storage.
    m_markers = markers;
    if (!changed)
        return false;

    const PixelView pixels = currentPixelView();
    const bool afresh = !(pixels == m_pixelView);
    m_pixelView = pixels;
    bool entriesChanged = false;
    for (auto &[key, entry] : m_entries)
        entry->seen = false;
    for (const NeighbourMarker &marker : m_markers) {
        auto found = m_entries.find(Key{marker.slot, marker.neighbourId});
        if (found == m_entries.end()) {
            found = m_entries.emplace(Key{marker.slot, marker.neighbourId}, makeEntry()).first;
            entriesChanged = true;
        }
        found->second->seen = true;
        updateEntry(*found->second, marker);
        decimateTrail(*found->second, marker, afresh);
    }
    // What was not seen vanished from the snapshot.
    for (auto it = m_entries.begin(); it != m_entries.end();) {
        if (it->second->seen) {
            ++it;
            continue;
        }
        if (m_renderer) {
            m_renderer->RemoveViewProp(it->second->sphere);
            m_renderer->RemoveViewProp(it->second->halo);
            m_renderer->RemoveViewProp(it->second->ellipsoid);
        }
        it = m_entries.erase(it);
        entriesChanged = true;
    }
    if (entriesChanged) {
        m_picker->InitializePickList();
        for (auto &[key, entry] : m_entries)
            m_picker->AddPickList(entry->sphere);
    }
    updateTrails();
    return true;
}

void NeighbourLayer::prepareFrame()
{
    const PixelView pixels = currentPixelView();
    if (pixels == m_pixelView)
        return;
    m_pixelView = pixels;
    for (const NeighbourMarker &marker : m_markers) {
        const auto found = m_entries.find(Key{marker.slot, marker.neighbourId});
        if (found != m_entries.end())
            decimateTrail(*found->second, marker, true);
    }
    updateTrails();
}

void NeighbourLayer::decimateTrail(Entry &entry, const NeighbourMarker &marker, bool afresh)
{
    std::vector<NeighbourMarker::TrailPoint> &kept = entry.trail;
    const std::vector<NeighbourMarker::TrailPoint> &given = marker.trail;
    const auto earlier = [](const NeighbourMarker::TrailPoint &p, const NeighbourMarker::TrailPoint &q) {
        return p.hostTimeUs < q.hostTimeUs;
    };
    // Carried on only where the kept points are still the given ones: times
    // known, both ends still in the trail at the same place (a replay that
    // went back, or the filtered track shown instead, start again).
    const auto stillGiven = [&](const NeighbourMarker::TrailPoint &point) {
        const auto at = std::lower_bound(given.begin(), given.end(), point, earlier);
        return at != given.end() && at->hostTimeUs == point.hostTimeUs && at->position == point.position;
    };
    const bool timed = !given.empty() && given.front().hostTimeUs != 0;
    if (afresh || !timed)
        kept.clear();
    if (given.empty())
        return;
    // The points that aged out of the trail leave it.
    if (!kept.empty()) {
        const auto aged = std::lower_bound(kept.begin(), kept.end(), given.front(), earlier);
        kept.erase(kept.begin(), aged);
    }
    if (!kept.empty() && !(stillGiven(kept.front()) && stillGiven(kept.back())))
        kept.clear();
    auto next = kept.empty() ? given.begin() : std::upper_bound(given.begin(), given.end(), kept.back(), earlier);
    for (; next != given.end(); ++next) {
        if (kept.empty() || (next->position - kept.back().position).norm() >= m_pixelView.pixelAt(next->position))
            kept.push_back(*next);
    }
    if (!timed || kept.empty())
        return;
    // What the kept points say of their age is brought up to the trail's now.
    const qint64 nowUs = given.back().hostTimeUs + static_cast<qint64>(std::llround(given.back().ageS * 1e6));
    for (NeighbourMarker::TrailPoint &point : kept)
        point.ageS = double(nowUs - point.hostTimeUs) / 1e6;
    // Older, fainter points are thinned to one per span of host time: the
    // spans are fixed in time, so a point kept stays kept until it ages into
    // a coarser level, and the line does not shimmer from one refresh to the next.
    std::size_t written = 0;
    for (std::size_t read = 0; read < kept.size(); ++read) {
        const qint64 spanUs = thinningSpanUs(kept[read].ageS);
        if (written > 0 && spanUs > 0 && kept[written - 1].hostTimeUs / spanUs == kept[read].hostTimeUs / spanUs)
            continue;
        kept[written++] = kept[read];
    }
    kept.resize(written);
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
    // Refilled in place: Reset keeps what the arrays hold allocated.
    m_trailPoints->Reset();
    m_trailColours->Reset();
    m_trailLines->Reset();
    for (const NeighbourMarker &marker : m_markers) {
        const auto found = m_entries.find(Key{marker.slot, marker.neighbourId});
        if (found == m_entries.end() || found->second->trail.empty())
            continue;
        const double rgb[3]{marker.colour.redF(), marker.colour.greenF(), marker.colour.blueF()};
        const double opacity = opacityOf(marker);
        const double span = marker.trailSpanS > 0.0 ? marker.trailSpanS : 1.0;
        const vtkIdType first = m_trailPoints->GetNumberOfPoints();
        const auto addPoint = [&](const Eigen::Vector3d &p, double ageS) {
            const double fresh = std::clamp(1.0 - ageS / span, 0.0, 1.0);
            const double mix = fresh * opacity;
            m_trailPoints->InsertNextPoint(p.data());
            const unsigned char rgb8[3]{toByte(kFadeTarget[0] + (rgb[0] - kFadeTarget[0]) * mix),
                                        toByte(kFadeTarget[1] + (rgb[1] - kFadeTarget[1]) * mix),
                                        toByte(kFadeTarget[2] + (rgb[2] - kFadeTarget[2]) * mix)};
            m_trailColours->InsertNextTypedTuple(rgb8);
        };
        for (const NeighbourMarker::TrailPoint &point : found->second->trail)
            addPoint(point.position, point.ageS);
        // The trail ends at the marker, so a trail and its marker never part.
        addPoint(marker.position, marker.ageS);
        const vtkIdType n = m_trailPoints->GetNumberOfPoints() - first;
        m_trailLines->InsertNextCell(n);
        for (vtkIdType i = 0; i < n; ++i)
            m_trailLines->InsertCellPoint(first + i);
    }
    m_trailPoints->Modified();
    m_trailColours->Modified();
    m_trailLines->Modified();
    m_trailData->Modified();
    m_trails->SetVisibility(m_trailLines->GetNumberOfCells() > 0);
}

std::size_t NeighbourLayer::trailPointsDrawn() const
{
    return static_cast<std::size_t>(m_trailPoints->GetNumberOfPoints());
}

std::size_t NeighbourLayer::trailPointCapacity() const
{
    return static_cast<std::size_t>(m_trailPoints->GetData()->GetSize() / 3);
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
        if (!marker.labelled && !marker.selected)
            continue;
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
