#include "CorrectionCommand.h"

#include "CliCommon.h"
#include "CorrectionTable.h"
#include "EstimateCsv.h"
#include "ExportCommand.h"
#include "SessionSweep.h"

#include <QCommandLineParser>
#include <QFileInfo>

#include <cstdio>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("correction");
const QString kLearn = QStringLiteral("correction learn");

const char kCorrectionUsage[] = "usage: reloki correction <subcommand> [options]\n"
                                "\n"
                                "subcommands:\n"
                                "  learn  SWEEP.db --output TABLE.json [--step DEG] [--min-readings N] [--force]\n"
                                "         the direction-dependent correction table of a recorded sweep\n"
                                "\n"
                                "Run 'reloki correction <subcommand> --help' for its options.\n";

int runLearn(const QStringList &arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Learn the direction-dependent correction table of a recorded sweep: per cell of an azimuth/elevation grid "
        "and per antenna pair, the circular mean of the raw phase difference's error against the ideal k b.u of the "
        "cell's true direction, all ranges pooled (docs/correction.md). Apply it with --correction on estimate, "
        "replay and covmap."));
    parser.addPositionalArgument(QStringLiteral("SWEEP.db"), QStringLiteral("A session recording of a sweep."));
    const QCommandLineOption outputOption(QStringLiteral("output"), QStringLiteral("The table to write (required)."),
                                          QStringLiteral("TABLE.json"));
    const QCommandLineOption stepOption(
        QStringLiteral("step"), QStringLiteral("Grid step in deg, dividing 180 (default: the sweep's tilt step)."),
        QStringLiteral("DEG"));
    const QCommandLineOption minReadingsOption(
        QStringLiteral("min-readings"),
        QStringLiteral("Cells with fewer readings are not used; their neighbours are (default %1).")
            .arg(CorrectionTable::kDefaultMinReadings),
        QStringLiteral("N"), QString::number(CorrectionTable::kDefaultMinReadings));
    const QCommandLineOption forceOption(QStringLiteral("force"),
                                         QStringLiteral("Replace TABLE.json when it exists (default: refuse)."));
    parser.addOptions({outputOption, stepOption, minReadingsOption, forceOption, verboseOption()});
    if (const std::optional<int> code = parseCommandOptions(parser, arguments, kLearn))
        return *code;

    if (!parser.isSet(outputOption) || parser.value(outputOption).trimmed().isEmpty())
        return usageError(kLearn, QStringLiteral("--output TABLE.json is required"));
    const QString output = parser.value(outputOption);
    const OutputRules outputRulesOfTable =
        outputRules(parser.positionalArguments(),
                    parser.isSet(forceOption) ? OutputOverwrite::Replace : OutputOverwrite::OnlyWithForce);
    if (const std::optional<int> code = refuseOutput(kLearn, QStringLiteral("--output"), output, outputRulesOfTable))
        return *code;
    std::optional<double> step;
    if (parser.isSet(stepOption)) {
        step = parseFiniteNumber(parser.value(stepOption));
        if (!step || !(*step > 0.0))
            return usageError(kLearn,
                              QStringLiteral("--step must be a positive number of degrees dividing 180, got '%1'")
                                  .arg(parser.value(stepOption)));
    }
    bool minOk = false;
    const int minReadings = parser.value(minReadingsOption).trimmed().toInt(&minOk);
    if (!minOk || minReadings < 1)
        return usageError(kLearn, QStringLiteral("--min-readings must be a whole number >= 1, got '%1'")
                                      .arg(parser.value(minReadingsOption)));
    if (step) {
        // The same check the table makes, before the whole sweep is read.
        if (const Result<CorrectionTable> probe = CorrectionTable::empty({}, *step, minReadings); !probe)
            return usageError(kLearn, QStringLiteral("--step: ") + QString::fromStdString(probe.error()));
    }

    std::variant<std::unique_ptr<SessionReader>, int> opened = openRecordingArgument(parser, kLearn);
    if (const int *code = std::get_if<int>(&opened))
        return *code;
    SessionReader &reader = *std::get<std::unique_ptr<SessionReader>>(opened);
    const Result<CorrectionTable> table = learnCorrectionTable(reader, step, minReadings);
    if (!table) {
        printError(kLearn, QString::fromStdString(table.error()));
        return ExitDataError;
    }
    if (const std::optional<Error> problem = saveCorrectionFile(*table, output.toStdString(), outputRulesOfTable)) {
        printError(kLearn, QString::fromStdString(problem->message));
        return ExitDataError;
    }
    int withReadings = 0;
    int used = 0;
    for (int row = 0; row < table->rows(); ++row) {
        for (int column = 0; column < (table->isPole(row) ? 1 : table->columns()); ++column) {
            const int readings = table->cell(row, column).readings;
            withReadings += readings > 0 ? 1 : 0;
            used += readings >= table->minReadings() ? 1 : 0;
        }
    }
    const CorrectionTarget &target = table->target();
    const std::string board = table->board() ? " of board " + std::to_string(table->board()->id) + " (USB serial " +
                                                   table->board()->usbSerial + ")"
                                             : std::string();
    std::printf("learned %lld readings into %d cells (%d with at least %d readings, used) on a %s deg grid, for the %s "
                "array on channel %d%s, to %s\n",
                table->readingCount(), withReadings, used, table->minReadings(), formatNumber(table->stepDeg()).c_str(),
                std::string(arrayKindName(target.kind)).c_str(), target.channel, board.c_str(),
                output.toLocal8Bit().constData());
    return ExitOk;
}

} // namespace

int runCorrectionCommand(const QStringList &arguments)
{
    const QString sub = arguments.size() > 1 ? arguments.at(1) : QString();
    if (sub == QLatin1String("learn"))
        return runLearn(arguments.mid(1));
    if (sub == QLatin1String("--help") || sub == QLatin1String("-h") || sub == QLatin1String("help")) {
        std::fputs(kCorrectionUsage, stdout);
        return ExitOk;
    }
    if (sub.isEmpty())
        printError(kCommand, QStringLiteral("a subcommand is required"));
    else
        printError(kCommand, QStringLiteral("unknown subcommand '%1'").arg(sub));
    std::fputs(kCorrectionUsage, stderr);
    return ExitUsageError;
}

} // namespace reloki::cli
