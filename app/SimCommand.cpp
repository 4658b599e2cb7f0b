#include "SimCommand.h"

#include "CliCommon.h"
#include "PtySim.h"

#include <QCommandLineParser>

#include <atomic>
#include <cstdio>
#include <iostream>
#include <optional>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("sim");

struct Range3 {
    double lo, hi, step;
};

std::optional<Range3> parseRange(const QString &text)
{
    const QStringList parts = text.split(QLatin1Char(':'));
    if (parts.size() != 3)
        return std::nullopt;
    const std::optional<double> lo = parseFiniteNumber(parts[0]);
    const std::optional<double> hi = parseFiniteNumber(parts[1]);
    const std::optional<double> step = parseFiniteNumber(parts[2]);
    if (!lo || !hi || !step)
        return std::nullopt;
    return Range3{*lo, *hi, *step};
}

Result<sim::PtySimSettings> parseOptions(const QStringList &arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Serve one simulated ReLoki board on a pseudo-terminal. Prints 'PTY <path>' first. Times are simulated "
        "seconds (wall seconds times --speed)."));
    const QCommandLineOption ptyOption(QStringLiteral("pty"), QStringLiteral("Serve the board on a pseudo-terminal (required)."));
    const QCommandLineOption scenarioOption(QStringLiteral("scenario"),
                                            QStringLiteral("paper-3agents (default) or sweep."),
                                            QStringLiteral("paper-3agents|sweep"), QStringLiteral("paper-3agents"));
    const QCommandLineOption agentsOption(QStringLiteral("agents"),
                                          QStringLiteral("Boards in the paper scenario, the static receiver included (default 3)."),
                                          QStringLiteral("N"), QStringLiteral("3"));
    const QCommandLineOption arrayOption(QStringLiteral("array"), QStringLiteral("The boards' antenna array (default rta)."),
                                         QStringLiteral("rta|orthogonal"), QStringLiteral("rta"));
    const QCommandLineOption boardOption(QStringLiteral("board"),
                                         QStringLiteral("Board to serve (default: the static receiver, N in the paper "
                                                        "scenario, 1 on the sweep rig)."),
                                         QStringLiteral("ID"));
    const QCommandLineOption seedOption(QStringLiteral("seed"), QStringLiteral("Seed of the whole simulation (default 1)."),
                                        QStringLiteral("N"), QStringLiteral("1"));
    const QCommandLineOption durationOption(QStringLiteral("duration"),
                                            QStringLiteral("Stop after S simulated seconds (default: until SIGINT/SIGTERM)."),
                                            QStringLiteral("S"));
    const QCommandLineOption speedOption(QStringLiteral("speed"), QStringLiteral("Simulated seconds per second (default 1)."),
                                         QStringLiteral("X"), QStringLiteral("1"));
    const QCommandLineOption garbageOption(QStringLiteral("garbage-rate"),
                                           QStringLiteral("Share of the bytes sent that are random garbage bursts."),
                                           QStringLiteral("R"), QStringLiteral("0"));
    const QCommandLineOption bitflipOption(QStringLiteral("bitflip-rate"),
                                           QStringLiteral("Probability that any one bit sent is flipped."), QStringLiteral("R"),
                                           QStringLiteral("0"));
    const QCommandLineOption dropOption(QStringLiteral("drop-rate"), QStringLiteral("Share of frames never sent."),
                                        QStringLiteral("R"), QStringLiteral("0"));
    const QCommandLineOption rebootOption(QStringLiteral("reboot-every"), QStringLiteral("Watchdog reset every S seconds."),
                                          QStringLiteral("S"));
    const QCommandLineOption unplugEveryOption(QStringLiteral("unplug-every"),
                                               QStringLiteral("Unplug the port every S seconds (with --unplug-for)."),
                                               QStringLiteral("S"));
    const QCommandLineOption unplugForOption(QStringLiteral("unplug-for"),
                                             QStringLiteral("Keep it unplugged S seconds; it comes back as a new tty."),
                                             QStringLiteral("S"));
    const QCommandLineOption stallAfterOption(QStringLiteral("stall-after"),
                                              QStringLiteral("Stop reading host writes after S seconds."), QStringLiteral("S"));
    const QCommandLineOption stallForOption(QStringLiteral("stall-for"),
                                            QStringLiteral("Resume reading after S seconds of stall (default: never)."),
                                            QStringLiteral("S"));
    const QCommandLineOption linkOption(QStringLiteral("link"),
                                        QStringLiteral("Keep a symlink at PATH to the current pseudo-terminal."),
                                        QStringLiteral("PATH"));
    const QCommandLineOption readingsOption(QStringLiteral("readings"),
                                            QStringLiteral("Sweep: readings per cell (default 50)."), QStringLiteral("N"));
    const QCommandLineOption panOption(QStringLiteral("pan"), QStringLiteral("Sweep: pan grid in deg (default -180:180:15)."),
                                       QStringLiteral("MIN:MAX:STEP"));
    const QCommandLineOption tiltOption(QStringLiteral("tilt"), QStringLiteral("Sweep: tilt grid in deg (default -90:90:15)."),
                                        QStringLiteral("MIN:MAX:STEP"));
    const QCommandLineOption rangeOption(QStringLiteral("range"),
                                         QStringLiteral("Sweep: range grid in m (default 1.5:7.5:1)."), QStringLiteral("MIN:MAX:STEP"));
    parser.addOptions({ptyOption, scenarioOption, agentsOption, arrayOption, boardOption, seedOption, durationOption,
                       speedOption, garbageOption, bitflipOption, dropOption, rebootOption, unplugEveryOption,
                       unplugForOption, stallAfterOption, stallForOption, linkOption, readingsOption, panOption,
                       tiltOption, rangeOption});
    const QCommandLineOption helpOption = parser.addHelpOption();

    if (!parser.parse(arguments))
        return Error{parser.errorText().toStdString()};
    if (parser.isSet(helpOption)) {
        std::cout << commandHelp(parser, kCommand).toStdString();
        return Error{}; // empty message: help was printed
    }
    if (!parser.positionalArguments().isEmpty())
        return Error{"unexpected argument '" + parser.positionalArguments().first().toStdString() + "'"};
    if (!parser.isSet(ptyOption))
        return Error{"--pty is required (the in-process simulator runs inside reloki-station)"};

    sim::PtySimSettings settings;
    sim::ScenarioConfig &scenario = settings.scenario;

    const QString scenarioName = parser.value(scenarioOption).trimmed();
    const std::optional<sim::ScenarioKind> kind = sim::scenarioFromName(scenarioName.toStdString());
    if (!kind)
        return Error{"--scenario must be paper-3agents or sweep, got '" + scenarioName.toStdString() + "'"};
    scenario.kind = *kind;

    if (parser.isSet(agentsOption)) {
        if (scenario.kind != sim::ScenarioKind::PaperAgents)
            return Error{std::string("--agents applies to the paper-3agents scenario only (a sweep has one rig and one source)")};
        bool ok = false;
        const int agents = parser.value(agentsOption).trimmed().toInt(&ok);
        if (!ok || agents < 2 || agents > sim::ScenarioConfig::kMaxAgents)
            return Error{"--agents must be a whole number within 2.." + std::to_string(sim::ScenarioConfig::kMaxAgents) +
                         ", got '" + parser.value(agentsOption).toStdString() + "'"};
        scenario.agents = agents;
    }

    const QString array = parser.value(arrayOption).trimmed();
    if (array == QLatin1String("rta"))
        scenario.array = ArrayKind::Rta;
    else if (array == QLatin1String("orthogonal"))
        scenario.array = ArrayKind::Orthogonal;
    else
        return Error{"--array must be rta or orthogonal, got '" + array.toStdString() + "'"};

    bool seedOk = false;
    scenario.seed = parser.value(seedOption).trimmed().toULongLong(&seedOk);
    if (!seedOk)
        return Error{"--seed must be a whole number >= 0, got '" + parser.value(seedOption).toStdString() + "'"};

    const bool sweep = scenario.kind == sim::ScenarioKind::Sweep;
    for (const QCommandLineOption *option : {&readingsOption, &panOption, &tiltOption, &rangeOption}) {
        if (parser.isSet(*option) && !sweep)
            return Error{"--" + option->names().first().toStdString() + " applies to the sweep scenario only"};
    }
    if (parser.isSet(readingsOption)) {
        bool ok = false;
        scenario.sweep.readingsPerCell = parser.value(readingsOption).trimmed().toInt(&ok);
        if (!ok || scenario.sweep.readingsPerCell < 1 || scenario.sweep.readingsPerCell > 65535)
            return Error{"--readings must be a whole number within 1..65535, got '" +
                         parser.value(readingsOption).toStdString() + "'"};
    }
    auto grid = [&](const QCommandLineOption &option, double &lo, double &hi, double &step) -> std::optional<std::string> {
        if (!parser.isSet(option))
            return std::nullopt;
        const std::optional<Range3> range = parseRange(parser.value(option));
        if (!range || !(range->step > 0.0) || range->hi < range->lo)
            return "--" + option.names().first().toStdString() + " takes MIN:MAX:STEP with MIN <= MAX and STEP > 0, got '" +
                   parser.value(option).toStdString() + "'";
        lo = range->lo;
        hi = range->hi;
        step = range->step;
        return std::nullopt;
    };
    sim::SweepGrid &g = scenario.sweep;
    if (auto e = grid(panOption, g.panMinDeg, g.panMaxDeg, g.panStepDeg))
        return Error{*e};
    if (auto e = grid(tiltOption, g.tiltMinDeg, g.tiltMaxDeg, g.tiltStepDeg))
        return Error{*e};
    if (g.tiltMinDeg < -90.0 || g.tiltMaxDeg > 90.0)
        return Error{std::string("--tilt must stay within -90..90 deg")};
    if (auto e = grid(rangeOption, g.rangeMinM, g.rangeMaxM, g.rangeStepM))
        return Error{*e};
    if (g.rangeMinM <= 0.0)
        return Error{std::string("--range must be positive")};
    if (const std::optional<std::string> problem = scenario.problem())
        return Error{*problem};

    settings.boardId = scenario.defaultBoard();
    if (parser.isSet(boardOption)) {
        bool ok = false;
        const int board = parser.value(boardOption).trimmed().toInt(&ok);
        if (!ok || board < 1 || board > scenario.boardCount())
            return Error{"--board must be within 1.." + std::to_string(scenario.boardCount()) + " for this scenario, got '" +
                         parser.value(boardOption).toStdString() + "'"};
        settings.boardId = static_cast<std::uint16_t>(board);
    }

    // Every number-valued option: finite, and positive or non-negative.
    struct NumberOption {
        const QCommandLineOption *option;
        double *target;
        bool positive;
    };
    sim::FaultConfig &faults = settings.faults;
    for (const NumberOption &n : {NumberOption{&durationOption, &settings.durationS, true},
                                  NumberOption{&speedOption, &settings.speed, true},
                                  NumberOption{&garbageOption, &faults.garbageRate, false},
                                  NumberOption{&bitflipOption, &faults.bitflipRate, false},
                                  NumberOption{&dropOption, &faults.dropRate, false},
                                  NumberOption{&rebootOption, &faults.rebootEveryS, true},
                                  NumberOption{&unplugEveryOption, &faults.unplugEveryS, true},
                                  NumberOption{&unplugForOption, &faults.unplugForS, true},
                                  NumberOption{&stallAfterOption, &faults.stallAfterS, true},
                                  NumberOption{&stallForOption, &faults.stallForS, true}}) {
        if (!parser.isSet(*n.option) && n.option != &speedOption)
            continue;
        const std::string name = "--" + n.option->names().first().toStdString();
        const std::optional<double> value = parseFiniteNumber(parser.value(*n.option));
        if (!value || (n.positive ? !(*value > 0.0) : *value < 0.0))
            return Error{name + " must be a " + (n.positive ? "positive" : "non-negative") + " number, got '" +
                         parser.value(*n.option).toStdString() + "'"};
        *n.target = *value;
    }
    if (settings.speed > 1000.0)
        return Error{"--speed must be at most 1000, got '" + parser.value(speedOption).toStdString() + "'"};
    if (const std::optional<std::string> problem = faults.problem())
        return Error{*problem};

    if (parser.isSet(linkOption)) {
        settings.linkPath = parser.value(linkOption).toStdString();
        if (settings.linkPath.empty())
            return Error{std::string("--link needs a path")};
    }
    return settings;
}

} // namespace

int runSimCommand(const QStringList &arguments)
{
    Result<sim::PtySimSettings> parsed = parseOptions(arguments);
    if (!parsed) {
        if (parsed.error().empty())
            return ExitOk; // --help
        printError(kCommand, QString::fromStdString(parsed.error()));
        return ExitUsageError;
    }
    sim::PtySimSettings settings = std::move(parsed).value();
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
    printError(kCommand,
               QStringLiteral("served board %1 for %2 s: %3 frames (%4 RPP reports), %5 bytes written, %6 bytes dropped "
                              "(host not reading), %7 bytes discarded unread, %8 host bytes read, %9 unplugs")
                   .arg(board.boardId())
                   .arg(static_cast<double>(board.simTimeUs()) / 1e6, 0, 'f', 1)
                   .arg(frames)
                   .arg(board.framesSent()[static_cast<std::uint8_t>(proto::MessageType::RppReport)])
                   .arg(stats.bytesWritten)
                   .arg(stats.bytesDropped)
                   .arg(stats.bytesDiscardedUnread)
                   .arg(stats.hostBytesRead)
                   .arg(stats.unplugs));
    return ExitOk;
}

} // namespace reloki::cli
