#include "Commands.h"

#include "CliCommon.h"
#include "CommandOptions.h"
#include "Conformance.h"
#include "SerialLink.h"

#include <QCommandLineParser>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cstdio>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("conform");

struct ConformSettings {
    QString port;
    ConformanceOptions suite;
    bool json = false;
};

CommandOptions<ConformSettings> conformOptions()
{
    const QCommandLineOption port = boardPortOption();
    const QCommandLineOption duration = makeOption(
        "duration", QStringLiteral("Listen to the board's stream S seconds before the requests (default 10)."), "S",
        QStringLiteral("10"));
    const QCommandLineOption writes = makeOption(
        "allow-writes",
        QStringLiteral("Also set parameters, save, reset and reboot the board; every parameter is put back."));
    const QCommandLineOption json = jsonOption(QStringLiteral("End with the results as one JSON object."));
    CommandOptions<ConformSettings> options(
        kCommand,
        QStringLiteral("Check a board against the numbered requirements of docs/protocol.md: one line per requirement, "
                       "exit 0 when all pass, 1 when one fails."));
    options.add(port, [port](const QCommandLineParser &parser, ConformSettings &settings) {
        settings.port = parser.value(port);
        return requirePort(parser, port);
    });
    options.add(duration, [duration](const QCommandLineParser &parser, ConformSettings &settings) -> OptionCheck {
        const std::optional<double> seconds = parseFiniteNumber(parser.value(duration));
        if (!seconds || !(*seconds > 0.0) || *seconds > 3600.0)
            return refuse(QStringLiteral("--duration must be a number of seconds within 0..3600, got '%1'")
                              .arg(parser.value(duration)));
        settings.suite.listenS = *seconds;
        return std::nullopt;
    });
    options.add(writes, [writes](const QCommandLineParser &parser, ConformSettings &settings) -> OptionCheck {
        settings.suite.allowWrites = parser.isSet(writes);
        return std::nullopt;
    });
    options.add(json, readFlag(json, &ConformSettings::json));
    return options;
}

int runConformance(ConformSettings &settings)
{
    ConformanceOptions &options = settings.suite;
    options.stopRequested = &installStopSignalHandlers();

    SerialLinkSettings linkSettings;
    linkSettings.portName = settings.port;
    SerialLink link(linkSettings);
    ConformanceSuite suite(link, options);
    const Result<std::vector<RequirementResult>> results = suite.run();
    if (!results) {
        // Stopped by SIGINT or SIGTERM: a run cut short is no verdict (1);
        // a port that could not be used is a usage error (2).
        printError(kCommand, QString::fromStdString(results.error()));
        return options.stopRequested->load() ? ExitDataError : ExitUsageError;
    }

    int passed = 0;
    QJsonArray requirements;
    for (const RequirementResult &result : *results) {
        passed += result.ok;
        std::printf("%s %s %s\n", result.id.c_str(), result.ok ? "pass" : "FAIL", result.seen.c_str());
        requirements.append(QJsonObject{{QStringLiteral("id"), QString::fromStdString(result.id)},
                                        {QStringLiteral("ok"), result.ok},
                                        {QStringLiteral("seen"), QString::fromStdString(result.seen)}});
    }
    const int failed = static_cast<int>(results->size()) - passed;
    if (settings.json) {
        // Written by hand: QJsonObject sorts its keys, the summary reads passed, failed, requirements.
        std::printf("{\"passed\": %d, \"failed\": %d, \"requirements\": %s}\n", passed, failed,
                    QJsonDocument(requirements).toJson(QJsonDocument::Compact).constData());
    }
    std::fflush(stdout);
    return failed == 0 ? ExitOk : ExitDataError;
}

} // namespace

int runConformCommand(const QStringList &arguments) { return conformOptions().run(arguments, runConformance); }

} // namespace reloki::cli
