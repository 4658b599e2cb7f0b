#include "SwarmLayer.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

namespace reloki {

namespace {

constexpr double kOriginRadiusM = 0.08;
constexpr double kTrailWidthPx = 2.0;
constexpr int kLabelFontPx = 15;

bool sameArray(const std::optional<ArrayGeometry> &a, const std::optional<ArrayGeometry> &b)
{
    if (a.has_value() != b.has_value())
        return false;
    if (!a)
        return true;
    if (a->carrier().channel != b->carrier().channel || a->kind() != b->kind())
        return false;
    for (std::size_t i = 0; i < a->positions().size(); ++i)
        if (a->positions()[i] != b->positions()[i])
            return false;
    return true;
}

/// Whether two boards draw alike (a board's pose changes five times a
/// second; the view refreshes thirty).
bool drawnAlike(const SwarmBoardMarker &a, const SwarmBoardMarker &b)
{
    const auto sameSigma = [](double x, double y) { return x == y || (!std::isfinite(x) && !std::isfinite(y)); };
    return a.boardId == b.boardId && a.position == b.position && a.orientation.coeffs() == b.orientation.coeffs() &&
           sameSigma(a.sigmaPositionM, b.sigmaPositionM) && a.label == b.label && a.settled == b.settled &&
           a.colour == b.colour && a.trail == b.trail && sameArray(a.array, b.array);
}

unsigned char toByte(double v) { return static_cast<unsigned char>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

} // namespace

struct SwarmLayer::Entry {
    std::unique_ptr<ArrayLayer> array;
    std::optional<ArrayGeometry> shownArray;
    vtkNew<vtkActor> origin;
    vtkNew<vtkActor> uncertainty;
    vtkNew<vtkMatrix4x4> uncertaintyMatrix;
};

SwarmLayer::SwarmLayer()
{
    m_originSphere->SetRadius(kOriginRadiusM);
    m_originSphere->SetThetaResolution(20);
    m_originSphere->SetPhiResolution(12);
    m_unitSphere->SetRadius(1.0);
    m_unitSphere->SetThetaResolution(20);
    m_unitSphere->SetPhiResolution(12);

    vtkNew<vtkPolyDataMapper> trailMapper;
    trailMapper->SetInputData(m_trailData);
    trailMapper->SetScalarModeToUsePointData();
    trailMapper->SetColorModeToDirectScalars();
    trailMapper->ScalarVisibilityOn();
    m_trails->SetMapper(trailMapper);
    m_trails->GetProperty()->SetLighting(false);
    m_trails->GetProperty()->SetLineWidth(float(kTrailWidthPx));
    m_trails->PickableOff();
    m_trails->SetVisibility(false);
}

SwarmLayer::~SwarmLayer()
{
    if (!m_renderer)
        return;
    m_renderer->RemoveViewProp(m_trails);
    for (auto &[id, entry] : m_entries) {
        entry->array->removeFrom(m_renderer);
        m_renderer->RemoveViewProp(entry->origin);
        m_renderer->RemoveViewProp(entry->uncertainty);
    }
}

void SwarmLayer::addTo(vtkRenderer *renderer)
{
    m_renderer = renderer;
    renderer->AddActor(m_trails);
}

void SwarmLayer::setPixelScale(double scale)
{
    m_pixelScale = scale;
    m_trails->GetProperty()->SetLineWidth(float(kTrailWidthPx * scale));
    for (auto &[id, entry] : m_entries)
        entry->array->setPixelScale(scale);
}

bool SwarmLayer::setBoards(const std::vector<SwarmBoardMarker> &boards)
{
    if (std::equal(boards.begin(), boards.end(), m_boards.begin(), m_boards.end(), drawnAlike))
        return false;
    m_boards = boards;
    std::map<std::uint16_t, std::unique_ptr<Entry>> kept;
    for (const SwarmBoardMarker &board : m_boards) {
        auto found = m_entries.find(board.boardId);
        std::unique_ptr<Entry> entry;
        if (found != m_entries.end()) {
            entry = std::move(found->second);
            m_entries.erase(found);
        } else {
            entry = std::make_unique<Entry>();
            entry->array = std::make_unique<ArrayLayer>();
            entry->array->setPixelScale(m_pixelScale);
            auto originMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
            originMapper->SetInputConnection(m_originSphere->GetOutputPort());
            entry->origin->SetMapper(originMapper);
            entry->origin->PickableOff();
            auto uncertaintyMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
            uncertaintyMapper->SetInputConnection(m_unitSphere->GetOutputPort());
            entry->uncertainty->SetMapper(uncertaintyMapper);
            entry->uncertainty->SetUserMatrix(entry->uncertaintyMatrix);
            // Lines, not a shell: the array inside stays clear.
            entry->uncertainty->GetProperty()->SetRepresentationToWireframe();
            entry->uncertainty->GetProperty()->SetLighting(false);
            entry->uncertainty->PickableOff();
            if (m_renderer) {
                entry->array->addTo(m_renderer);
                m_renderer->AddActor(entry->origin);
                m_renderer->AddActor(entry->uncertainty);
            }
        }
        updateEntry(*entry, board);
        kept.emplace(board.boardId, std::move(entry));
    }
    if (m_renderer) {
        for (auto &[id, entry] : m_entries) {
            entry->array->removeFrom(m_renderer);
            m_renderer->RemoveViewProp(entry->origin);
            m_renderer->RemoveViewProp(entry->uncertainty);
        }
    }
    m_entries = std::move(kept);
    updateTrails();
    return true;
}

void SwarmLayer::updateEntry(Entry &entry, const SwarmBoardMarker &board)
{
    if (!sameArray(entry.shownArray, board.array)) {
        entry.shownArray = board.array;
        if (board.array) {
            entry.array->setArray(*board.array);
        } else {
            // No array of its own any more: an empty layer in its place.
            if (m_renderer)
                entry.array->removeFrom(m_renderer);
            entry.array = std::make_unique<ArrayLayer>();
            entry.array->setPixelScale(m_pixelScale);
            if (m_renderer)
                entry.array->addTo(m_renderer);
        }
    }
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = board.orientation.normalized().toRotationMatrix();
    pose.translation() = board.position;
    entry.array->setPose(pose, board.settled);

    const double rgb[3]{board.colour.redF(), board.colour.greenF(), board.colour.blueF()};
    entry.origin->SetPosition(board.position.x(), board.position.y(), board.position.z());
    entry.origin->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);

    const bool uncertain = std::isfinite(board.sigmaPositionM) && board.sigmaPositionM > 0.0;
    if (uncertain) {
        entry.uncertaintyMatrix->Identity();
        for (int r = 0; r < 3; ++r) {
            entry.uncertaintyMatrix->SetElement(r, r, board.sigmaPositionM);
            entry.uncertaintyMatrix->SetElement(r, 3, board.position[r]);
        }
        entry.uncertaintyMatrix->Modified();
        entry.uncertainty->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
    }
    entry.uncertainty->SetVisibility(uncertain);
}

void SwarmLayer::updateTrails()
{
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
    colours->SetNumberOfComponents(3);
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    for (const SwarmBoardMarker &board : m_boards) {
        if (board.trail.empty())
            continue;
        const unsigned char rgb8[3]{toByte(board.colour.redF()), toByte(board.colour.greenF()),
                                    toByte(board.colour.blueF())};
        const vtkIdType first = points->GetNumberOfPoints();
        for (const Eigen::Vector3d &p : board.trail) {
            points->InsertNextPoint(p.data());
            colours->InsertNextTypedTuple(rgb8);
        }
        // The trail ends at the board, so a trail and its board never part.
        points->InsertNextPoint(board.position.data());
        colours->InsertNextTypedTuple(rgb8);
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

std::vector<NeighbourLayer::Label> SwarmLayer::labels() const
{
    std::vector<NeighbourLayer::Label> labels;
    labels.reserve(m_boards.size());
    for (const SwarmBoardMarker &board : m_boards) {
        NeighbourLayer::Label label;
        // Beside the drawn array (about ArrayLayer::kTargetExtentM across), not on it.
        label.at = board.position + Eigen::Vector3d(0.0, -0.5 * ArrayLayer::kTargetExtentM, 0.9);
        label.text = board.label;
        label.rgb[0] = 0.55 + 0.45 * board.colour.redF();
        label.rgb[1] = 0.55 + 0.45 * board.colour.greenF();
        label.rgb[2] = 0.55 + 0.45 * board.colour.blueF();
        label.opacity = 1.0;
        label.fontPx = kLabelFontPx;
        labels.push_back(std::move(label));
    }
    return labels;
}

} // namespace reloki
