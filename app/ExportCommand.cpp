#include "ExportCommand.h"

#include "CliCommon.h"
#include "SessionMcapExport.h"
#include "SessionReader.h"
#include "SessionReaderCsv.h"
#include "SessionSweep.h"

#include <QCommandLineParser>

#include <cstdio>
#include <functional>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("export");

enum class ExportKind { Estimates, Measurements, Sweep };

// `export FILE.db --mcap OUT.mcap`: every topic of the recording in one file.
int exportMcap(const QCommandLineParser &parser, const QString &outputPath, bool csvToo)
{
    if (csvToo) {
        printError(kCommand, QStringLiteral("--csv and --mcap: one export at a time"));
        return ExitUsageError;
    }
    if (outputPath.isEmpty() || outputPath == QLatin1String("-")) {
        printError(kCommand, QStringLiteral("--mcap needs an output file name (MCAP is not written to stdout)"));
        return ExitUsageError;
    }
    const std::optional<QString> path = recordingPath(parser, kCommand);
    if (!path)
        return ExitUsageError;
    const OutputRules rules = outputRules({*path}, OutputOverwrite::Replace);
    if (const std::optional<int> code = refuseOutput(kCommand, QStringLiteral("--mcap"), outputPath, rules))
        return *code;
    Result<std::unique_ptr<SessionReader>> reader = openIntactRecording(*path, kCommand, parser.isSet(verboseOption()));
    if (!reader)
        return ExitDataError;
    Result<McapExportCounts> counts = exportSessionToMcap(**reader, outputPath.toStdString(), rules);
    if (!counts) {
        printError(kCommand, QString::fromStdString(counts.error()) + QStringLiteral("; nothing was written"));
        return ExitDataError;
    }
    std::printf("exported %llu messages on %zu topics to %s\n", static_cast<unsigned long long>(counts->messages),
                counts->messagesByTopic.size(), outputPath.toLocal8Bit().constData());
    return ExitOk;
}

} // namespace

Result<QString> recordingArgument(const QCommandLineParser &parser)
{
    const QStringList files = parser.positionalArguments();
    if (files.size() != 1)
        return Error{files.isEmpty()
                         ? std::string("a recording FILE.db is required")
                         : "one recording at a time; unexpected argument '" + files.at(1).toStdString() + "'"};
    if (std::optional<Error> problem = SessionReader::checkPath(files.first()))
        return std::move(*problem);
    return files.first();
}

OptionCheck readRecordingArgument(const QCommandLineParser &parser, QString &recording)
{
    Result<QString> path = recordingArgument(parser);
    if (!path)
        return OptionRefusal{QString::fromStdString(path.error())};
    recording = std::move(path).value();
    return std::nullopt;
}

std::optional<QString> recordingPath(const QCommandLineParser &parser, const QString &command)
{
    Result<QString> path = recordingArgument(parser);
    if (!path) {
        printError(command, QString::fromStdString(path.error()));
        return std::nullopt;
    }
    return std::move(path).value();
}

Result<std::unique_ptr<SessionReader>> openIntactRecording(const QString &path, const QString &command, bool verbose)
{
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    // A read may touch only some pages; the whole file is checked first so
    // damage anywhere is one clear error, never a partial result.
    std::vector<std::string> details;
    std::optional<Error> problem = reader ? (*reader)->checkIntegrity(&details) : Error{reader.error()};
    if (!problem)
        return reader;
    const bool listed = verbose || details.size() < 2;
    printError(command, QString::fromStdString(problem->message) +
                            (listed ? QString() : QStringLiteral("; --verbose lists them")));
    if (verbose)
        for (const std::string &detail : details)
            std::fprintf(stderr, "  %s\n", detail.c_str());
    return *problem;
}

std::variant<std::unique_ptr<SessionReader>, int> openRecordingArgument(const QCommandLineParser &parser,
                                                                        const QString &command)
{
    const std::optional<QString> path = recordingPath(parser, command);
    if (!path)
        return ExitUsageError;
    Result<std::unique_ptr<SessionReader>> reader = openIntactRecording(*path, command, parser.isSet(verboseOption()));
    if (!reader)
        return ExitDataError;
    return std::move(reader).value();
}

std::optional<int> CsvOutput::open(const QString &command, const QString &option, const QString &path,
                                   const QStringList &inputs)
{
    m_path = path;
    std::variant<OutputFile, int> file =
        openOutput(command, option, path, outputRules(inputs, OutputOverwrite::Replace, true));
    if (const int *code = std::get_if<int>(&file))
        return *code;
    m_file.emplace(std::move(std::get<OutputFile>(file)));
    return std::nullopt;
}

void CsvOutput::writeLine(std::string_view line)
{
    m_file->write(line);
    m_file->write("\n");
}

std::optional<QString> CsvOutput::commit()
{
    if (std::optional<Error> error = m_file->commit())
        return QString::fromStdString(error->message);
    return std::nullopt;
}

int runExportCommand(const QStringList &arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral("Export a session recording's rows as CSV."));
    parser.addPositionalArgument(QStringLiteral("FILE.db"), QStringLiteral("The session recording."));
    const QCommandLineOption csvOption(QStringLiteral("csv"), QStringLiteral("Write CSV to OUT.csv ('-' for stdout)."),
                                       QStringLiteral("OUT.csv"));
    const QCommandLineOption whatOption(
        QStringLiteral("what"),
        QStringLiteral(
            "estimates (one row per estimate, board and station), measurements "
            "(one row per RPP report) or sweep (every estimate of every sweep reading with its cell's truth); "
            "default estimates."),
        QStringLiteral("estimates|measurements|sweep"), QStringLiteral("estimates"));
    const QCommandLineOption mcapOption(QStringLiteral("mcap"),
                                        QStringLiteral("Write the whole recording as MCAP to OUT.mcap (estimates, "
                                                       "measurements, health and board info per board)."),
                                        QStringLiteral("OUT.mcap"));
    parser.addOptions({csvOption, whatOption, mcapOption, verboseOption()});
    if (const std::optional<int> code = parseCommandOptions(parser, arguments, kCommand))
        return *code;
    if (parser.isSet(mcapOption))
        return exportMcap(parser, parser.value(mcapOption), parser.isSet(csvOption));
    if (!parser.isSet(csvOption) || parser.value(csvOption).isEmpty()) {
        printError(kCommand, QStringLiteral("--csv OUT.csv is required"));
        return ExitUsageError;
    }
    const QString what = parser.value(whatOption).trimmed();
    ExportKind kind = ExportKind::Estimates;
    if (what == QLatin1String("measurements"))
        kind = ExportKind::Measurements;
    else if (what == QLatin1String("sweep"))
        kind = ExportKind::Sweep;
    else if (what != QLatin1String("estimates")) {
        printError(kCommand, QStringLiteral("--what must be estimates, measurements or sweep, got '%1'").arg(what));
        return ExitUsageError;
    }
    std::variant<std::unique_ptr<SessionReader>, int> opened = openRecordingArgument(parser, kCommand);
    if (const int *code = std::get_if<int>(&opened))
        return *code;
    SessionReader &reader = *std::get<std::unique_ptr<SessionReader>>(opened);
    CsvOutput output;
    if (const std::optional<int> code =
            output.open(kCommand, QStringLiteral("--csv"), parser.value(csvOption), {reader.path()}))
        return *code;

    qint64 rows = 0;
    const auto write = [&](const std::string &line) {
        output.writeLine(line);
        ++rows;
        return true;
    };
    std::optional<Error> error;
    const char *rowName = "estimates";
    switch (kind) {
    case ExportKind::Estimates:
        output.writeLine(kEstimateExportHeader);
        error = reader.forEachEstimate([&](const SessionEstimate &row) { return write(formatEstimateCsv(row)); });
        break;
    case ExportKind::Measurements:
        rowName = "RPP measurements";
        output.writeLine(measurementExportHeader());
        error =
            reader.forEachMeasurement([&](const SessionMeasurement &row) { return write(formatMeasurementCsv(row)); });
        break;
    case ExportKind::Sweep: {
        rowName = "sweep reading estimates";
        output.writeLine(kSweepReadingExportHeader);
        Result<qint64> readings = exportSweepReadings(reader, [&](const std::string &line) { output.writeLine(line); });
        if (readings)
            rows = *readings;
        else
            error = Error{readings.error()};
        break;
    }
    }
    if (error) {
        printError(kCommand, QString::fromStdString(error->message) +
                                 (output.toStdout() ? QString() : QStringLiteral("; nothing was written")));
        return ExitDataError;
    }
    if (const std::optional<QString> problem = output.commit()) {
        printError(kCommand, *problem);
        return ExitDataError;
    }
    if (!output.toStdout())
        std::printf("exported %lld %s to %s\n", static_cast<long long>(rows), rowName,
                    output.path().toLocal8Bit().constData());
    return ExitOk;
}

} // namespace reloki::cli
