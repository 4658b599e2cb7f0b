#pragma once

#include "CommandOptions.h"
#include "FaultInjector.h"
#include "Result.h"
#include "ScenarioConfig.h"
#include "SimulatedBoard.h"

#include <QCommandLineOption>
#include <QCommandLineParser>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace reloki::cli {

/// The options that describe a simulated world and its faults, shared by
/// every command that runs the simulator (`reloki sim --pty`, `reloki record
/// --simulate`): --scenario, --agents, --array, --seed, --board-seed, the sweep grid
/// and rig (--readings, --pan, --tilt, --range, --rig-board) and the fault options
/// (--garbage-rate, --bitflip-rate, --drop-rate, --host-drop-rate, --reboot-every,
/// --unplug-every, --unplug-for, --stall-after, --stall-for).
class SimOptions {
public:
    SimOptions();

    /// --seed, --agents and --array as these options describe them, for a command
    /// that passes them on to the scenario (`reloki sweep`, `reloki track`).
    static QCommandLineOption seedOption();
    static QCommandLineOption agentsOption();
    static QCommandLineOption arrayOption();

    void addTo(QCommandLineParser &parser) const;
    /// The name of the first of these options given ("--seed"), if any.
    std::optional<std::string> firstGiven(const QCommandLineParser &parser) const;
    /// The scenario the options describe; the error names the option.
    Result<sim::ScenarioConfig> scenario(const QCommandLineParser &parser) const;
    /// The scenario these options ("--scenario=sweep", ...) describe, read
    /// as `reloki sim` reads them, for a command that passes its own on.
    static Result<sim::ScenarioConfig> scenarioOf(const QStringList &options);
    /// The faults the options ask for; the error names the option.
    Result<sim::FaultConfig> faults(const QCommandLineParser &parser) const;

    /// --misbehave NAME (repeatable): a board breaking the protocol on
    /// purpose. Only `reloki sim --pty` serves one, so it is added apart.
    void addMisbehaviourOptionTo(QCommandLineParser &parser) const;
    /// The misbehaviours asked for; an unknown name's error lists the names.
    Result<std::vector<sim::Misbehaviour>> misbehaviours(const QCommandLineParser &parser) const;

private:
    /// Every option, in the order help lists them.
    std::array<const QCommandLineOption *, 19> all() const;

    QCommandLineOption m_scenario;
    QCommandLineOption m_agents;
    QCommandLineOption m_array;
    QCommandLineOption m_seed;
    QCommandLineOption m_boardSeed;
    QCommandLineOption m_readings;
    QCommandLineOption m_pan;
    QCommandLineOption m_tilt;
    QCommandLineOption m_range;
    QCommandLineOption m_rigBoard;
    QCommandLineOption m_garbageRate;
    QCommandLineOption m_bitflipRate;
    QCommandLineOption m_dropRate;
    QCommandLineOption m_hostDropRate;
    QCommandLineOption m_rebootEvery;
    QCommandLineOption m_unplugEvery;
    QCommandLineOption m_unplugFor;
    QCommandLineOption m_stallAfter;
    QCommandLineOption m_stallFor;
    QCommandLineOption m_misbehave;
};

/// Adds the simulator's options (SimOptions::addTo; with `misbehaviour`,
/// --misbehave too) to a command's table, read by `read(simOptions, parser,
/// settings)`.
template <class Settings, class Read>
void addSimOptions(CommandOptions<Settings> &options, Read read, bool misbehaviour = false)
{
    const auto simOptions = std::make_shared<const SimOptions>();
    options.addGroup(
        [simOptions, misbehaviour](QCommandLineParser &parser) {
            simOptions->addTo(parser);
            if (misbehaviour)
                simOptions->addMisbehaviourOptionTo(parser);
        },
        [simOptions, read](const QCommandLineParser &parser, Settings &settings) {
            return read(*simOptions, parser, settings);
        });
}

} // namespace reloki::cli
