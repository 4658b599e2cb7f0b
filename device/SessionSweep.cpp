#include "SessionSweep.h"

#include "Angles.h"
#include "BoardEstimator.h"
#include "EstimateCsv.h"
#include "Frame.h"
#include "SessionReaderCsv.h"
#include "SessionSchema.h"
#include "SweepEstimateBatch.h"

#include <QScopeGuard>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace reloki {

namespace {

constexpr auto kCellMarkerType = static_cast<std::uint8_t>(proto::MessageType::CellMarker);

double roundTo(double value, double step) { return std::round(value / step) * step; }

// The message of a recorded frame (its bytes run sync to CRC), or nullopt
// when they hold none this station reads.
std::optional<proto::Message> recordedMessage(const SessionFrame &frame)
{
    if (static_cast<std::size_t>(frame.bytes.size()) < proto::kHeaderBytes + proto::kCrcBytes)
        return std::nullopt;
    const auto *data = reinterpret_cast<const std::uint8_t *>(frame.bytes.constData());
    return proto::decodePayload(frame.type,
                                std::span(data + proto::kHeaderBytes, static_cast<std::size_t>(frame.bytes.size()) -
                                                                          proto::kHeaderBytes - proto::kCrcBytes));
}

void appendField(std::string &line, const std::optional<double> &value)
{
    line += ',';
    if (value)
        line += formatNumber(*value);
}

// The cell's columns of a sweep row, after host_time_s and board_id.
std::string cellColumns(const RecordedSweepCell &cell)
{
    return ',' + std::to_string(cell.cellIndex) + ',' + formatNumber(cell.truth.rangeM) + ',' +
           formatNumber(cell.truth.panDeg) + ',' + formatNumber(cell.truth.tiltDeg);
}

std::string truthColumns(const RecordedSweepCell &cell)
{
    const Eigen::Vector3d truth = cell.truth.position();
    return ',' + formatNumber(truth.x()) + ',' + formatNumber(truth.y()) + ',' + formatNumber(truth.z());
}

std::string readingRow(const RecordedSweepCell &cell, const SessionEstimate &row)
{
    std::string line = formatHostTimeS(row.hostUs) + ',' + std::to_string(row.boardId) + cellColumns(cell) + ',' +
                       std::to_string(row.neighbourId);
    for (const std::optional<double> *value : {&row.rangeM, &row.xM, &row.yM, &row.zM, &row.azDeg, &row.elDeg})
        appendField(line, *value);
    BearingEstimate mask;
    mask.mask = static_cast<std::uint8_t>(row.mask);
    line += ',' + mask.maskString() + ',' + row.status + ',' + row.source + truthColumns(cell);
    return line;
}

std::string emptyCellRow(const RecordedSweepCell &cell, const std::optional<int> &boardId)
{
    return formatHostTimeS(cell.position.hostUs) + ',' + (boardId ? std::to_string(*boardId) : std::string()) +
           cellColumns(cell) + std::string(10, ',') + truthColumns(cell);
}

// The recording's last sweep_plan marker (the sweep as last started or
// resumed), nullopt in a recording without one.
Result<std::optional<SessionMarker>> lastSweepPlan(SessionReader &reader)
{
    std::optional<SessionMarker> plan;
    const std::optional<Error> error = reader.forEachMarker(
        [&](const SessionMarker &marker) {
            plan = marker;
            return true;
        },
        std::string(session::kMarkerSweepPlan));
    if (error)
        return *error;
    return plan;
}

Result<SweepPlan> sweepPlanOf(SessionReader &reader, const SessionMarker &marker)
{
    Result<SweepPlan> plan = SweepPlan::fromJson(marker.note);
    if (!plan)
        return Error{reader.path().toStdString() + ": " + plan.error()};
    return plan;
}

} // namespace

SweepCellTruth sweepCellTruth(double trueRangeM, double panDeg, double tiltDeg)
{
    // + 0.0 turns a rounded -0 into 0.
    return {roundTo(trueRangeM, 1e-4) + 0.0, roundTo(panDeg, 1e-4) + 0.0, roundTo(tiltDeg, 1e-4) + 0.0};
}

SweepCellTruth sweepCellTruth(const proto::CellMarker &marker)
{
    return sweepCellTruth(static_cast<double>(marker.trueRangeM), radToDeg(static_cast<double>(marker.panRad)),
                          radToDeg(static_cast<double>(marker.tiltRad)));
}

Result<SweepCellIndex> SweepCellIndex::read(SessionReader &reader)
{
    Result<std::vector<SessionFrame>> frames = reader.framesOfTypes({kCellMarkerType});
    if (!frames)
        return Error{frames.error()};
    SweepCellIndex index;
    for (const SessionFrame &frame : *frames) {
        const std::optional<proto::Message> message = recordedMessage(frame);
        const auto *marker = message ? std::get_if<proto::CellMarker>(&*message) : nullptr;
        if (!marker)
            return Error{reader.path().toStdString() + ": frame " + std::to_string(frame.id) +
                         " is a cell marker that does not decode; the file is damaged"};
        index.m_bySlot[frame.slot].push_back({frame.position(), index.m_cells.size()});
        index.m_cells.push_back({frame.position(), frame.slot, marker->cellIndex, sweepCellTruth(*marker)});
    }
    // The wizard's markers: a rig_cell's visit takes the readings after its
    // host time, a sweep_cell_end's ends before its host time.
    std::optional<Error> damaged;
    std::map<int, std::optional<int>> boardOfSlot;
    const std::optional<Error> error = reader.forEachMarker([&](const SessionMarker &marker) {
        const bool start = marker.kind == session::kMarkerRigCell;
        if (!start && marker.kind != session::kMarkerSweepCellEnd)
            return true;
        if (!marker.slot || !marker.cellIndex || *marker.cellIndex < 0 || *marker.cellIndex > 0xFFFFFFFFLL ||
            (start && (!marker.trueRangeM || !marker.panDeg || !marker.tiltDeg))) {
            damaged = Error{reader.path().toStdString() + ": marker " + std::to_string(marker.id) + " (" + marker.kind +
                            ") lacks its board or cell; the file is damaged"};
            return false;
        }
        boardOfSlot[*marker.slot] = marker.boardId;
        if (!start) {
            index.m_bySlot[*marker.slot].push_back({FramePosition::before(marker.hostUs), std::nullopt});
            return true;
        }
        const FramePosition after{marker.hostUs, std::numeric_limits<qint64>::max()};
        index.m_bySlot[*marker.slot].push_back({after, index.m_cells.size()});
        RecordedSweepCell cell{after, *marker.slot, static_cast<std::uint32_t>(*marker.cellIndex),
                               sweepCellTruth(*marker.trueRangeM, *marker.panDeg, *marker.tiltDeg)};
        cell.fromRig = true;
        index.m_cells.push_back(cell);
        return true;
    });
    if (error)
        return *error;
    if (damaged)
        return *damaged;
    if (!boardOfSlot.empty()) {
        // Recording order, across the board's and the wizard's visits.
        std::vector<std::size_t> order(index.m_cells.size());
        for (std::size_t i = 0; i < order.size(); ++i)
            order[i] = i;
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
            return index.m_cells[a].position < index.m_cells[b].position;
        });
        std::vector<RecordedSweepCell> sorted;
        std::vector<std::size_t> newIndex(order.size());
        for (std::size_t i = 0; i < order.size(); ++i) {
            newIndex[order[i]] = i;
            sorted.push_back(index.m_cells[order[i]]);
        }
        index.m_cells = std::move(sorted);
        for (auto &[slot, boundaries] : index.m_bySlot) {
            for (Boundary &boundary : boundaries) {
                if (boundary.cell)
                    boundary.cell = newIndex[*boundary.cell];
            }
            std::stable_sort(boundaries.begin(), boundaries.end(),
                             [](const Boundary &a, const Boundary &b) { return a.at < b.at; });
        }
    }
    // A board's later visit of a cell replaces its earlier ones. A board is
    // its id where known: a resumed recording gives it a new slot.
    Result<std::vector<SessionBoard>> boards = reader.boards();
    if (!boards)
        return Error{boards.error()};
    for (const SessionBoard &board : *boards)
        boardOfSlot[board.slot] = board.boardId;
    Result<std::optional<SessionMarker>> planMarker = lastSweepPlan(reader);
    if (!planMarker)
        return Error{planMarker.error()};
    if (*planMarker) {
        Result<SweepPlan> plan = sweepPlanOf(reader, **planMarker);
        if (!plan)
            return Error{plan.error()};
        index.m_source = plan->source;
    }
    if (index.m_source) {
        for (const auto &[slot, boardId] : boardOfSlot) {
            if (boardId && *boardId != index.m_source->boardId)
                index.m_otherBoards.insert(slot);
        }
    }
    std::map<std::pair<std::int64_t, std::uint32_t>, std::size_t> lastVisit;
    for (std::size_t i = 0; i < index.m_cells.size(); ++i) {
        RecordedSweepCell &cell = index.m_cells[i];
        const std::optional<int> &boardId = boardOfSlot[cell.slot];
        const std::int64_t board = boardId ? *boardId : -1 - static_cast<std::int64_t>(cell.slot);
        const auto [it, first] = lastVisit.try_emplace({board, cell.cellIndex}, i);
        if (!first) {
            index.m_cells[it->second].superseded = true;
            it->second = i;
        }
    }
    return index;
}

std::optional<std::size_t> SweepCellIndex::cellOf(int slot, FramePosition frame, std::uint16_t neighbourId) const
{
    if (m_source && (neighbourId != m_source->neighbourId || m_otherBoards.contains(slot)))
        return std::nullopt;
    const auto it = m_bySlot.find(slot);
    if (it == m_bySlot.end())
        return std::nullopt;
    const std::vector<Boundary> &boundaries = it->second;
    const auto after = std::upper_bound(boundaries.begin(), boundaries.end(), frame,
                                        [](FramePosition f, const Boundary &boundary) { return f < boundary.at; });
    if (after == boundaries.begin())
        return std::nullopt;
    const std::optional<std::size_t> &cell = std::prev(after)->cell;
    if (!cell || m_cells[*cell].superseded)
        return std::nullopt;
    return cell;
}

Result<RecordedSweepProgress> readSweepProgress(SessionReader &reader)
{
    Result<std::optional<SessionMarker>> marker = lastSweepPlan(reader);
    if (!marker)
        return Error{marker.error()};
    if (!*marker)
        return Error{reader.path().toStdString() +
                     " holds no sweep of the station's sweep wizard (no sweep_plan marker) to resume"};
    Result<SweepPlan> plan = sweepPlanOf(reader, **marker);
    if (!plan)
        return Error{plan.error()};
    if (!(*marker)->slot)
        return Error{reader.path().toStdString() + ": its sweep_plan marker names no board; the file is damaged"};
    RecordedSweepProgress progress;
    progress.grid = plan->grid;
    progress.source = plan->source;
    progress.slot = *(*marker)->slot;
    progress.boardId = (*marker)->boardId;
    Result<SweepCellIndex> index = SweepCellIndex::read(reader);
    if (!index)
        return Error{index.error()};
    // A visit with no reading yet is still a visit (0 readings).
    for (const RecordedSweepCell &cell : index->cells()) {
        if (!cell.superseded)
            progress.readingsByCell.try_emplace(cell.cellIndex, 0);
    }
    const std::optional<Error> error = reader.forEachEstimate(
        [&](const SessionEstimate &row) {
            const std::optional<std::size_t> cell = index->cellOf(row.slot, FramePosition{row.hostUs, row.frameId},
                                                                  static_cast<std::uint16_t>(row.neighbourId));
            if (cell)
                ++progress.readingsByCell[index->cells()[*cell].cellIndex];
            return true;
        },
        std::string("board"));
    if (error)
        return *error;
    return progress;
}

std::optional<Error> forEachSweepSample(SessionReader &reader, const SweepCellIndex &cells,
                                        const ParameterValues &overrides,
                                        const std::shared_ptr<const CorrectionTable> &correction,
                                        const std::function<bool(const SweepSample &)> &visit)
{
    std::map<int, BoardEstimator> estimators;
    // Only for a refusal: the board's id, as the recording's boards hold it.
    auto boardName = [&reader](int slot) {
        if (const Result<std::vector<SessionBoard>> boards = reader.boards()) {
            for (const SessionBoard &board : *boards) {
                if (board.slot == slot)
                    return recordedBoardName(board.boardId, slot);
            }
        }
        return recordedBoardName(std::nullopt, slot);
    };
    auto estimatorOf = [&](int slot) -> Result<BoardEstimator *> {
        auto [it, added] = estimators.try_emplace(slot);
        if (added && !overrides.empty() && !it->second.setParameterOverrides(overrides))
            return Error{"the station cannot re-estimate " + boardName(slot) +
                         " with these parameters: " + it->second.lastError()};
        if (added && correction)
            it->second.setCorrection(correction);
        return &it->second;
    };
    // The reports of a chunk are estimated on every core while the next
    // chunks are read and the ones before are visited: two chunks queued
    // behind the one being filled, so the pool always has the next at
    // hand. A board_info or parameter value waits for every estimate
    // before it changes its board's estimator.
    SweepTaskPool pool;
    std::array<SweepEstimateBatch, 3> batches;
    std::size_t oldest = 0;  // the first of the started batches
    std::size_t started = 0; // batches started, not yet visited
    auto filling = [&]() -> SweepEstimateBatch & { return batches[(oldest + started) % batches.size()]; };
    // Waits for the oldest started batch and visits its samples.
    auto visitOldest = [&] {
        SweepEstimateBatch &batch = batches[oldest];
        batch.finish(pool);
        oldest = (oldest + 1) % batches.size();
        --started;
        for (std::size_t i = 0; i < batch.reports().size(); ++i) {
            const SweepEstimateBatch::Report &report = batch.reports()[i];
            SweepSample reading;
            reading.settings = &report.estimator->settings();
            reading.cellPosition = report.cell;
            reading.cell = &cells.cells()[report.cell];
            reading.sample = batch.samples()[i];
            if (!visit(reading))
                return false;
        }
        batch.clear();
        return true;
    };
    auto startFilling = [&] {
        filling().start(pool);
        ++started;
        return started < batches.size() || visitOldest();
    };
    // Every report so far estimated and visited.
    auto drain = [&] {
        if (!filling().empty() && !startFilling())
            return false;
        while (started > 0) {
            if (!visitOldest())
                return false;
        }
        return true;
    };
    // Whatever ends the walk, no estimate is still running into a batch.
    auto finishAll = qScopeGuard([&] {
        for (SweepEstimateBatch &batch : batches)
            batch.finish(pool);
    });
    FramePosition after = FramePosition::before(std::numeric_limits<qint64>::min());
    Result<std::vector<SessionFrame>> chunk = reader.readFrames(after, 2048);
    for (;;) {
        if (!chunk)
            return Error{chunk.error()};
        if (chunk->empty()) {
            drain();
            return std::nullopt;
        }
        after = chunk->back().position();
        for (const SessionFrame &frame : *chunk) {
            const std::optional<proto::Message> message = recordedMessage(frame);
            if (!message)
                continue; // a type this station does not know: the pipeline skipped it too
            Result<BoardEstimator *> estimator = estimatorOf(frame.slot);
            if (!estimator)
                return Error{estimator.error()};
            const auto *rpp = std::get_if<proto::RppReport>(&*message);
            if (!rpp) {
                const auto *info = std::get_if<proto::BoardInfo>(&*message);
                const auto *value = std::get_if<proto::ParamValue>(&*message);
                if (!info && !value)
                    continue;
                if (!drain())
                    return std::nullopt;
                if (info)
                    (*estimator)->setBoardInfo(*info);
                else
                    (*estimator)->setParameter(value->name, value->value);
                continue;
            }
            const std::optional<std::size_t> cell = cells.cellOf(frame.slot, frame.position(), rpp->sourceId);
            if (!cell)
                continue;
            if (const std::optional<std::string> &problem = (*estimator)->correctionProblem())
                return Error{"--correction does not fit " + boardName(frame.slot) + " of " +
                             reader.path().toStdString() + ": " + *problem};
            filling().add(
                {*estimator, *rpp, frame.hostUs, static_cast<std::uint64_t>(frame.deviceUs), frame.slot, *cell});
        }
        if (!startFilling())
            return std::nullopt;
        chunk = reader.readFrames(after, 2048);
    }
}

namespace {

Result<SweepCellIndex> sweepCellsOf(SessionReader &reader)
{
    Result<SweepCellIndex> cells = SweepCellIndex::read(reader);
    if (!cells)
        return Error{cells.error()};
    if (cells->cells().empty())
        return Error{reader.path().toStdString() +
                     " holds no sweep: it has no cell markers (record one with reloki sweep --simulate)"};
    return cells;
}

} // namespace

Result<CorrectionTable> learnCorrectionTable(SessionReader &reader, std::optional<double> stepDeg, int minReadings)
{
    Result<SweepCellIndex> cells = sweepCellsOf(reader);
    if (!cells)
        return Error{cells.error()};
    if (!stepDeg) {
        // The sweep's own step: the smallest gap between the tilts it visited.
        std::vector<double> tilts;
        for (const RecordedSweepCell &cell : cells->cells())
            tilts.push_back(cell.truth.tiltDeg);
        std::sort(tilts.begin(), tilts.end());
        for (std::size_t i = 1; i < tilts.size(); ++i) {
            const double gap = tilts[i] - tilts[i - 1];
            if (gap > 1e-3 && (!stepDeg || gap < *stepDeg))
                stepDeg = gap;
        }
        if (!stepDeg)
            stepDeg = CorrectionTable::kDefaultStepDeg; // a single tilt row: any step holds it
    }
    std::vector<CalibrationReading> readings;
    std::optional<ArrayGeometry> geometry;
    std::optional<Error> mixed;
    std::set<int> readingSlots;
    const std::optional<Error> error = forEachSweepSample(reader, *cells, {}, nullptr, [&](const SweepSample &reading) {
        readingSlots.insert(reading.sample.slot);
        if (!geometry) {
            geometry = reading.settings->geometry;
        } else if (const std::optional<std::string> other =
                       CorrectionTarget::of(*geometry).mismatch(reading.settings->geometry)) {
            mixed = Error{reader.path().toStdString() +
                          " holds readings of boards with different arrays or channels, one table cannot serve both (" +
                          *other + ")"};
            return false;
        }
        readings.push_back(
            {reading.sample.phaseRad, reading.cell->truth.position().normalized(), reading.sample.firstPathGapDb()});
        return true;
    });
    if (error)
        return *error;
    if (mixed)
        return *mixed;
    if (!geometry)
        return Error{reader.path().toStdString() + " holds no reading in any sweep cell"};
    // The board the readings are of, by its USB serial (a resumed
    // recording gives the same board another slot).
    Result<std::vector<SessionBoard>> boards = reader.boards();
    if (!boards)
        return Error{boards.error()};
    std::optional<CorrectionBoard> board;
    for (const SessionBoard &b : *boards) {
        if (!readingSlots.contains(b.slot) || b.usbSerial.isEmpty())
            continue;
        const CorrectionBoard named{b.boardId.value_or(0), b.usbSerial.toStdString()};
        if (board && board->usbSerial != named.usbSerial)
            return Error{reader.path().toStdString() + " holds readings of two boards (USB serials " +
                         board->usbSerial + " and " + named.usbSerial + "): a table corrects one board's distortion"};
        board = named;
    }
    Result<CorrectionTable> learned = CorrectionTable::learn(*geometry, readings, *stepDeg, minReadings);
    if (!learned)
        return Error{learned.error()};
    CorrectionTable table = std::move(learned).value();
    if (table.readingCount() == 0)
        return Error{reader.path().toStdString() + " holds no reading with all four phases (raw I/Q off?)"};
    table.setBoard(board);
    return table;
}

Result<CovarianceMap> readCovarianceMap(SessionReader &reader, SweepEstimateSource source,
                                        const std::shared_ptr<const CorrectionTable> &correction)
{
    if (correction && source == SweepEstimateSource::Board)
        return Error{std::string("a correction applies to the station's estimates, not the board's own")};
    Result<SweepCellIndex> cells = sweepCellsOf(reader);
    if (!cells)
        return Error{cells.error()};
    CovarianceMap map;
    for (const RecordedSweepCell &cell : cells->cells())
        map.addCell(cell.truth);
    ParameterValues overrides;
    if (source != SweepEstimateSource::Board)
        overrides["pdoa.incidence_model"] = std::int32_t{source == SweepEstimateSource::Paper ? 1 : 0};
    const std::optional<Error> error =
        forEachSweepSample(reader, *cells, overrides, correction, [&](const SweepSample &reading) {
            const SessionEstimate row = source == SweepEstimateSource::Board ? boardEstimateOf(reading.sample)
                                                                             : stationEstimateOf(reading.sample);
            std::optional<Eigen::Vector3d> position;
            if (row.xM && row.yM && row.zM)
                position = Eigen::Vector3d(*row.xM, *row.yM, *row.zM);
            map.addReading(reading.cell->truth, position);
            return true;
        });
    if (error)
        return *error;
    return map;
}

Result<qint64> exportSweepReadings(SessionReader &reader, const std::function<void(const std::string &)> &writeLine)
{
    Result<SweepCellIndex> index = SweepCellIndex::read(reader);
    if (!index)
        return Error{index.error()};
    Result<std::vector<SessionBoard>> boards = reader.boards();
    if (!boards)
        return Error{boards.error()};
    std::map<int, std::optional<int>> boardOfSlot;
    for (const SessionBoard &board : *boards)
        boardOfSlot[board.slot] = board.boardId;
    const std::vector<RecordedSweepCell> &cells = index->cells();
    // Cells before `next` have had their rows; one that ends up without a
    // reading gets its empty row where its readings would have been.
    std::size_t next = 0;
    auto emptyCellsBefore = [&](std::size_t end) {
        for (; next < end; ++next) {
            if (!cells[next].superseded)
                writeLine(emptyCellRow(cells[next], boardOfSlot[cells[next].slot]));
        }
    };
    qint64 rows = 0;
    const std::optional<Error> error = reader.forEachEstimate([&](const SessionEstimate &row) {
        const std::optional<std::size_t> cell = index->cellOf(row.slot, FramePosition{row.hostUs, row.frameId},
                                                              static_cast<std::uint16_t>(row.neighbourId));
        if (!cell)
            return true;
        if (*cell >= next) {
            emptyCellsBefore(*cell);
            next = *cell + 1;
        }
        writeLine(readingRow(cells[*cell], row));
        ++rows;
        return true;
    });
    if (error)
        return *error;
    emptyCellsBefore(cells.size());
    return rows;
}

} // namespace reloki
