#include "ExportCommand.h"

#include "CliCommon.h"
#include "Commands.h"
#include "CommandOptions.h"
#include "ReplayLink.h"
#include "SessionMcapExport.h"
#include "SessionReader.h"
#include "SessionReaderCsv.h"

#include <QCommandLineParser>

#include <cstdio>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("export");

struct ExportSettings {
    QString recording;
    QString csv;
    QString mcap; ///< set: the MCAP export, else the CSV
    SessionCsvExport kind = SessionCsvExport::Estimates;
    bool verbose = false;
};

CommandOptions<ExportSettings> exportOptions()
{
    CommandOptions<ExportSettings> options(kCommand, QStringLiteral("Export a session recording's rows as CSV."));
    options.argument(QStringLiteral("FILE.db"), QStringLiteral("The session recording."));
    const QCommandLineOption csv = csvOption(QStringLiteral("CSV"));
    const QCommandLineOption what =
        makeOption("what",
                   QStringLiteral("estimates (one row per estimate, board and station), measurements "
                                  "(one row per RPP report), sweep (every estimate of every sweep reading with its "
                                  "cell's truth) or swarm (every board's recorded pose in the swarm frame); default "
                                  "estimates."),
                   "estimates|measurements|sweep|swarm", QStringLiteral("estimates"));
    const QCommandLineOption mcap =
        makeOption("mcap",
                   QStringLiteral("Write the whole recording as MCAP to OUT.mcap (estimates, measurements, health "
                                  "and board info per board)."),
                   "OUT.mcap");
    options.add({csv, what, mcap});
    options.add(verboseOption(), readFlag(verboseOption(), &ExportSettings::verbose));
    options.check([csv, what, mcap](const QCommandLineParser &parser, ExportSettings &settings) -> OptionCheck {
        if (parser.isSet(mcap)) {
            settings.mcap = parser.value(mcap);
            if (parser.isSet(csv))
                return refuse(QStringLiteral("--csv and --mcap: one export at a time"));
            if (settings.mcap.isEmpty() || settings.mcap == QLatin1String("-"))
                return refuse(QStringLiteral("--mcap needs an output file name (MCAP is not written to stdout)"));
            return readRecordingArgument(parser, settings.recording);
        }
        settings.csv = parser.value(csv);
        if (settings.csv.isEmpty())
            return refuse(QStringLiteral("--csv OUT.csv is required"));
        const QString name = parser.value(what).trimmed();
        const std::optional<SessionCsvExport> chosen = sessionCsvExportFromName(name.toStdString());
        if (!chosen)
            return refuse(QStringLiteral("--what must be estimates, measurements, sweep or swarm, got '%1'").arg(name));
        settings.kind = *chosen;
        return readRecordingArgument(parser, settings.recording);
    });
    return options;
}

// `export FILE.db --mcap OUT.mcap`: every topic of the recording in one file.
int exportMcap(const ExportSettings &settings)
{
    const OutputRules rules = outputRules({settings.recording}, OutputOverwrite::Replace);
    if (const std::optional<int> code = refuseOutput(kCommand, QStringLiteral("--mcap"), settings.mcap, rules))
        return *code;
    Result<std::unique_ptr<SessionReader>> reader = openIntactRecording(settings.recording, kCommand, settings.verbose);
    if (!reader)
        return ExitDataError;
    Result<McapExportCounts> counts = exportSessionToMcap(**reader, settings.mcap.toStdString(), rules);
    if (!counts) {
        printError(kCommand, QString::fromStdString(counts.error()) + QStringLiteral("; nothing was written"));
        return ExitDataError;
    }
    std::printf("exported %llu messages on %zu topics to %s\n", static_cast<unsigned long long>(counts->messages),
                counts->messagesByTopic.size(), settings.mcap.toLocal8Bit().constData());
    return ExitOk;
}

int exportCsv(const ExportSettings &settings)
{
    Result<std::unique_ptr<SessionReader>> opened = openIntactRecording(settings.recording, kCommand, settings.verbose);
    if (!opened)
        return ExitDataError;
    SessionReader &reader = **opened;
    CsvOutput output;
    if (const std::optional<int> code = output.open(kCommand, QStringLiteral("--csv"), settings.csv, {reader.path()}))
        return *code;
    const Result<qint64> rows =
        exportSessionCsv(reader, settings.kind, [&output](const std::string &line) { output.writeLine(line); });
    if (!rows) {
        printError(kCommand, QString::fromStdString(rows.error()) +
                                 (output.toStdout() ? QString() : QStringLiteral("; nothing was written")));
        return ExitDataError;
    }
    if (const std::optional<QString> problem = output.commit()) {
        printError(kCommand, *problem);
        return ExitDataError;
    }
    if (!output.toStdout())
        std::printf("exported %lld %s to %s\n", static_cast<long long>(*rows), sessionCsvRowsName(settings.kind).data(),
                    output.path().toLocal8Bit().constData());
    return ExitOk;
}

} // namespace

OptionCheck readRecordingArgument(const QCommandLineParser &parser, QString &recording)
{
    const QStringList files = parser.positionalArguments();
    if (files.size() != 1)
        return refuse(files.isEmpty()
                          ? QStringLiteral("a recording FILE.db is required")
                          : QStringLiteral("one recording at a time; unexpected argument '%1'").arg(files.at(1)));
    if (const std::optional<Error> problem = SessionReader::checkPath(files.first()))
        return refuse(problem->message);
    recording = files.first();
    return std::nullopt;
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

std::unique_ptr<ReplayClock> openReplayClock(const QString &path, const QString &command, bool verbose)
{
    Result<std::unique_ptr<SessionReader>> reader = openIntactRecording(path, command, verbose);
    if (!reader)
        return nullptr;
    Result<std::unique_ptr<ReplayClock>> clock = ReplayClock::create(std::move(reader).value());
    if (!clock) {
        printError(command, QString::fromStdString(clock.error()));
        return nullptr;
    }
    return std::move(clock).value();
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
    return exportOptions().run(arguments, [](const ExportSettings &settings) {
        return settings.mcap.isEmpty() ? exportCsv(settings) : exportMcap(settings);
    });
}

} // namespace reloki::cli
