#include "SimCommand.h"

#include "CliCommon.h"
#include "PtySim.h"
#include "SimOptions.h"

#include <QCommandLineParser>

#include <atomic>
#include <cstdio>
#include <optional>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("sim");

/// Nullopt to go on; else the exit code, the problem already reported.
std::optional<int> parseOptions(const QStringList &arguments, sim::PtySimSettings &settings)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Serve one simulated ReLoki board on a pseudo-terminal. Prints 'PTY <path>' first. Times are simulated "
        "seconds (wall seconds times --speed)."));
    const QCommandLineOption ptyOption(QStringLiteral("pty"),
                                       QStringLiteral("Serve the board on a pseudo-terminal (required)."));
    const QCommandLineOption boardOption(QStringLiteral("board"),
                                         QStringLiteral("Board to serve (default: the static receiver, N in the paper "
                                                        "scenario, 1 on the sweep rig)."),
                                         QStringLiteral("ID"));
    const QCommandLineOption durationOption(
        QStringLiteral("duration"), QStringLiteral("Stop after S simulated seconds (default: until SIGINT/SIGTERM)."),
        QStringLiteral("S"));
    const QCommandLineOption speedOption(QStringLiteral("speed"),
                                         QStringLiteral("Simulated seconds per second (default 1)."),
                                         QStringLiteral("X"), QStringLiteral("1"));
    const QCommandLineOption linkOption(QStringLiteral("link"),
                                        QStringLiteral("Keep a symlink at PATH to the current pseudo-terminal."),
                                        QStringLiteral("PATH"));
    parser.addOptions({ptyOption, boardOption, durationOption, speedOption, linkOption});
    const SimOptions simOptions;
    simOptions.addTo(parser);
    simOptions.addMisbehaviourOptionTo(parser);
    if (const std::optional<int> code = parseOptionsOnly(parser, arguments, kCommand))
        return *code;
    if (!parser.isSet(ptyOption))
        return usageError(kCommand,
                          QStringLiteral("--pty is required (the in-process simulator runs inside reloki-station)"));

    Result<sim::ScenarioConfig> parsedScenario = simOptions.scenario(parser);
    if (!parsedScenario)
        return usageError(kCommand, parsedScenario.error());
    settings.scenario = std::move(parsedScenario).value();
    const sim::ScenarioConfig &scenario = settings.scenario;

    settings.boardId = scenario.defaultBoard();
    if (parser.isSet(boardOption)) {
        bool ok = false;
        const int board = parser.value(boardOption).trimmed().toInt(&ok);
        if (!ok || board < 1 || board > scenario.boardCount())
            return usageError(kCommand, "--board must be within 1.." + std::to_string(scenario.boardCount()) +
                                            " for this scenario, got '" + parser.value(boardOption).toStdString() +
                                            "'");
        settings.boardId = static_cast<std::uint16_t>(board);
    }

    if (parser.isSet(durationOption)) {
        const Result<double> duration = readNumberOption(parser, durationOption, true);
        if (!duration)
            return usageError(kCommand, duration.error());
        settings.durationS = *duration;
    }
    const Result<double> speed = readNumberOption(parser, speedOption, true);
    if (!speed)
        return usageError(kCommand, speed.error());
    settings.speed = *speed;
    if (settings.speed > 1000.0)
        return usageError(kCommand,
                          "--speed must be at most 1000, got '" + parser.value(speedOption).toStdString() + "'");
    Result<sim::FaultConfig> faults = simOptions.faults(parser);
    if (!faults)
        return usageError(kCommand, faults.error());
    settings.faults = std::move(faults).value();
    Result<std::vector<sim::Misbehaviour>> misbehaviours = simOptions.misbehaviours(parser);
    if (!misbehaviours)
        return usageError(kCommand, misbehaviours.error());
    settings.misbehaviours = std::move(misbehaviours).value();

    if (parser.isSet(linkOption)) {
        settings.linkPath = parser.value(linkOption).toStdString();
        if (settings.linkPath.empty())
            return usageError(kCommand, QStringLiteral("--link needs a path"));
    }
    return std::nullopt;
}

} // namespace

int runSimCommand(const QStringList &arguments)
{
    sim::PtySimSettings settings;
    if (const std::optional<int> code = parseOptions(arguments, settings))
        return *code;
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
    std::uint64_t frames = 0;
    for (const std::uint64_t n : board.framesSent())
        frames += n;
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

} // namespace reloki::cli
