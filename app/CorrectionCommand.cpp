#include "Commands.h"

#include "CliCommon.h"
#include "CommandOptions.h"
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

struct LearnSettings {
    QString output;
    OutputRules outputRules;
    std::optional<double> step; ///< nullopt: the sweep's tilt step
    int minReadings = CorrectionTable::kDefaultMinReadings;
    QString recording;
    bool verbose = false;
};

CommandOptions<LearnSettings> learnOptions()
{
    CommandOptions<LearnSettings> options(
        kLearn,
        QStringLiteral("Learn the direction-dependent correction table of a recorded sweep: per cell of an "
                       "azimuth/elevation grid and per antenna pair, the circular mean of the raw phase difference's "
                       "error against the ideal k b.u of the cell's true direction, all ranges pooled "
                       "(docs/correction.md). Apply it with --correction on estimate, replay and covmap."));
    options.argument(QStringLiteral("SWEEP.db"), QStringLiteral("A session recording of a sweep."));
    const QCommandLineOption output =
        makeOption("output", QStringLiteral("The table to write (required)."), "TABLE.json");
    const QCommandLineOption step =
        makeOption("step", QStringLiteral("Grid step in deg, dividing 180 (default: the sweep's tilt step)."), "DEG");
    const QCommandLineOption minReadings =
        makeOption("min-readings",
                   QStringLiteral("Cells with fewer readings are not used; their neighbours are (default %1).")
                       .arg(CorrectionTable::kDefaultMinReadings),
                   "N", QString::number(CorrectionTable::kDefaultMinReadings));
    const QCommandLineOption force =
        makeOption("force", QStringLiteral("Replace TABLE.json when it exists (default: refuse)."));
    options.add({output, step, minReadings, force});
    options.add(verboseOption(), readFlag(verboseOption(), &LearnSettings::verbose));
    options.check([output, force](const QCommandLineParser &parser, LearnSettings &settings) -> OptionCheck {
        if (!parser.isSet(output) || parser.value(output).trimmed().isEmpty())
            return refuse(QStringLiteral("--output TABLE.json is required"));
        settings.output = parser.value(output);
        settings.outputRules =
            outputRules(parser.positionalArguments(),
                        parser.isSet(force) ? OutputOverwrite::Replace : OutputOverwrite::OnlyWithForce);
        return outputRefusal(QStringLiteral("--output"), settings.output, settings.outputRules);
    });
    options.check([step, minReadings](const QCommandLineParser &parser, LearnSettings &settings) -> OptionCheck {
        if (parser.isSet(step)) {
            settings.step = parseFiniteNumber(parser.value(step));
            if (!settings.step || !(*settings.step > 0.0))
                return refuse(QStringLiteral("--step must be a positive number of degrees dividing 180, got '%1'")
                                  .arg(parser.value(step)));
        }
        bool ok = false;
        settings.minReadings = parser.value(minReadings).trimmed().toInt(&ok);
        if (!ok || settings.minReadings < 1)
            return refuse(
                QStringLiteral("--min-readings must be a whole number >= 1, got '%1'").arg(parser.value(minReadings)));
        if (settings.step) {
            // The same check the table makes, before the whole sweep is read.
            if (const Result<CorrectionTable> probe = CorrectionTable::empty({}, *settings.step, settings.minReadings);
                !probe)
                return refuse(QStringLiteral("--step: ") + QString::fromStdString(probe.error()));
        }
        return readRecordingArgument(parser, settings.recording);
    });
    return options;
}

int learn(const LearnSettings &settings)
{
    Result<std::unique_ptr<SessionReader>> reader = openIntactRecording(settings.recording, kLearn, settings.verbose);
    if (!reader)
        return ExitDataError;
    const QString &output = settings.output;
    const std::optional<double> step = settings.step;
    const int minReadings = settings.minReadings;
    const Result<CorrectionTable> table = learnCorrectionTable(**reader, step, minReadings);
    if (!table) {
        printError(kLearn, QString::fromStdString(table.error()));
        return ExitDataError;
    }
    if (const std::optional<Error> problem = saveCorrectionFile(*table, output.toStdString(), settings.outputRules)) {
        printError(kLearn, QString::fromStdString(problem->message));
        return ExitDataError;
    }
    const CorrectionTable::CellCounts cells = table->cellCounts();
    const CorrectionTarget &target = table->target();
    const std::string board = table->board() ? " of board " + std::to_string(table->board()->id) + " (USB serial " +
                                                   table->board()->usbSerial + ")"
                                             : std::string();
    std::printf("learned %lld readings into %d cells (%d with at least %d readings, used) on a %s deg grid, for the %s "
                "array on channel %d%s, to %s\n",
                table->readingCount(), cells.withReadings, cells.used, table->minReadings(),
                formatNumber(table->stepDeg()).c_str(), std::string(arrayKindName(target.kind)).c_str(), target.channel,
                board.c_str(), output.toLocal8Bit().constData());
    return ExitOk;
}

} // namespace

int runCorrectionCommand(const QStringList &arguments)
{
    const QString sub = arguments.size() > 1 ? arguments.at(1) : QString();
    if (sub == QLatin1String("learn"))
        return learnOptions().run(arguments.mid(1), learn);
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
