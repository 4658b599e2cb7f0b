#include "ConformCommand.h"

#include "BoardTask.h"
#include "CliCommon.h"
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

} // namespace

int runConformCommand(const QStringList &arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Check a board against the numbered requirements of docs/protocol.md: one line per requirement, "
                       "exit 0 when all pass, 1 when one fails."));
    const QCommandLineOption port = portOption();
    const QCommandLineOption durationOption(QStringLiteral("duration"),
                                            QStringLiteral("Listen to the board's stream S seconds before the "
                                                           "requests (default 10)."),
                                            QStringLiteral("S"), QStringLiteral("10"));
    const QCommandLineOption writesOption(
        QStringLiteral("allow-writes"),
        QStringLiteral("Also set parameters, save, reset and reboot the board; every parameter is put back."));
    const QCommandLineOption jsonOption(QStringLiteral("json"),
                                        QStringLiteral("End with the results as one JSON object."));
    parser.addOptions({port, durationOption, writesOption, jsonOption});
    if (const std::optional<int> code = parseOptionsOnly(parser, arguments, kCommand))
        return *code;
    const std::optional<QString> portName = requiredPort(parser, port, kCommand);
    if (!portName)
        return ExitUsageError;
    ConformanceOptions options;
    const std::optional<double> duration = parseFiniteNumber(parser.value(durationOption));
    if (!duration || !(*duration > 0.0) || *duration > 3600.0)
        return usageError(kCommand, QStringLiteral("--duration must be a number of seconds within 0..3600, got '%1'")
                                        .arg(parser.value(durationOption)));
    options.listenS = *duration;
    options.allowWrites = parser.isSet(writesOption);
    options.stopRequested = &installStopSignalHandlers();

    SerialLinkSettings settings;
    settings.portName = *portName;
    SerialLink link(settings);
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
    if (parser.isSet(jsonOption)) {
        // Written by hand: QJsonObject sorts its keys, the summary reads passed, failed, requirements.
        std::printf("{\"passed\": %d, \"failed\": %d, \"requirements\": %s}\n", passed, failed,
                    QJsonDocument(requirements).toJson(QJsonDocument::Compact).constData());
    }
    std::fflush(stdout);
    return failed == 0 ? ExitOk : ExitDataError;
}

} // namespace reloki::cli
