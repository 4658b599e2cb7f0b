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

} // namespace

StationOptions::Parsed StationOptions::parse(const QStringList &arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(
        tr("Ground station for ReLoki UWB relative-localisation boards. With no --port it runs on the "
           "built-in simulated board set."));
    const QCommandLineOption helpOption = parser.addHelpOption();
    const QCommandLineOption versionOption = parser.addVersionOption();
    const QCommandLineOption simulateOption(QStringLiteral("simulate"),
                                            tr("Run on the simulated board set (the default without --port)."));
    const QCommandLineOption portOption(
        QStringLiteral("port"), tr("Serial port of a board; repeat for several boards."), QStringLiteral("PORT"));
    const QCommandLineOption replayOption(
        QStringLiteral("replay"),
        tr("Replay the session recording FILE.db (reloki record, or Record in the window) through the pipeline "
           "instead of live boards; a replay bar plays, pauses, seeks and steps it."),
        QStringLiteral("FILE.db"));
    const QCommandLineOption configOption(
        QStringLiteral("config"),
        tr("With --replay: the station re-estimates with this board config file's parameters (threshold, biases, "
           "array, method), shown beside the recorded board estimates."),
        QStringLiteral("FILE.json"));
    const QCommandLineOption methodOption(QStringLiteral("method"),
                                          tr("With --replay: the station re-estimates with this incidence model "
                                             "(exact or paper), over --config."),
                                          QStringLiteral("exact|paper"));
    const QCommandLineOption correctionOption(
        QStringLiteral("correction"),
        tr("With --replay: the station corrects its estimates with this direction-dependent correction table "
           "(reloki correction learn)."),
        QStringLiteral("TABLE.json"));
    const QCommandLineOption layoutOption(QStringLiteral("layout"),
                                          tr("Start with the window layout saved in FILE (File > Save layout) "
                                             "instead of the remembered one."),
                                          QStringLiteral("FILE"));
    const QCommandLineOption screenshotOption(
        QStringLiteral("screenshot"),
        tr("When --quit-after expires (default %1 s), save the whole window as a PNG to FILE, then exit. "
           "Such runs neither restore nor save the remembered layout.")
            .arg(kDefaultScreenshotDelayS),
        QStringLiteral("FILE"));
    const QCommandLineOption quitAfterOption(QStringLiteral("quit-after"), tr("Quit after S seconds."),
                                             QStringLiteral("S"));
    const StationOptions::Bench benchDefaults;
    const QCommandLineOption benchOption(
        QStringLiteral("bench"),
        tr("Measure the window under load: simulated boards each hearing --neighbours agents at --rate RPP/s, "
           "--trail seconds of trails, measured once the trails are full; reports frame time, input-to-screen "
           "latency, coalesced frames, backlog growth, CPU and peak memory after --duration seconds, then exits. "
           "With --replay: replays the recording as fast as possible into the live views and reports resident "
           "memory over it, then exits."));
    const QCommandLineOption neighboursOption(QStringLiteral("neighbours"),
                                              tr("With --bench: agents every board hears (1..%1, default %2).")
                                                  .arg(sim::BenchLoad::kMaxAgents)
                                                  .arg(benchDefaults.neighbours),
                                              QStringLiteral("N"));
    const QCommandLineOption rateOption(QStringLiteral("rate"),
                                        tr("With --bench: RPPs per second from each agent (up to %1, default %2).")
                                            .arg(sim::BenchLoad::kMaxRateHz)
                                            .arg(benchDefaults.rateHz),
                                        QStringLiteral("HZ"));
    const QCommandLineOption boardsOption(QStringLiteral("boards"),
                                          tr("With --bench: boards connected, each hearing every agent (1..%1, "
                                             "default %2).")
                                              .arg(sim::BenchLoad::kMaxListeners)
                                              .arg(benchDefaults.boards),
                                          QStringLiteral("B"));
    const QCommandLineOption durationOption(
        QStringLiteral("duration"),
        tr("With --bench: seconds measured once every neighbour is on screen (default %1).")
            .arg(benchDefaults.durationS),
        QStringLiteral("S"));
    const QCommandLineOption trailOption(
        QStringLiteral("trail"),
        tr("With --bench: seconds of trail in the 3D view (1..%1, default %2); measuring starts once the trails "
           "are that long.")
            .arg(kMaxTrailS)
            .arg(benchDefaults.trailS),
        QStringLiteral("S"));
    const QCommandLineOption jsonOption(QStringLiteral("json"),
                                        tr("With --bench: also print the figures as one JSON object on the last "
                                           "line."));
    const QCommandLineOption passesOption(
        QStringLiteral("passes"),
        tr("With --bench --replay: times the recording is replayed end to end (1..%1, default 1).")
            .arg(StationOptions::ReplayBench::kMaxPasses),
        QStringLiteral("N"));
    parser.addOption(passesOption);
    parser.addOptions({simulateOption, portOption, replayOption, configOption, methodOption, correctionOption,
                       layoutOption, screenshotOption, quitAfterOption, benchOption, neighboursOption, rateOption,
                       boardsOption, durationOption, trailOption, jsonOption});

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

    StationOptions &options = result.options;
    options.simulate = parser.isSet(simulateOption);

    for (const QString &port : parser.values(portOption)) {
        if (port.trimmed().isEmpty())
            return fail(tr("--port needs a port name, e.g. /dev/ttyACM0"));
        if (options.ports.contains(port))
            return fail(tr("Port %1 is given twice").arg(port));
        options.ports.append(port);
    }

    if (parser.isSet(replayOption)) {
        options.replayFile = parser.value(replayOption);
        if (options.replayFile.trimmed().isEmpty())
            return fail(tr("--replay needs a session file"));
        if (options.simulate || !options.ports.isEmpty())
            return fail(tr("--replay plays a recording; it takes no --simulate or --port"));
        const QFileInfo info(options.replayFile);
        if (!info.exists())
            return fail(tr("Recording %1 does not exist").arg(options.replayFile));
        if (!info.isFile() || !info.isReadable())
            return fail(tr("Recording %1 is not a readable file").arg(options.replayFile));
    }
    if ((parser.isSet(configOption) || parser.isSet(methodOption) || parser.isSet(correctionOption)) &&
        !options.replaying())
        return fail(tr("--config, --method and --correction re-estimate a recording: they need --replay"));
    if (parser.isSet(correctionOption)) {
        options.reestimateCorrection = parser.value(correctionOption);
        if (options.reestimateCorrection.trimmed().isEmpty())
            return fail(tr("--correction needs a correction table file"));
    }
    if (parser.isSet(configOption)) {
        options.reestimateConfig = parser.value(configOption);
        if (options.reestimateConfig.trimmed().isEmpty())
            return fail(tr("--config needs a board config file"));
    }
    if (parser.isSet(methodOption)) {
        options.reestimateMethod = parser.value(methodOption).trimmed();
        if (options.reestimateMethod != QLatin1String("exact") && options.reestimateMethod != QLatin1String("paper"))
            return fail(tr("--method must be exact or paper, got '%1'").arg(parser.value(methodOption)));
    }

    if (parser.isSet(layoutOption)) {
        options.layoutFile = parser.value(layoutOption);
        const QFileInfo info(options.layoutFile);
        if (!info.exists())
            return fail(tr("Layout file %1 does not exist").arg(options.layoutFile));
        if (!info.isFile() || !info.isReadable())
            return fail(tr("Layout file %1 is not a readable file").arg(options.layoutFile));
    }

    if (parser.isSet(quitAfterOption)) {
        const QString text = parser.value(quitAfterOption);
        const std::optional<double> seconds = positiveAtMost(text, kMaxQuitAfterS);
        if (!seconds)
            return fail(tr("--quit-after expects seconds between 0 and %1, got \"%2\"").arg(kMaxQuitAfterS).arg(text));
        options.quitAfterSeconds = *seconds;
    }

    if (parser.isSet(screenshotOption)) {
        options.screenshotFile = parser.value(screenshotOption);
        if (options.screenshotFile.isEmpty())
            return fail(tr("--screenshot needs a file name"));
        if (!options.quitAfterSeconds)
            options.quitAfterSeconds = kDefaultScreenshotDelayS;
    }

    if (!parser.isSet(benchOption)) {
        for (const QCommandLineOption *option : {&neighboursOption, &rateOption, &boardsOption, &durationOption,
                                                 &trailOption, &jsonOption, &passesOption}) {
            if (parser.isSet(*option))
                return fail(tr("--%1 is a --bench option").arg(option->names().constFirst()));
        }
        return result;
    }
    if (options.replaying()) {
        // The recording is the load, replayed as fast as possible to its end.
        for (const QCommandLineOption *option :
             {&neighboursOption, &rateOption, &boardsOption, &durationOption, &trailOption}) {
            if (parser.isSet(*option))
                return fail(tr("--%1 sets the simulated load; --bench --replay replays the recording instead")
                                .arg(option->names().constFirst()));
        }
        if (parser.isSet(screenshotOption) || parser.isSet(quitAfterOption))
            return fail(tr("--bench --replay ends at the recording's end; it takes no --screenshot or --quit-after"));
        ReplayBench replayBench;
        if (parser.isSet(passesOption)) {
            const QString text = parser.value(passesOption);
            const std::optional<int> value = wholeNumberWithin(text, 1, ReplayBench::kMaxPasses);
            if (!value)
                return fail(tr("--passes expects a whole number within 1..%1, got \"%2\"")
                                .arg(ReplayBench::kMaxPasses)
                                .arg(text));
            replayBench.passes = *value;
        }
        replayBench.json = parser.isSet(jsonOption);
        options.replayBench = replayBench;
        return result;
    }
    // A bench run is the simulated load, timed by its own clock.
    if (parser.isSet(passesOption))
        return fail(tr("--passes replays a recording again: it needs --replay"));
    if (!options.ports.isEmpty())
        return fail(tr("--bench runs on simulated boards; it takes no --port"));
    if (parser.isSet(screenshotOption) || parser.isSet(quitAfterOption))
        return fail(tr("--bench ends by itself after --duration; it takes no --screenshot or --quit-after"));
    Bench bench;
    if (parser.isSet(neighboursOption)) {
        const QString text = parser.value(neighboursOption);
        const std::optional<int> value = wholeNumberWithin(text, 1, sim::BenchLoad::kMaxAgents);
        if (!value)
            return fail(tr("--neighbours expects a whole number within 1..%1, got \"%2\"")
                            .arg(sim::BenchLoad::kMaxAgents)
                            .arg(text));
        bench.neighbours = *value;
    }
    if (parser.isSet(rateOption)) {
        const QString text = parser.value(rateOption);
        const std::optional<double> value = positiveAtMost(text, sim::BenchLoad::kMaxRateHz);
        if (!value)
            return fail(tr("--rate expects RPPs per second above 0 and at most %1, got \"%2\"")
                            .arg(sim::BenchLoad::kMaxRateHz)
                            .arg(text));
        bench.rateHz = *value;
    }
    if (parser.isSet(boardsOption)) {
        const QString text = parser.value(boardsOption);
        const std::optional<int> value = wholeNumberWithin(text, 1, sim::BenchLoad::kMaxListeners);
        if (!value)
            return fail(tr("--boards expects a whole number within 1..%1, got \"%2\"")
                            .arg(sim::BenchLoad::kMaxListeners)
                            .arg(text));
        bench.boards = *value;
    }
    if (parser.isSet(durationOption)) {
        const QString text = parser.value(durationOption);
        const std::optional<double> value = positiveAtMost(text, kMaxQuitAfterS);
        if (!value)
            return fail(
                tr("--duration expects seconds above 0 and at most %1, got \"%2\"").arg(kMaxQuitAfterS).arg(text));
        bench.durationS = *value;
    }
    if (parser.isSet(trailOption)) {
        const QString text = parser.value(trailOption);
        const std::optional<double> value = positiveAtMost(text, kMaxTrailS);
        if (!value || *value < 1.0)
            return fail(tr("--trail expects seconds within 1..%1, got \"%2\"").arg(kMaxTrailS).arg(text));
        bench.trailS = *value;
    }
    bench.json = parser.isSet(jsonOption);
    options.bench = bench;
    return result;
}

} // namespace reloki
