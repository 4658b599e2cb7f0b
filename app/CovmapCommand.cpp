#include "Commands.h"

#include "CliCommon.h"
#include "CommandOptions.h"
#include "ExportCommand.h"
#include "SessionSweep.h"

#include <QCommandLineParser>

#include <cstdio>

namespace reloki::cli {

namespace {

const QString kCovmap = QStringLiteral("covmap");
const QString kCompare = QStringLiteral("covmap-compare");

struct MapSettings {
    QString csv;
    SweepEstimateSource source = SweepEstimateSource::Exact;
    QString method;
    bool verbose = false;
    QStringList recordings;
    std::shared_ptr<const CorrectionTable> correction; ///< covmap --correction
    QString correctionPath;
};

/// The table both commands start from: --csv, --method and --verbose.
CommandOptions<MapSettings> mapOptions(const QString &command, const QString &description)
{
    CommandOptions<MapSettings> options(command, description);
    const QCommandLineOption csv = csvOption(QStringLiteral("the CSV"));
    const QCommandLineOption method =
        makeOption("method",
                   QStringLiteral("exact or paper: re-estimate every reading from its recorded measurements with the "
                                  "station's estimator and that incidence model (the recorded threshold and biases); "
                                  "board: the board's own recorded estimates. Default exact."),
                   "exact|paper|board", QStringLiteral("exact"));
    options.add({csv, method}, [csv, method](const QCommandLineParser &parser, MapSettings &settings) -> OptionCheck {
        settings.csv = parser.value(csv);
        if (settings.csv.isEmpty())
            return refuse(QStringLiteral("--csv OUT.csv is required"));
        settings.method = parser.value(method).trimmed();
        if (settings.method == QLatin1String("paper"))
            settings.source = SweepEstimateSource::Paper;
        else if (settings.method == QLatin1String("board"))
            settings.source = SweepEstimateSource::Board;
        else if (settings.method != QLatin1String("exact"))
            return refuse(QStringLiteral("--method must be exact, paper or board, got '%1'").arg(settings.method));
        return std::nullopt;
    });
    options.add(verboseOption(), readFlag(verboseOption(), &MapSettings::verbose));
    return options;
}

// The map of one recording, or the exit code once the problem is reported.
std::variant<CovarianceMap, int> mapOf(SessionReader &reader, SweepEstimateSource source, const QString &command,
                                       const std::shared_ptr<const CorrectionTable> &correction = nullptr)
{
    Result<CovarianceMap> map = readCovarianceMap(reader, source, correction);
    if (!map) {
        printError(command, QString::fromStdString(map.error()));
        return ExitDataError;
    }
    return std::move(map).value();
}

// Writes the lines to the CSV output (opened before the map is computed, so
// a refused output costs no wait) as a whole; the exit code.
int writeCsv(const QString &command, CsvOutput &output, std::string_view header, const std::vector<std::string> &lines)
{
    output.writeLine(header);
    for (const std::string &line : lines)
        output.writeLine(line);
    if (const std::optional<QString> problem = output.commit()) {
        printError(command, *problem);
        return ExitDataError;
    }
    return ExitOk;
}

CommandOptions<MapSettings> covmapOptions()
{
    CommandOptions<MapSettings> options = mapOptions(
        kCovmap, QStringLiteral(
                     "The covariance map of a recorded sweep (pdoa-math.md, \"Covariance map\"): one CSV row per cell "
                     "with its readings, the mean azimuth, elevation and great-circle errors and det(Cov_e + "
                     "Cov_s)."));
    options.argument(QStringLiteral("FILE.db"), QStringLiteral("A session recording of a sweep."));
    const QCommandLineOption correction =
        makeOption("correction",
                   QStringLiteral("Correct the station's estimates with this direction-dependent correction table "
                                  "(reloki correction learn; exact or paper only)."),
                   "TABLE.json");
    options.add(correction, [correction](const QCommandLineParser &parser, MapSettings &settings) {
        return readCorrectionTable(parser, correction, settings.source == SweepEstimateSource::Board,
                                   QStringLiteral("--correction applies to the station's estimates (--method exact "
                                                  "or paper), not to the board's own"),
                                   settings.correctionPath, settings.correction);
    });
    options.check([](const QCommandLineParser &parser, MapSettings &settings) -> OptionCheck {
        settings.recordings = {QString()};
        return readRecordingArgument(parser, settings.recordings.front());
    });
    return options;
}

int writeCovmap(const MapSettings &settings)
{
    Result<std::unique_ptr<SessionReader>> reader =
        openIntactRecording(settings.recordings.front(), kCovmap, settings.verbose);
    if (!reader)
        return ExitDataError;
    CsvOutput output;
    const QStringList inputs{(*reader)->path(), settings.correctionPath};
    if (const std::optional<int> code = output.open(kCovmap, QStringLiteral("--csv"), settings.csv, inputs))
        return *code;
    std::variant<CovarianceMap, int> map = mapOf(**reader, settings.source, kCovmap, settings.correction);
    if (const int *code = std::get_if<int>(&map))
        return *code;

    const std::vector<CellFigures> figures = std::get<CovarianceMap>(map).figures();
    std::vector<std::string> lines;
    lines.reserve(figures.size());
    for (const CellFigures &cell : figures)
        lines.push_back(formatCellFiguresCsv(cell));
    const MapReadingCounts counts = countMapReadings(figures);
    if (const int code = writeCsv(kCovmap, output, kCovarianceMapHeader, lines); code != ExitOk)
        return code;
    const bool toStdout = settings.csv == QLatin1String("-");
    std::fprintf(toStdout ? stderr : stdout,
                 "covariance map of %zu cells: %d readings with a position, %d without (method %s%s)%s%s\n",
                 figures.size(), counts.withPosition, counts.noBearing, settings.method.toLocal8Bit().constData(),
                 settings.correction ? ", corrected" : "", toStdout ? "" : " to ",
                 toStdout ? "" : settings.csv.toLocal8Bit().constData());
    return ExitOk;
}

CommandOptions<MapSettings> compareOptions()
{
    CommandOptions<MapSettings> options = mapOptions(
        kCompare,
        QStringLiteral("Compare the covariance maps of two recorded sweeps cell by cell (pdoa-math.md): E = |az err| "
                       "+ |el err|, D = E_A - E_B; green (A better) when D < -10 deg, red (B better) when D > 10 deg, "
                       "yellow otherwise; none where either sweep has no reading with a position. Writes every cell "
                       "with its class and prints the counts."));
    options.argument(QStringLiteral("A.db"), QStringLiteral("The first sweep (A, e.g. the RTA)."));
    options.argument(QStringLiteral("B.db"), QStringLiteral("The second sweep (B, e.g. the orthogonal array)."));
    options.check([](const QCommandLineParser &parser, MapSettings &settings) -> OptionCheck {
        settings.recordings = parser.positionalArguments();
        if (settings.recordings.size() != 2)
            return refuse(
                QStringLiteral("two recordings A.db and B.db are required, got %1").arg(settings.recordings.size()));
        for (const QString &file : settings.recordings) {
            if (const std::optional<Error> problem = SessionReader::checkPath(file))
                return refuse(problem->message);
        }
        return std::nullopt;
    });
    return options;
}

int writeComparison(const MapSettings &settings)
{
    CsvOutput output;
    if (const std::optional<int> code =
            output.open(kCompare, QStringLiteral("--csv"), settings.csv, settings.recordings))
        return *code;
    std::vector<std::vector<CellFigures>> maps;
    for (const QString &file : settings.recordings) {
        Result<std::unique_ptr<SessionReader>> reader = openIntactRecording(file, kCompare, settings.verbose);
        if (!reader)
            return ExitDataError;
        std::variant<CovarianceMap, int> map = mapOf(**reader, settings.source, kCompare);
        if (const int *code = std::get_if<int>(&map))
            return *code;
        maps.push_back(std::get<CovarianceMap>(map).figures());
    }

    const MapComparison comparison = compareMaps(maps[0], maps[1]);
    std::vector<std::string> lines;
    lines.reserve(comparison.cells.size());
    for (const CellComparison &cell : comparison.cells)
        lines.push_back(formatCellComparisonCsv(cell));
    if (const int code = writeCsv(kCompare, output, kMapComparisonHeader, lines); code != ExitOk)
        return code;
    std::fprintf(settings.csv == QLatin1String("-") ? stderr : stdout,
                 "%zu cells: green %d (A better), yellow %d (comparable), red %d (B better), none %d\n",
                 comparison.cells.size(), comparison.green, comparison.yellow, comparison.red, comparison.none);
    return ExitOk;
}

} // namespace

int runCovmapCommand(const QStringList &arguments) { return covmapOptions().run(arguments, writeCovmap); }

int runCovmapCompareCommand(const QStringList &arguments) { return compareOptions().run(arguments, writeComparison); }

} // namespace reloki::cli
