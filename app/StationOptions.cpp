#include "StationOptions.h"

#include "CliCommon.h"
#include "ScenarioConfig.h"

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QFileInfo>

namespace reloki {

namespace {

// Long enough for any scripted session, short enough that a typo such as a
// value in milliseconds is caught.
constexpr double kMaxQuitAfterS = 24.0 * 3600.0;

QString tr(const char *text) { return QCoreApplication::translate("reloki::StationOptions", text); }

// A whole number within lo..hi, or nullopt.
std::optional<int> wholeNumberWithin(const QString &text, int lo, int hi)
{
    bool ok = false;
    const int value = text.trimmed().toInt(&ok);
    if (!ok || value < lo || value > hi)
        return std::nullopt;
    return value;
}

// A number above 0 and at most hi, or nullopt.
std::optional<double> positiveAtMost(const QString &text, double hi)
{
    const std::optional<double> value = cli::parseFiniteNumber(text);
    if (!value || *value <= 0.0 || *value > hi)
        return std::nullopt;
    return value;
}

const StationOptions::Bench kBenchDefaults{};

/// The options of reloki-station but --help and --version, in the order
/// --help lists them.
struct StationOptionSet {
    const QCommandLineOption simulate{QStringLiteral("simulate"),
                                      tr("Run on the simulated board set (the default without --port).")};
    const QCommandLineOption port{QStringLiteral("port"), tr("Serial port of a board; repeat for several boards."),
                                  QStringLiteral("PORT")};
    const QCommandLineOption replay{
        QStringLiteral("replay"),
        tr("Replay the session recording FILE.db (reloki record, or Record in the window) through the pipeline "
           "instead of live boards; a replay bar plays, pauses, seeks and steps it."),
        QStringLiteral("FILE.db")};
    const QCommandLineOption config{
        QStringLiteral("config"),
        tr("With --replay: the station re-estimates with this board config file's parameters (threshold, biases, "
           "array, method), shown beside the recorded board estimates."),
        QStringLiteral("FILE.json")};
    const QCommandLineOption method{QStringLiteral("method"),
                                    tr("With --replay: the station re-estimates with this incidence model "
                                       "(exact or paper), over --config."),
                                    QStringLiteral("exact|paper")};
    const QCommandLineOption correction{
        QStringLiteral("correction"),
        tr("With --replay: the station corrects its estimates with this direction-dependent correction table "
           "(reloki correction learn)."),
        QStringLiteral("TABLE.json")};
    const QCommandLineOption foxglove{
        QStringLiteral("foxglove"),
        tr("Serve the boards live to Foxglove (or Lichtblick) over the Foxglove WebSocket protocol on [ADDR:]PORT, "
           "as View > Serve to Foxglove… does (127.0.0.1 unless an address is given: any other address lets anyone "
           "on that network read the stream)."),
        QStringLiteral("[ADDR:]PORT")};
    const QCommandLineOption layout{QStringLiteral("layout"),
                                    tr("Start with the window layout saved in FILE (File > Save layout) "
                                       "instead of the remembered one."),
                                    QStringLiteral("FILE")};
    const QCommandLineOption screenshot{
        QStringLiteral("screenshot"),
        tr("When --quit-after expires (default %1 s), save the whole window as a PNG to FILE, then exit. "
           "Such runs neither restore nor save the remembered layout.")
            .arg(StationOptions::kDefaultScreenshotDelayS),
        QStringLiteral("FILE")};
    const QCommandLineOption quitAfter{QStringLiteral("quit-after"), tr("Quit after S seconds."), QStringLiteral("S")};
    const QCommandLineOption bench{
        QStringLiteral("bench"),
        tr("Measure the window under load: simulated boards each hearing --neighbours agents at --rate RPP/s, "
           "--trail seconds of trails, measured once the trails are full; reports frame time, input-to-screen "
           "latency, coalesced frames, backlog growth, CPU and peak memory after --duration seconds, then exits. "
           "With --replay: replays the recording as fast as possible into the live views and reports resident "
           "memory over it, then exits.")};
    const QCommandLineOption neighbours{QStringLiteral("neighbours"),
                                        tr("With --bench: agents every board hears (1..%1, default %2).")
                                            .arg(sim::BenchLoad::kMaxAgents)
                                            .arg(kBenchDefaults.neighbours),
                                        QStringLiteral("N")};
    const QCommandLineOption rate{QStringLiteral("rate"),
                                  tr("With --bench: RPPs per second from each agent (up to %1, default %2).")
                                      .arg(sim::BenchLoad::kMaxRateHz)
                                      .arg(kBenchDefaults.rateHz),
                                  QStringLiteral("HZ")};
    const QCommandLineOption boards{QStringLiteral("boards"),
                                    tr("With --bench: boards connected, each hearing every agent (1..%1, "
                                       "default %2).")
                                        .arg(sim::BenchLoad::kMaxListeners)
                                        .arg(kBenchDefaults.boards),
                                    QStringLiteral("B")};
    const QCommandLineOption duration{
        QStringLiteral("duration"),
        tr("With --bench: seconds measured once every neighbour is on screen (default %1).")
            .arg(kBenchDefaults.durationS),
        QStringLiteral("S")};
    const QCommandLineOption trail{
        QStringLiteral("trail"),
        tr("With --bench: seconds of trail in the 3D view (1..%1, default %2); measuring starts once the trails "
           "are that long.")
            .arg(StationOptions::kMaxTrailS)
            .arg(kBenchDefaults.trailS),
        QStringLiteral("S")};
    const QCommandLineOption json{QStringLiteral("json"),
                                  tr("With --bench: also print the figures as one JSON object on the last "
                                     "line.")};
    const QCommandLineOption passes{
        QStringLiteral("passes"),
        tr("With --bench --replay: times the recording is replayed end to end (1..%1, default 1).")
            .arg(StationOptions::ReplayBench::kMaxPasses),
        QStringLiteral("N")};
};

/// Where the boards come from: --simulate, --port, or --replay and what
/// re-estimates the recording.
std::optional<QString> readSources(const QCommandLineParser &parser, const StationOptionSet &set,
                                   StationOptions &options)
{
    options.simulate = parser.isSet(set.simulate);

    for (const QString &port : parser.values(set.port)) {
        if (port.trimmed().isEmpty())
            return tr("--port needs a port name, e.g. /dev/ttyACM0");
        if (options.ports.contains(port))
            return tr("Port %1 is given twice").arg(port);
        options.ports.append(port);
    }

    if (parser.isSet(set.replay)) {
        options.replayFile = parser.value(set.replay);
        if (options.replayFile.trimmed().isEmpty())
            return tr("--replay needs a session file");
        if (options.simulate || !options.ports.isEmpty())
            return tr("--replay plays a recording; it takes no --simulate or --port");
        const QFileInfo info(options.replayFile);
        if (!info.exists())
            return tr("Recording %1 does not exist").arg(options.replayFile);
        if (!info.isFile() || !info.isReadable())
            return tr("Recording %1 is not a readable file").arg(options.replayFile);
    }
    if ((parser.isSet(set.config) || parser.isSet(set.method) || parser.isSet(set.correction)) && !options.replaying())
        return tr("--config, --method and --correction re-estimate a recording: they need --replay");
    if (parser.isSet(set.correction)) {
        options.reestimateCorrection = parser.value(set.correction);
        if (options.reestimateCorrection.trimmed().isEmpty())
            return tr("--correction needs a correction table file");
    }
    if (parser.isSet(set.config)) {
        options.reestimateConfig = parser.value(set.config);
        if (options.reestimateConfig.trimmed().isEmpty())
            return tr("--config needs a board config file");
    }
    if (parser.isSet(set.method)) {
        options.reestimateMethod = parser.value(set.method).trimmed();
        if (options.reestimateMethod != QLatin1String("exact") && options.reestimateMethod != QLatin1String("paper"))
            return tr("--method must be exact or paper, got '%1'").arg(parser.value(set.method));
    }
    return std::nullopt;
}

/// The window's start and end: --foxglove, --layout, --quit-after and
/// --screenshot.
std::optional<QString> readWindowOptions(const QCommandLineParser &parser, const StationOptionSet &set,
                                         StationOptions &options)
{
    if (parser.isSet(set.foxglove)) {
        Result<FoxgloveAddress> address = parseFoxgloveAddress(parser.value(set.foxglove));
        if (!address)
            return QStringLiteral("--foxglove: ") + QString::fromStdString(address.error());
        options.foxglove = std::move(address).value();
    }
    if (parser.isSet(set.layout)) {
        options.layoutFile = parser.value(set.layout);
        const QFileInfo info(options.layoutFile);
        if (!info.exists())
            return tr("Layout file %1 does not exist").arg(options.layoutFile);
        if (!info.isFile() || !info.isReadable())
            return tr("Layout file %1 is not a readable file").arg(options.layoutFile);
    }

    if (parser.isSet(set.quitAfter)) {
        const QString text = parser.value(set.quitAfter);
        const std::optional<double> seconds = positiveAtMost(text, kMaxQuitAfterS);
        if (!seconds)
            return tr("--quit-after expects seconds between 0 and %1, got \"%2\"").arg(kMaxQuitAfterS).arg(text);
        options.quitAfterSeconds = *seconds;
    }

    if (parser.isSet(set.screenshot)) {
        options.screenshotFile = parser.value(set.screenshot);
        if (options.screenshotFile.isEmpty())
            return tr("--screenshot needs a file name");
        if (!options.quitAfterSeconds)
            options.quitAfterSeconds = StationOptions::kDefaultScreenshotDelayS;
    }
    return std::nullopt;
}

/// --bench --replay: the recording is the load, replayed as fast as
/// possible to its end.
std::optional<QString> readReplayBench(const QCommandLineParser &parser, const StationOptionSet &set,
                                       StationOptions &options)
{
    for (const QCommandLineOption *option : {&set.neighbours, &set.rate, &set.boards, &set.duration, &set.trail}) {
        if (parser.isSet(*option))
            return tr("--%1 sets the simulated load; --bench --replay replays the recording instead")
                .arg(option->names().constFirst());
    }
    if (parser.isSet(set.screenshot) || parser.isSet(set.quitAfter))
        return tr("--bench --replay ends at the recording's end; it takes no --screenshot or --quit-after");
    StationOptions::ReplayBench replayBench;
    if (parser.isSet(set.passes)) {
        const QString text = parser.value(set.passes);
        const std::optional<int> value = wholeNumberWithin(text, 1, StationOptions::ReplayBench::kMaxPasses);
        if (!value)
            return tr("--passes expects a whole number within 1..%1, got \"%2\"")
                .arg(StationOptions::ReplayBench::kMaxPasses)
                .arg(text);
        replayBench.passes = *value;
    }
    replayBench.json = parser.isSet(set.json);
    options.replayBench = replayBench;
    return std::nullopt;
}

/// --bench on the simulated load, timed by its own clock.
std::optional<QString> readLoadBench(const QCommandLineParser &parser, const StationOptionSet &set,
                                     StationOptions &options)
{
    if (parser.isSet(set.passes))
        return tr("--passes replays a recording again: it needs --replay");
    if (!options.ports.isEmpty())
        return tr("--bench runs on simulated boards; it takes no --port");
    if (parser.isSet(set.screenshot) || parser.isSet(set.quitAfter))
        return tr("--bench ends by itself after --duration; it takes no --screenshot or --quit-after");
    StationOptions::Bench bench;
    if (parser.isSet(set.neighbours)) {
        const QString text = parser.value(set.neighbours);
        const std::optional<int> value = wholeNumberWithin(text, 1, sim::BenchLoad::kMaxAgents);
        if (!value)
            return tr("--neighbours expects a whole number within 1..%1, got \"%2\"")
                .arg(sim::BenchLoad::kMaxAgents)
                .arg(text);
        bench.neighbours = *value;
    }
    if (parser.isSet(set.rate)) {
        const QString text = parser.value(set.rate);
        const std::optional<double> value = positiveAtMost(text, sim::BenchLoad::kMaxRateHz);
        if (!value)
            return tr("--rate expects RPPs per second above 0 and at most %1, got \"%2\"")
                .arg(sim::BenchLoad::kMaxRateHz)
                .arg(text);
        bench.rateHz = *value;
    }
    if (parser.isSet(set.boards)) {
        const QString text = parser.value(set.boards);
        const std::optional<int> value = wholeNumberWithin(text, 1, sim::BenchLoad::kMaxListeners);
        if (!value)
            return tr("--boards expects a whole number within 1..%1, got \"%2\"")
                .arg(sim::BenchLoad::kMaxListeners)
                .arg(text);
        bench.boards = *value;
    }
    if (parser.isSet(set.duration)) {
        const QString text = parser.value(set.duration);
        const std::optional<double> value = positiveAtMost(text, kMaxQuitAfterS);
        if (!value)
            return tr("--duration expects seconds above 0 and at most %1, got \"%2\"").arg(kMaxQuitAfterS).arg(text);
        bench.durationS = *value;
    }
    if (parser.isSet(set.trail)) {
        const QString text = parser.value(set.trail);
        const std::optional<double> value = positiveAtMost(text, StationOptions::kMaxTrailS);
        if (!value || *value < 1.0)
            return tr("--trail expects seconds within 1..%1, got \"%2\"").arg(StationOptions::kMaxTrailS).arg(text);
        bench.trailS = *value;
    }
    bench.json = parser.isSet(set.json);
    options.bench = bench;
    return std::nullopt;
}

/// The --bench group: refused without --bench, else a replay's or the
/// simulated load's.
std::optional<QString> readBench(const QCommandLineParser &parser, const StationOptionSet &set, StationOptions &options)
{
    if (!parser.isSet(set.bench)) {
        for (const QCommandLineOption *option :
             {&set.neighbours, &set.rate, &set.boards, &set.duration, &set.trail, &set.json, &set.passes}) {
            if (parser.isSet(*option))
                return tr("--%1 is a --bench option").arg(option->names().constFirst());
        }
        return std::nullopt;
    }
    return options.replaying() ? readReplayBench(parser, set, options) : readLoadBench(parser, set, options);
}

} // namespace

StationOptions::Parsed StationOptions::parse(const QStringList &arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(
        tr("Ground station for ReLoki UWB relative-localisation boards. With no --port it runs on the "
           "built-in simulated board set."));
    const QCommandLineOption helpOption = parser.addHelpOption();
    const QCommandLineOption versionOption = parser.addVersionOption();
    const StationOptionSet set;
    parser.addOption(set.passes);
    parser.addOptions({set.simulate, set.port, set.replay, set.config, set.method, set.correction, set.foxglove,
                       set.layout, set.screenshot, set.quitAfter, set.bench, set.neighbours, set.rate, set.boards,
                       set.duration, set.trail, set.json});

    Parsed result;
    const auto fail = [&result](const QString &message) {
        result.action = Action::Fail;
        result.text = message;
        return result;
    };

    if (!parser.parse(arguments))
        return fail(parser.errorText());
    if (parser.isSet(helpOption)) {
        result.action = Action::ShowHelp;
        result.text = parser.helpText();
        return result;
    }
    if (parser.isSet(versionOption)) {
        result.action = Action::ShowVersion;
        result.text = QCoreApplication::applicationName() + QLatin1Char(' ') + QCoreApplication::applicationVersion();
        return result;
    }
    if (!parser.positionalArguments().isEmpty())
        return fail(tr("Unexpected argument: %1").arg(parser.positionalArguments().constFirst()));

    for (const auto read : {&readSources, &readWindowOptions, &readBench}) {
        if (const std::optional<QString> error = read(parser, set, result.options))
            return fail(*error);
    }
    return result;
}

} // namespace reloki
