#pragma once

#include "CommandOptions.h"
#include "Link.h"
#include "SimLink.h"
#include "SimOptions.h"

#include <QCommandLineParser>
#include <QStringList>

#include <memory>
#include <optional>
#include <vector>

namespace reloki::cli {

/// The boards a command runs live: boards on serial ports, or the
/// in-process simulated boards of a scenario (`reloki record`, `reloki bridge`).
struct BoardSources {
    QStringList ports;
    bool simulate = false;
    std::optional<sim::SimLinkSettings> simulation; ///< set with --simulate
};

/// A link per board: each port's, or each simulated board of the scenario
/// (the receiver first, as the station shows them).
std::vector<std::unique_ptr<Link>> boardLinks(const BoardSources &sources);

/// Adds --port PORT... | --simulate (`simulateHelp` describes it) to a
/// command's table, read into `settings.boards`.
template <class Settings>
void addBoardChoice(CommandOptions<Settings> &options, const QString &simulateHelp)
{
    const QCommandLineOption port =
        makeOption("port", QStringLiteral("Serial port of a board (repeat the option for several boards)."), "PORT");
    const QCommandLineOption simulate = simulateOption(simulateHelp);
    options.add({port, simulate}, [port, simulate](const QCommandLineParser &parser, Settings &settings) {
        settings.boards.ports = parser.values(port);
        settings.boards.simulate = parser.isSet(simulate);
        if (settings.boards.simulate == !settings.boards.ports.isEmpty())
            return refuse(QStringLiteral("give either --port PORT (one or more) or --simulate"));
        for (const QString &name : settings.boards.ports) {
            if (name.trimmed().isEmpty())
                return refuse(QStringLiteral("--port needs a port name"));
        }
        return OptionCheck();
    });
}

/// Adds the simulator's options (after addBoardChoice, whose --simulate
/// they need) to a command's table, read into `settings.boards.simulation`.
template <class Settings>
void addBoardSimulation(CommandOptions<Settings> &options)
{
    addSimOptions(
        options, [](const SimOptions &simOptions, const QCommandLineParser &parser, Settings &settings) -> OptionCheck {
            if (!settings.boards.simulate) {
                if (const std::optional<std::string> given = simOptions.firstGiven(parser))
                    return refuse(QString::fromStdString(*given) + QStringLiteral(" applies to --simulate only"));
                return std::nullopt;
            }
            Result<sim::ScenarioConfig> scenario = simOptions.scenario(parser);
            if (!scenario)
                return refuse(scenario.error());
            Result<sim::FaultConfig> faults = simOptions.faults(parser);
            if (!faults)
                return refuse(faults.error());
            settings.boards.simulation = sim::SimLinkSettings{};
            settings.boards.simulation->scenario = std::move(scenario).value();
            settings.boards.simulation->faults = std::move(faults).value();
            return std::nullopt;
        });
}

} // namespace reloki::cli
