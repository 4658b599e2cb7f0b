#include "Commands.h"

#include "CliCommon.h"
#include "CommandOptions.h"
#include "ExportCommand.h"
#include "PipelineReplay.h"
#include "SimOptions.h"
#include "SwarmCsv.h"
#include "SwarmEvaluation.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonValue>

#include <algorithm>
#include <cstdio>
#include <optional>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("swarm");

constexpr double kMaxDurationS = 86'400.0;

struct SwarmSettings {
    bool simulate = false;
    sim::SwarmEvaluationSettings evaluation; ///< --simulate: --seed, --agents, --duration
    QString recording;                       ///< else FILE.db
    std::optional<std::uint16_t> reference;
    bool upright = false;
    QString csv;
    bool json = false;
    QStringList inputs;
};

CommandOptions<SwarmSettings> swarmOptions()
{
    CommandOptions<SwarmSettings> options(
        kCommand,
        QStringLiteral("Place every board in the frame of a reference board from all boards' estimates of each other "
                       "(docs/swarm.md): the simulated paper scenario (--simulate, compared with the simulator's "
                       "truth) or a session recording replayed through the station's pipeline. With --json, one JSON "
                       "object on the last line."));
    options.argument(QStringLiteral("FILE.db"), QStringLiteral("The session recording (without --simulate)."));
    const QCommandLineOption simulate =
        simulateOption(QStringLiteral("Run the in-process simulated paper scenario instead of a recording."));
    const QCommandLineOption seed = SimOptions::seedOption();
    const QCommandLineOption agents = SimOptions::agentsOption();
    const QCommandLineOption duration =
        makeOption("duration", QStringLiteral("Simulated seconds (default 60)."), "S", QStringLiteral("60"));
    const QCommandLineOption reference = makeOption(
        "reference",
        QStringLiteral("The board whose frame the poses are in (default: the static receiver, or the recording's "
                       "first board)."),
        "BOARD");
    const QCommandLineOption upright = makeOption(
        "upright", QStringLiteral("Every board is upright (roll and pitch zero, robots on a floor): a constraint."));
    const QCommandLineOption csv = csvOption(QStringLiteral("one row per board per pose update"));
    const QCommandLineOption json =
        jsonOption(QStringLiteral("Also print the figures as one JSON object on the last line."));

    options.add({simulate, seed, agents},
                [simulate, seed, agents](const QCommandLineParser &parser, SwarmSettings &settings) -> OptionCheck {
                    settings.simulate = parser.isSet(simulate);
                    if (!settings.simulate) {
                        if (parser.isSet(seed) || parser.isSet(agents))
                            return refuse(QStringLiteral("--seed and --agents need --simulate"));
                        return readRecordingArgument(parser, settings.recording);
                    }
                    if (!parser.positionalArguments().isEmpty())
                        return refuse(QStringLiteral("--simulate runs the simulator: it takes no FILE.db"));
                    // Read by the simulator's own options: they mean (and are checked) exactly as for `reloki sim`.
                    Result<sim::ScenarioConfig> scenario = SimOptions::scenarioOf(
                        {QStringLiteral("--scenario=paper-3agents"), QStringLiteral("--seed=") + parser.value(seed),
                         QStringLiteral("--agents=") + parser.value(agents)});
                    if (!scenario)
                        return refuse(scenario.error());
                    settings.evaluation.scenario = std::move(scenario).value();
                    return std::nullopt;
                });
    options.add(duration, [duration](const QCommandLineParser &parser, SwarmSettings &settings) -> OptionCheck {
        if (!settings.simulate && parser.isSet(duration))
            return refuse(QStringLiteral("--duration needs --simulate"));
        const Result<double> seconds = readNumberOption(parser, duration, true);
        if (!seconds)
            return refuse(seconds.error());
        if (*seconds > kMaxDurationS)
            return refuse(QStringLiteral("--duration must be at most %1 s, got '%2'")
                              .arg(kMaxDurationS)
                              .arg(parser.value(duration)));
        settings.evaluation.durationS = *seconds;
        return std::nullopt;
    });
    options.add(reference, [reference](const QCommandLineParser &parser, SwarmSettings &settings) -> OptionCheck {
        if (!parser.isSet(reference))
            return std::nullopt;
        bool ok = false;
        const uint id = parser.value(reference).trimmed().toUInt(&ok);
        if (!ok || id == 0 || id > 0xFFFF)
            return refuse(
                QStringLiteral("--reference must be a board id (1..65535), got '%1'").arg(parser.value(reference)));
        settings.reference = static_cast<std::uint16_t>(id);
        return std::nullopt;
    });
    options.add(upright, readFlag(upright, &SwarmSettings::upright));
    options.add(csv, readText(csv, &SwarmSettings::csv));
    options.add(json, readFlag(json, &SwarmSettings::json));
    options.check([](const QCommandLineParser &, SwarmSettings &settings) -> OptionCheck {
        settings.evaluation.referenceBoardId = settings.reference;
        settings.evaluation.upright = settings.upright;
        settings.inputs = {settings.recording};
        return std::nullopt;
    });
    return options;
}

QString boardList(const std::vector<std::uint16_t> &ids)
{
    QStringList names;
    for (std::uint16_t id : ids)
        names << QString::number(id);
    return names.join(QStringLiteral(", "));
}

/// The summary line, on stdout unless the CSV goes there.
void printSummary(const CsvOutput &output, const QString &line)
{
    std::fprintf(output.toStdout() ? stderr : stdout, "%s\n", line.toLocal8Bit().constData());
}

void printJson(const QJsonObject &json)
{
    std::printf("%s\n", QJsonDocument(json).toJson(QJsonDocument::Compact).constData());
}

int runSimulated(const SwarmSettings &settings, CsvOutput &output)
{
    sim::SwarmEvaluation evaluation(settings.evaluation);
    const std::vector<std::uint16_t> &boards = evaluation.boards();
    if (std::find(boards.begin(), boards.end(), evaluation.referenceBoardId()) == boards.end()) {
        printError(kCommand, QStringLiteral("--reference %1: the scenario has no such board (its boards: %2)")
                                 .arg(evaluation.referenceBoardId())
                                 .arg(boardList(boards)));
        return ExitUsageError;
    }
    if (!settings.csv.isEmpty())
        output.writeLine(std::string(kSwarmCsvHeader) + ',' + std::string(kSwarmTruthCsvHeader));
    const std::optional<double> stoppedAtS =
        evaluation.run(installStopSignalHandlers(), [&](const std::vector<sim::SwarmRow> &rows) {
            if (settings.csv.isEmpty())
                return;
            for (const sim::SwarmRow &row : rows)
                output.writeLine(formatSwarmRow(row.pose) + ',' +
                                 formatSwarmTruth(row.truth.positionM, row.truth.orientation));
        });
    if (stoppedAtS) {
        printError(kCommand, QStringLiteral("stopped at %1 of %2 s simulated: nothing compared, nothing written")
                                 .arg(*stoppedAtS, 0, 'f', 1)
                                 .arg(settings.evaluation.durationS));
        return ExitDataError;
    }
    if (const std::optional<QString> problem = settings.csv.isEmpty() ? std::nullopt : output.commit()) {
        printError(kCommand, *problem);
        return ExitDataError;
    }
    const sim::SwarmFigures f = evaluation.figures();
    printSummary(output, QStringLiteral("swarm: paper scenario, seed %1, %2 s simulated, %3 boards in board %4's "
                                        "frame%5: %6 updates; position RMS %7 m (the reference board's own "
                                        "estimates: %8 m, ratio %9); orientation error median %10 deg, p90 %11 deg")
                             .arg(settings.evaluation.scenario.seed)
                             .arg(settings.evaluation.durationS)
                             .arg(f.boards)
                             .arg(f.referenceBoardId)
                             .arg(settings.upright ? QStringLiteral(" (upright)") : QString())
                             .arg(f.updates)
                             .arg(f.positionRmsM, 0, 'f', 3)
                             .arg(f.singleBoardPositionRmsM, 0, 'f', 3)
                             .arg(f.ratio(), 0, 'f', 2)
                             .arg(f.orientationErrorMedianDeg, 0, 'f', 1)
                             .arg(f.orientationErrorP90Deg, 0, 'f', 1));
    if (settings.json)
        printJson({{QStringLiteral("boards"), static_cast<qint64>(f.boards)},
                   {QStringLiteral("reference_board"), f.referenceBoardId},
                   {QStringLiteral("updates"), static_cast<qint64>(f.updates)},
                   {QStringLiteral("position_rms_m"), f.positionRmsM},
                   {QStringLiteral("single_board_position_rms_m"), f.singleBoardPositionRmsM},
                   {QStringLiteral("ratio"), f.ratio()},
                   {QStringLiteral("orientation_error_median_deg"), f.orientationErrorMedianDeg},
                   {QStringLiteral("orientation_error_p90_deg"), f.orientationErrorP90Deg}});
    std::fflush(stdout);
    return ExitOk;
}

/// The end of a recording's replay: what was placed, or why nothing was.
int finishRecorded(const SwarmSettings &settings, const SwarmFeed &feed, std::size_t updates, std::size_t boards,
                   CsvOutput &output)
{
    const std::uint16_t reference = feed.settings().estimator.referenceBoardId;
    if (feed.observations() == 0 || !feed.referenceSeen()) {
        printError(kCommand, feed.observations() == 0
                                 ? QStringLiteral("%1 holds no estimate with a range and a bearing: nothing to "
                                                  "place, nothing written")
                                       .arg(settings.recording)
                                 : QStringLiteral("board %1 neither reported nor was seen by a board in %2: "
                                                  "nothing placed in its frame, nothing written")
                                       .arg(reference)
                                       .arg(settings.recording));
        return ExitDataError;
    }
    if (const std::optional<QString> problem = settings.csv.isEmpty() ? std::nullopt : output.commit()) {
        printError(kCommand, *problem);
        return ExitDataError;
    }
    printSummary(output, QStringLiteral("swarm: %1 estimates of %2 boards in board %3's frame%4: %5 updates")
                             .arg(feed.observations())
                             .arg(boards)
                             .arg(reference)
                             .arg(settings.upright ? QStringLiteral(" (upright)") : QString())
                             .arg(updates));
    if (settings.json)
        printJson({{QStringLiteral("boards"), static_cast<qint64>(boards)},
                   {QStringLiteral("reference_board"), reference},
                   {QStringLiteral("updates"), static_cast<qint64>(updates)}});
    std::fflush(stdout);
    return ExitOk;
}

int runRecorded(const SwarmSettings &settings, CsvOutput &output)
{
    std::unique_ptr<ReplayClock> clock = openReplayClock(settings.recording, kCommand);
    if (!clock)
        return ExitDataError;
    std::vector<std::uint16_t> ids;
    for (const SessionBoard &board : clock->boards()) {
        if (board.boardId)
            ids.push_back(static_cast<std::uint16_t>(*board.boardId));
    }
    if (ids.empty()) {
        printError(kCommand,
                   QStringLiteral("%1 holds no board that said its id: nothing to place").arg(settings.recording));
        return ExitDataError;
    }
    const std::uint16_t reference = settings.reference.value_or(ids.front());
    if (std::find(ids.begin(), ids.end(), reference) == ids.end()) {
        printError(kCommand, QStringLiteral("--reference %1: %2 holds no such board (its boards: %3)")
                                 .arg(reference)
                                 .arg(settings.recording, boardList(ids)));
        return ExitUsageError;
    }
    // The recording's estimates through the pipeline's swarm frame, its poses to the CSV.
    PipelineReplay replay(std::move(clock), installStopSignalHandlers());
    std::size_t updates = 0;
    std::size_t boards = 0;
    QObject::connect(&replay, &PipelineReplay::swarmUpdated, [&](const std::vector<SwarmPose> &poses) {
        ++updates;
        boards = std::max(boards, poses.size());
        if (!settings.csv.isEmpty())
            for (const SwarmPose &pose : poses)
                output.writeLine(formatSwarmRow(pose));
    });
    QObject::connect(&replay, &PipelineReplay::boardProblem,
                     [](const QString &message) { printError(kCommand, message); });
    QObject::connect(&replay, &PipelineReplay::finished,
                     [&] { exitEventLoop(finishRecorded(settings, *replay.swarm(), updates, boards, output)); });
    QObject::connect(&replay, &PipelineReplay::failed, [](const QString &message) {
        printError(kCommand, message);
        exitEventLoop(ExitDataError);
    });
    PipelineReplayOptions options;
    options.swarm = SwarmFeedSettings{.estimator = {.referenceBoardId = reference, .upright = settings.upright}};
    if (const std::optional<BoardRefusal> refusal = replay.addBoards(options)) {
        printError(kCommand,
                   QStringLiteral("the station cannot estimate %1: %2").arg(refusal->board, refusal->problem));
        return ExitDataError;
    }
    if (!settings.csv.isEmpty())
        output.writeLine(kSwarmCsvHeader);
    replay.play();
    return QCoreApplication::exec();
}

int runSwarm(const SwarmSettings &settings)
{
    CsvOutput output;
    if (!settings.csv.isEmpty()) {
        if (const std::optional<int> code =
                output.open(kCommand, QStringLiteral("--csv"), settings.csv, settings.inputs))
            return *code;
    }
    return settings.simulate ? runSimulated(settings, output) : runRecorded(settings, output);
}

} // namespace

int runSwarmCommand(const QStringList &arguments) { return swarmOptions().run(arguments, runSwarm); }

} // namespace reloki::cli
