#include "SweepGrid.h"

#include "Angles.h"
#include "JsonDepth.h"

#include <nlohmann/json.hpp>

#include <algorithm>

#include <cmath>

namespace reloki {

namespace {

// Inclusive steps from lo to hi; the slack keeps the last step despite
// rounding (1.5 + 6 * 1.0 must reach 7.5).
std::vector<double> steps(double lo, double hi, double step)
{
    std::vector<double> values;
    if (!(step > 0.0) || hi < lo || !std::isfinite(lo) || !std::isfinite(hi))
        return values;
    const double slack = step * 1e-9;
    for (int i = 0;; ++i) {
        const double v = lo + i * step;
        if (v > hi + slack || values.size() > SweepGrid::kMaxCells)
            break;
        values.push_back(v);
    }
    return values;
}

} // namespace

std::vector<double> SweepGrid::pansDeg() const { return steps(panMinDeg, panMaxDeg, panStepDeg); }
std::vector<double> SweepGrid::tiltsDeg() const { return steps(tiltMinDeg, tiltMaxDeg, tiltStepDeg); }
std::vector<double> SweepGrid::rangesM() const { return steps(rangeMinM, rangeMaxM, rangeStepM); }

std::size_t SweepGrid::cellCount() const { return pansDeg().size() * tiltsDeg().size() * rangesM().size(); }

SweepCell SweepGrid::cell(std::size_t index) const
{
    const std::vector<double> pans = pansDeg();
    const std::vector<double> tilts = tiltsDeg();
    const std::vector<double> ranges = rangesM();
    SweepCell cell;
    cell.index = static_cast<std::uint32_t>(index);
    cell.panRad = degToRad(pans[index % pans.size()]);
    cell.tiltRad = degToRad(tilts[(index / pans.size()) % tilts.size()]);
    cell.rangeM = ranges[index / (pans.size() * tilts.size())];
    return cell;
}

std::optional<std::string> SweepGrid::problem() const
{
    auto check = [](double lo, double hi, double step, const char *what) -> std::optional<std::string> {
        if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(step) || !(step > 0.0) || hi < lo)
            return std::string(what) + " needs min <= max and a positive step";
        return std::nullopt;
    };
    if (auto p = check(panMinDeg, panMaxDeg, panStepDeg, "pan"))
        return p;
    if (auto p = check(tiltMinDeg, tiltMaxDeg, tiltStepDeg, "tilt"))
        return p;
    if (tiltMinDeg < -90.0 || tiltMaxDeg > 90.0)
        return std::string("tilt must stay within -90..90 deg");
    if (auto p = check(rangeMinM, rangeMaxM, rangeStepM, "range"))
        return p;
    if (rangeMinM <= 0.0)
        return std::string("range must be positive");
    if (readingsPerCell < 1 || readingsPerCell > 65535)
        return std::string("readings per cell must be within 1..65535");
    if (!(settleS >= 0.0) || settleS > 60.0)
        return std::string("settle time must be within 0..60 s");
    const double cells = ((panMaxDeg - panMinDeg) / panStepDeg + 1.0) *
                         ((tiltMaxDeg - tiltMinDeg) / tiltStepDeg + 1.0) * ((rangeMaxM - rangeMinM) / rangeStepM + 1.0);
    if (cells > static_cast<double>(kMaxCells))
        return "the grid has more than " + std::to_string(kMaxCells) + " cells";
    return std::nullopt;
}

std::optional<SweepGrid> SweepGrid::named(std::string_view name)
{
    SweepGrid grid;
    if (name == "paper")
        return grid;
    if (name == "coarse") {
        grid.panStepDeg = 45.0;
        grid.tiltStepDeg = 45.0;
        grid.rangeMaxM = 2.5;
        return grid;
    }
    if (name == "between") {
        // The paper's grid moved half a step in pan and tilt: every cell
        // lies between four of its nodes, where a correction table learned
        // on it must interpolate.
        grid.panMinDeg = -172.5;
        grid.panMaxDeg = 172.5;
        grid.tiltMinDeg = -82.5;
        grid.tiltMaxDeg = 82.5;
        return grid;
    }
    return std::nullopt;
}

void SweepGrid::takeCellsOf(const SweepGrid &other)
{
    panMinDeg = other.panMinDeg;
    panMaxDeg = other.panMaxDeg;
    panStepDeg = other.panStepDeg;
    tiltMinDeg = other.tiltMinDeg;
    tiltMaxDeg = other.tiltMaxDeg;
    tiltStepDeg = other.tiltStepDeg;
    rangeMinM = other.rangeMinM;
    rangeMaxM = other.rangeMaxM;
    rangeStepM = other.rangeStepM;
}

std::size_t SweepTally::readingsOf(std::uint32_t cell) const
{
    const auto it = readingsByCell.find(cell);
    return it == readingsByCell.end() ? 0 : it->second;
}

bool SweepTally::isComplete(std::uint32_t cell) const
{
    return readingsOf(cell) >= static_cast<std::size_t>(grid.readingsPerCell);
}

std::size_t SweepTally::completeCells() const
{
    const std::size_t cells = grid.cellCount();
    std::size_t complete = 0;
    for (const auto &[cell, readings] : readingsByCell)
        complete += cell < cells && readings >= static_cast<std::size_t>(grid.readingsPerCell) ? 1 : 0;
    return complete;
}

std::optional<std::uint32_t> SweepTally::nextIncomplete() const
{
    const std::size_t cells = grid.cellCount();
    for (std::size_t cell = 0; cell < cells; ++cell) {
        if (!isComplete(static_cast<std::uint32_t>(cell)))
            return static_cast<std::uint32_t>(cell);
    }
    return std::nullopt;
}

std::size_t SweepTally::readingsLeft() const
{
    const auto perCell = static_cast<std::size_t>(grid.readingsPerCell);
    const std::size_t cells = grid.cellCount();
    std::size_t left = cells * perCell;
    for (const auto &[cell, readings] : readingsByCell) {
        if (cell < cells)
            left -= std::min(readings, perCell);
    }
    return left;
}

namespace {

const std::string kPlan = "the sweep plan";

nlohmann::json gridJson(const SweepGrid &grid)
{
    return nlohmann::json{{"pan_deg", {grid.panMinDeg, grid.panMaxDeg, grid.panStepDeg}},
                          {"tilt_deg", {grid.tiltMinDeg, grid.tiltMaxDeg, grid.tiltStepDeg}},
                          {"range_m", {grid.rangeMinM, grid.rangeMaxM, grid.rangeStepM}},
                          {"readings_per_cell", grid.readingsPerCell}};
}

Result<nlohmann::json> planObject(std::string_view text)
{
    Result<nlohmann::json> parsed = parseJsonDocument(text, "sweep plan");
    if (!parsed)
        return Error{kPlan + ": " + parsed.error()};
    if (!parsed->is_object())
        return Error{kPlan + " is not a JSON object"};
    return parsed;
}

Result<SweepGrid> gridOf(const nlohmann::json &json)
{
    SweepGrid grid;
    auto axis = [&](const char *key, double &lo, double &hi, double &step) -> std::optional<Error> {
        const auto it = json.find(key);
        if (it == json.end() || !it->is_array() || it->size() != 3 || !(*it)[0].is_number() || !(*it)[1].is_number() ||
            !(*it)[2].is_number())
            return Error{kPlan + ": \"" + key + "\" must be [min, max, step]"};
        lo = (*it)[0].get<double>();
        hi = (*it)[1].get<double>();
        step = (*it)[2].get<double>();
        return std::nullopt;
    };
    for (const std::optional<Error> &problem : {axis("pan_deg", grid.panMinDeg, grid.panMaxDeg, grid.panStepDeg),
                                                axis("tilt_deg", grid.tiltMinDeg, grid.tiltMaxDeg, grid.tiltStepDeg),
                                                axis("range_m", grid.rangeMinM, grid.rangeMaxM, grid.rangeStepM)}) {
        if (problem)
            return *problem;
    }
    const auto readings = json.find("readings_per_cell");
    if (readings == json.end() || !readings->is_number_integer())
        return Error{kPlan + ": \"readings_per_cell\" must be an integer"};
    const auto count = readings->get<long long>();
    grid.readingsPerCell = count < 0 || count > 1'000'000 ? -1 : static_cast<int>(count);
    if (const std::optional<std::string> problem = grid.problem())
        return Error{kPlan + ": " + *problem};
    return grid;
}

/// A board or neighbour id of the plan's source (0..65535).
std::optional<std::uint16_t> idOf(const nlohmann::json &source, const char *key)
{
    const auto it = source.find(key);
    if (it == source.end() || !it->is_number_integer())
        return std::nullopt;
    const auto id = it->get<long long>();
    if (id < 0 || id > 0xFFFF)
        return std::nullopt;
    return static_cast<std::uint16_t>(id);
}

} // namespace

std::string SweepGrid::toJson() const { return gridJson(*this).dump(); }

Result<SweepGrid> SweepGrid::fromJson(std::string_view text)
{
    Result<nlohmann::json> json = planObject(text);
    if (!json)
        return Error{json.error()};
    return gridOf(*json);
}

std::string SweepPlan::toJson() const
{
    nlohmann::json json = gridJson(grid);
    if (source)
        json["source"] = {{"board_id", source->boardId}, {"neighbour_id", source->neighbourId}};
    return json.dump();
}

Result<SweepPlan> SweepPlan::fromJson(std::string_view text)
{
    Result<nlohmann::json> json = planObject(text);
    if (!json)
        return Error{json.error()};
    Result<SweepGrid> grid = gridOf(*json);
    if (!grid)
        return Error{grid.error()};
    SweepPlan plan;
    plan.grid = *grid;
    if (const auto it = json->find("source"); it != json->end()) {
        const std::optional<std::uint16_t> board = it->is_object() ? idOf(*it, "board_id") : std::nullopt;
        const std::optional<std::uint16_t> neighbour = it->is_object() ? idOf(*it, "neighbour_id") : std::nullopt;
        if (!board || !neighbour)
            return Error{kPlan + ": \"source\" must be {\"board_id\": 0..65535, \"neighbour_id\": 0..65535}"};
        plan.source = SweepSource{*board, *neighbour};
    }
    return plan;
}

} // namespace reloki
