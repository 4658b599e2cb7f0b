// reloki: the command-line tool. Dispatches to one subcommand.
#include "CliCommon.h"
#include "Commands.h"

#include <QCoreApplication>
#include <QStringList>

#include <cstdio>
#include <iostream>
#include <utility>

namespace {

const char kUsage[] =
    "usage: reloki <command> [options]\n"
    "\n"
    "commands:\n"
    "  accuracy        the bearing estimators on simulated readings beside the Cramer-Rao bound\n"
    "  bench           the station's hot paths measured headless, beside their budgets\n"
    "  bridge          serve the boards (or the simulated ones) live to Foxglove over WebSocket\n"
    "  calibrate       per-pair bias and range-offset calibration at known poses (sweep or fixed)\n"
    "  config          read, write, apply and compare a board's parameters (get, set, apply, diff)\n"
    "  conform         check a board against the numbered requirements of docs/protocol.md\n"
    "  correction      learn a sweep's direction-dependent correction table (correction learn)\n"
    "  covmap          the covariance map of a recorded sweep, one CSV row per cell\n"
    "  covmap-compare  two sweeps' maps compared cell by cell (green, yellow, red)\n"
    "  estimate        bearing and position from per-antenna phases and a range (CSV in, CSV out)\n"
    "  export          a session recording's estimates, measurements or sweep readings as CSV\n"
    "  info            what a session recording holds (boards, duration, frames, estimates, markers)\n"
    "  monitor         connect to a board and print its link statistics\n"
    "  record          record boards (or the simulated ones) to a session file\n"
    "  replay          run a session recording through the station's pipeline; its re-estimates as CSV\n"
    "  sim             serve a simulated board on a pseudo-terminal (sim --pty)\n"
    "  swarm           place every board in one board's frame from their mutual estimates (simulated or recorded)\n"
    "  sweep           run the simulator's pan/tilt sweep as fast as possible into a session file\n"
    "  track           track the simulated paper scenario's neighbours and measure the filter against the truth\n"
    "\n"
    "Run 'reloki <command> --help' for the options of one command.\n";

/// Each command's entry point, `arguments` starting with its name.
const std::pair<const char *, int (*)(const QStringList &)> kCommands[] = {
    {"accuracy", reloki::cli::runAccuracyCommand},
    {"bench", reloki::cli::runBenchCommand},
    {"bridge", reloki::cli::runBridgeCommand},
    {"calibrate", reloki::cli::runCalibrateCommand},
    {"config", reloki::cli::runConfigCommand},
    {"conform", reloki::cli::runConformCommand},
    {"correction", reloki::cli::runCorrectionCommand},
    {"covmap", reloki::cli::runCovmapCommand},
    {"covmap-compare", reloki::cli::runCovmapCompareCommand},
    {"estimate", reloki::cli::runEstimateCommand},
    {"export", reloki::cli::runExportCommand},
    {"info", reloki::cli::runInfoCommand},
    {"monitor", reloki::cli::runMonitorCommand},
    {"record", reloki::cli::runRecordCommand},
    {"replay", reloki::cli::runReplayCommand},
    {"sim", reloki::cli::runSimCommand},
    {"swarm", reloki::cli::runSwarmCommand},
    {"sweep", reloki::cli::runSweepCommand},
    {"track", reloki::cli::runTrackCommand},
};

} // namespace

int main(int argc, char **argv)
{
    std::ios::sync_with_stdio(false);
    QCoreApplication app(argc, argv);
    QCoreApplication::setApplicationName(QStringLiteral("reloki"));
    QCoreApplication::setApplicationVersion(QStringLiteral(RELOKI_VERSION));

    QStringList arguments = QCoreApplication::arguments();
    arguments.removeFirst(); // program name
    if (arguments.isEmpty()) {
        std::fputs(kUsage, stderr);
        return reloki::cli::ExitUsageError;
    }
    const QString command = arguments.first();
    if (command == QLatin1String("--help") || command == QLatin1String("-h") || command == QLatin1String("help")) {
        std::fputs(kUsage, stdout);
        return reloki::cli::ExitOk;
    }
    if (command == QLatin1String("--version")) {
        std::printf("reloki %s\n", RELOKI_VERSION);
        return reloki::cli::ExitOk;
    }
    for (const auto &[name, run] : kCommands) {
        if (command == QLatin1String(name))
            return run(arguments);
    }
    std::fprintf(stderr, "reloki: unknown command '%s'\n\n%s", command.toLocal8Bit().constData(), kUsage);
    return reloki::cli::ExitUsageError;
}
