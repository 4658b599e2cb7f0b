#include "Commands.h"

#include "CliCommon.h"
#include "CommandOptions.h"
#include "PtySim.h"
#include "SimOptions.h"

#include <QCommandLineParser>

#include <atomic>
#include <numeric>
#include <cstdio>
#include <optional>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("sim");

CommandOptions<sim::PtySimSettings> simCommandOptions()
{
    const QCommandLineOption pty =
        makeOption("pty", QStringLiteral("Serve the board on a pseudo-terminal (required)."));
    const QCommandLineOption board = makeOption(
        "board",
        QStringLiteral("Board to serve (default: the static receiver, N in the paper scenario, 1 on the sweep rig)."),
        "ID");
    const QCommandLineOption duration =
        makeOption("duration", QStringLiteral("Stop after S simulated seconds (default: until SIGINT/SIGTERM)."), "S");
    const QCommandLineOption speed =
        makeOption("speed", QStringLiteral("Simulated seconds per second (default 1)."), "X", QStringLiteral("1"));
    const QCommandLineOption link =
        makeOption("link", QStringLiteral("Keep a symlink at PATH to the current pseudo-terminal."), "PATH");

    CommandOptions<sim::PtySimSettings> options(
        kCommand, QStringLiteral("Serve one simulated ReLoki board on a pseudo-terminal. Prints 'PTY <path>' first. "
                                 "Times are simulated seconds (wall seconds times --speed)."));
    options.add(pty, [pty](const QCommandLineParser &parser, sim::PtySimSettings &) -> OptionCheck {
        if (!parser.isSet(pty))
            return refuse(QStringLiteral("--pty is required (the in-process simulator runs inside reloki-station)"));
        return std::nullopt;
    });
    // The board is checked against the scenario, read with the simulator's options below.
    options.add({board, duration, speed, link});
    addSimOptions(
        options,
        [](const SimOptions &simOptions, const QCommandLineParser &parser,
           sim::PtySimSettings &settings) -> OptionCheck {
            Result<sim::ScenarioConfig> scenario = simOptions.scenario(parser);
            if (!scenario)
                return refuse(scenario.error());
            settings.scenario = std::move(scenario).value();
            Result<sim::FaultConfig> faults = simOptions.faults(parser);
            if (!faults)
                return refuse(faults.error());
            settings.faults = std::move(faults).value();
            Result<std::vector<sim::Misbehaviour>> misbehaviours = simOptions.misbehaviours(parser);
            if (!misbehaviours)
                return refuse(misbehaviours.error());
            settings.misbehaviours = std::move(misbehaviours).value();
            return std::nullopt;
        },
        true);
    options.check([board](const QCommandLineParser &parser, sim::PtySimSettings &settings) -> OptionCheck {
        const sim::ScenarioConfig &scenario = settings.scenario;
        settings.boardId = scenario.defaultBoard();
        if (!parser.isSet(board))
            return std::nullopt;
        bool ok = false;
        const int id = parser.value(board).trimmed().toInt(&ok);
        if (!ok || id < 1 || id > scenario.boardCount())
            return refuse("--board must be within 1.." + std::to_string(scenario.boardCount()) +
                          " for this scenario, got '" + parser.value(board).toStdString() + "'");
        settings.boardId = static_cast<std::uint16_t>(id);
        return std::nullopt;
    });
    options.check([duration](const QCommandLineParser &parser, sim::PtySimSettings &settings) -> OptionCheck {
        if (!parser.isSet(duration))
            return std::nullopt;
        return readNumber<sim::PtySimSettings>(
            duration, true, [](sim::PtySimSettings &s) -> double & { return s.durationS; })(parser, settings);
    });
    options.check(
        readNumber<sim::PtySimSettings>(speed, true, [](sim::PtySimSettings &s) -> double & { return s.speed; }));
    options.check([speed, link](const QCommandLineParser &parser, sim::PtySimSettings &settings) -> OptionCheck {
        if (settings.speed > 1000.0)
            return refuse("--speed must be at most 1000, got '" + parser.value(speed).toStdString() + "'");
        if (parser.isSet(link)) {
            settings.linkPath = parser.value(link).toStdString();
            if (settings.linkPath.empty())
                return refuse(QStringLiteral("--link needs a path"));
        }
        return std::nullopt;
    });
    return options;
}

int servePty(sim::PtySimSettings &settings)
{
    settings.log = [](const std::string &line) { printError(kCommand, QString::fromStdString(line)); };

    const std::atomic<bool> &stopRequested = installStopSignalHandlers();
    sim::PtySim pty(std::move(settings));
    const Result<std::string> path = pty.open();
    if (!path) {
        printError(kCommand, QString::fromStdString(path.error()));
        return ExitUsageError;
    }
    auto announce = [](const std::string &where) {
        std::printf("PTY %s\n", where.c_str());
        std::fflush(stdout);
    };
    announce(*path);

    pty.run(stopRequested, announce);

    const sim::SimulatedBoard &board = pty.board();
    const std::uint64_t frames =
        std::accumulate(board.framesSent().begin(), board.framesSent().end(), std::uint64_t{0});
    const sim::PtySimStats &stats = pty.stats();
    printError(
        kCommand,
        QStringLiteral(
            "served board %1 for %2 s: %3 frames (%4 RPP reports), %5 bytes written, %6 bytes dropped "
            "(host not reading), %7 bytes discarded unread, %8 host bytes read (%9 host frames dropped), %10 unplugs")
            .arg(board.boardId())
            .arg(static_cast<double>(board.simTimeUs()) / 1e6, 0, 'f', 1)
            .arg(frames)
            .arg(board.framesSent()[static_cast<std::uint8_t>(proto::MessageType::RppReport)])
            .arg(stats.bytesWritten)
            .arg(stats.bytesDropped)
            .arg(stats.bytesDiscardedUnread)
            .arg(stats.hostBytesRead)
            .arg(pty.faults().counters().hostFramesDropped)
            .arg(stats.unplugs));
    return ExitOk;
}

} // namespace

int runSimCommand(const QStringList &arguments) { return simCommandOptions().run(arguments, servePty); }

} // namespace reloki::cli
