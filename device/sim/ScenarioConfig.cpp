#include "ScenarioConfig.h"

#include "Angles.h"

#include <cmath>

namespace reloki::sim {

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

std::uint16_t ScenarioConfig::defaultBoard() const { return listenerBoard(); }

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

std::uint16_t ScenarioConfig::hardwareId(std::uint16_t boardId) const
{
    if (kind == ScenarioKind::Sweep && rigHardwareOf && boardId == listenerBoard())
        return *rigHardwareOf;
    return boardId;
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

std::vector<std::uint16_t> ScenarioConfig::stationBoards() const
{
    if (kind == ScenarioKind::BenchLoad)
        return listenerBoards();
    const std::uint16_t receiver = defaultBoard();
    std::vector<std::uint16_t> ids{receiver};
    for (int id = 1; id <= boardCount(); ++id) {
        if (id != receiver)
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
    if (rigHardwareOf && kind != ScenarioKind::Sweep)
        return std::string("the rig's hardware applies to the sweep scenario only");
    if (rigHardwareOf && (*rigHardwareOf < 1 || *rigHardwareOf > kMaxAgents))
        return "the rig's hardware must be that of a board within 1.." + std::to_string(kMaxAgents) + ", got " +
               std::to_string(*rigHardwareOf);
    if (kind == ScenarioKind::Sweep)
        return sweep.problem();
    if (kind == ScenarioKind::BenchLoad)
        return bench.problem();
    return std::nullopt;
}

} // namespace reloki::sim
