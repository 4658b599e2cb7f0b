#include "ScenarioConfig.h"

#include "Angles.h"

#include <cmath>

namespace reloki::sim {

namespace {

// Inclusive steps from lo to hi; the slack keeps the last step despite
// rounding (1.5 + 6 * 1.0 must reach 7.5).
std::vector<double> steps(double lo, double hi, double step)
{
    std::vector<double> values;
    if (!(step > 0.0) || hi < lo)
        return values;
    const double slack = step * 1e-9;
    for (int i = 0;; ++i) {
        const double v = lo + i * step;
        if (v > hi + slack)
            break;
        values.push_back(v);
    }
    return values;
}

} // namespace

std::string_view scenarioName(ScenarioKind kind)
{
    switch (kind) {
    case ScenarioKind::Sweep:
        return "sweep";
    case ScenarioKind::BenchLoad:
        return "bench-load";
    case ScenarioKind::PaperAgents:
        break;
    }
    return "paper-3agents";
}

std::optional<ScenarioKind> scenarioFromName(std::string_view name)
{
    if (name == "paper-3agents")
        return ScenarioKind::PaperAgents;
    if (name == "sweep")
        return ScenarioKind::Sweep;
    return std::nullopt;
}

std::vector<double> SweepGrid::pansDeg() const { return steps(panMinDeg, panMaxDeg, panStepDeg); }
std::vector<double> SweepGrid::tiltsDeg() const { return steps(tiltMinDeg, tiltMaxDeg, tiltStepDeg); }
std::vector<double> SweepGrid::rangesM() const { return steps(rangeMinM, rangeMaxM, rangeStepM); }

std::size_t SweepGrid::cellCount() const
{
    return pansDeg().size() * tiltsDeg().size() * rangesM().size();
}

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
    return std::nullopt;
}

std::optional<std::string> BenchLoad::problem() const
{
    if (agents < 1 || agents > kMaxAgents)
        return "bench agents must be within 1.." + std::to_string(kMaxAgents) + ", got " + std::to_string(agents);
    if (!std::isfinite(rateHz) || rateHz <= 0.0 || rateHz > kMaxRateHz)
        return "bench RPP rate must be above 0 and at most " + std::to_string(static_cast<int>(kMaxRateHz)) + " Hz";
    if (listeners < 1 || listeners > kMaxListeners)
        return "bench listeners must be within 1.." + std::to_string(kMaxListeners) + ", got " +
               std::to_string(listeners);
    return std::nullopt;
}

int ScenarioConfig::boardCount() const
{
    switch (kind) {
    case ScenarioKind::Sweep:
        return 2;
    case ScenarioKind::BenchLoad:
        return bench.agents + bench.listeners;
    case ScenarioKind::PaperAgents:
        break;
    }
    return agents;
}

std::uint16_t ScenarioConfig::defaultBoard() const
{
    return listenerBoard();
}

std::uint16_t ScenarioConfig::listenerBoard() const
{
    switch (kind) {
    case ScenarioKind::Sweep:
        return 1;
    case ScenarioKind::BenchLoad:
        return static_cast<std::uint16_t>(bench.agents + 1);
    case ScenarioKind::PaperAgents:
        break;
    }
    return static_cast<std::uint16_t>(agents);
}

std::vector<std::uint16_t> ScenarioConfig::listenerBoards() const
{
    std::vector<std::uint16_t> ids;
    for (int id = 1; id <= boardCount(); ++id) {
        if (!transmits(static_cast<std::uint16_t>(id)))
            ids.push_back(static_cast<std::uint16_t>(id));
    }
    return ids;
}

bool ScenarioConfig::transmits(std::uint16_t boardId) const
{
    if (kind == ScenarioKind::BenchLoad)
        return boardId >= 1 && boardId <= bench.agents;
    return boardId >= 1 && boardId <= boardCount() && boardId != listenerBoard();
}

std::optional<std::string> ScenarioConfig::problem() const
{
    if (kind == ScenarioKind::PaperAgents && (agents < 2 || agents > kMaxAgents))
        return "agents must be within 2.." + std::to_string(kMaxAgents) + ", got " + std::to_string(agents);
    if (array == ArrayKind::Custom)
        return std::string("the simulated boards carry an rta or orthogonal array");
    if (kind == ScenarioKind::Sweep)
        return sweep.problem();
    if (kind == ScenarioKind::BenchLoad)
        return bench.problem();
    return std::nullopt;
}

} // namespace reloki::sim
