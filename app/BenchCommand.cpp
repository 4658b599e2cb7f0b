#include "Commands.h"

#include "BenchFigures.h"
#include "CliCommon.h"
#include "CommandOptions.h"
#include "HotPathBench.h"

#include <QCommandLineParser>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>

#include <cstdio>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("bench");

struct BenchSettings {
    bool quick = false;
    bool json = false;
    std::optional<QString> keptPath; ///< --keep-session
};

CommandOptions<BenchSettings> benchOptions()
{
    const QCommandLineOption quick = makeOption("quick", QStringLiteral("A short run (under 30 s) for CI."));
    const QCommandLineOption json =
        jsonOption(QStringLiteral("Also print the figures as one JSON object on the last line."));
    const QCommandLineOption keep =
        makeOption("keep-session",
                   QStringLiteral("Keep the recording of the simulated session at FILE.db (refused when it exists), "
                                  "e.g. for reloki-station --bench --replay FILE.db."),
                   "FILE.db");
    CommandOptions<BenchSettings> options(
        kCommand,
        QStringLiteral(
            "Measures the station's hot paths headless, on generated data of realistic shape: frame decoding, the "
            "estimators, the pipeline from bytes to tracked positions, recording, replay of a three-board session "
            "(one hour; --quick: five minutes) and seeking in it, the covariance map of the paper's sweep and chart "
            "decimation. Prints a table with the budgets beside the figures."));
    options.add(quick, readFlag(quick, &BenchSettings::quick));
    options.add(json, readFlag(json, &BenchSettings::json));
    options.add(keep, [keep](const QCommandLineParser &parser, BenchSettings &settings) -> OptionCheck {
        if (!parser.isSet(keep))
            return std::nullopt;
        const QString path = parser.value(keep);
        if (path.trimmed().isEmpty())
            return refuse(QStringLiteral("--keep-session needs a file name"));
        if (QFileInfo::exists(path))
            return refuse(QStringLiteral("%1 exists: --keep-session makes a new file").arg(path));
        settings.keptPath = path;
        return std::nullopt;
    });
    return options;
}

int runBench(const BenchSettings &settings)
{
    const bool quick = settings.quick;
    const bench::HotPathWorkload work = quick ? bench::HotPathWorkload::quick() : bench::HotPathWorkload::full();
    const double startS = bench::clockSeconds(CLOCK_MONOTONIC);

    QTemporaryDir folder;
    if (!folder.isValid()) {
        printError(kCommand,
                   QStringLiteral("cannot make a temporary folder for the recording: %1").arg(folder.errorString()));
        return ExitDataError;
    }
    const QString path = settings.keptPath.value_or(folder.filePath(QStringLiteral("bench-session.db")));
    const Result<bench::HotPathRun> run = bench::measureHotPaths(work, path, [](const char *stage) {
        std::fprintf(stderr, "reloki bench: %s...\n", stage);
        std::fflush(stderr);
    });
    if (!run) {
        printError(kCommand, QString::fromStdString(run.error()));
        return ExitDataError;
    }
    const std::vector<bench::HotPathFigure> &figures = run->figures;

#if defined(__SANITIZE_ADDRESS__)
    const bool sanitized = true;
#else
    const bool sanitized = false;
#endif
    std::printf("reloki bench%s: a %.0f s simulated paper-scenario session (%zu boards, %llu frames, %llu RPP reports; "
                "simulated in %.1f s)%s\n",
                quick ? " --quick" : "", work.sessionS, run->boards, static_cast<unsigned long long>(run->frames),
                static_cast<unsigned long long>(run->rppReports), run->simulationS,
                sanitized ? "; a sanitizer build: figures far below a release build's" : "");
    std::printf(
        "figures per CPU second (one core) for decoding, the estimates, the pipeline, the map and the decimation; "
        "wall clock for recording, replay and seek\n");
    std::printf("%-46s %14s %-12s %10s %-7s %8s %8s  %s\n", "path", "figure", "unit", "budget", "verdict", "wall_s",
                "cpu_s", "how");
    for (const bench::HotPathFigure &figure : figures)
        std::printf("%-46s %14s %-12s %10s %-7s %8s %8s  %s\n", qPrintable(figure.path),
                    qPrintable(bench::HotPathFigure::compact(figure.value)), qPrintable(figure.unit),
                    qPrintable(figure.budgetText()), qPrintable(figure.verdict()),
                    qPrintable(bench::figure(figure.wallS, 2)), qPrintable(bench::figure(figure.cpuS, 2)),
                    qPrintable(figure.how));
    const double peakMb = bench::peakResidentMb();
    std::printf("peak memory %s MB; whole run %.1f s\n", qPrintable(bench::figure(peakMb, 0)),
                bench::clockSeconds(CLOCK_MONOTONIC) - startS);
    if (settings.json) {
        QJsonObject object;
        for (const bench::HotPathFigure &figure : figures)
            object.insert(figure.key, bench::jsonNumber(figure.value));
        object.insert(QStringLiteral("quick"), quick);
        object.insert(QStringLiteral("sanitizers"), sanitized);
        object.insert(QStringLiteral("session_s"), work.sessionS);
        object.insert(QStringLiteral("session_frames"), static_cast<double>(run->frames));
        object.insert(QStringLiteral("peak_rss_mb"), bench::jsonNumber(peakMb));
        object.insert(QStringLiteral("total_s"), bench::jsonNumber(bench::clockSeconds(CLOCK_MONOTONIC) - startS));
        std::printf("%s\n", QJsonDocument(object).toJson(QJsonDocument::Compact).constData());
    }
    std::fflush(stdout);
    return ExitOk;
}

} // namespace

int runBenchCommand(const QStringList &arguments) { return benchOptions().run(arguments, runBench); }

} // namespace reloki::cli
