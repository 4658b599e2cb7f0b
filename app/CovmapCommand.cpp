#include "CovmapCommand.h"

#include "CliCommon.h"
#include "ExportCommand.h"
#include "SessionSweep.h"

#include <QCommandLineParser>

#include <cstdio>

namespace reloki::cli {

namespace {

const QString kCovmap = QStringLiteral("covmap");
const QString kCompare = QStringLiteral("covmap-compare");

struct MapOptions {
    QCommandLineOption csv{QStringLiteral("csv"), QStringLiteral("Write the CSV to OUT.csv ('-' for stdout)."),
                           QStringLiteral("OUT.csv")};
    QCommandLineOption method{QStringLiteral("method"),
                              QStringLiteral("exact or paper: re-estimate every reading from its recorded measurements "
                                             "with the station's estimator and that incidence model (the recorded "
                                             "threshold and biases); board: the board's own recorded estimates. "
                                             "Default exact."),
                              QStringLiteral("exact|paper|board"), QStringLiteral("exact")};

    void addTo(QCommandLineParser &parser) const { parser.addOptions({csv, method, verboseOption()}); }

    /// The source the options ask for and the CSV path, or the exit code
    /// once the problem is reported.
    std::optional<int> read(const QCommandLineParser &parser, const QString &command, SweepEstimateSource &source,
                            QString &csvPath) const
    {
        if (!parser.isSet(csv) || parser.value(csv).isEmpty()) {
            printError(command, QStringLiteral("--csv OUT.csv is required"));
            return ExitUsageError;
        }
        csvPath = parser.value(csv);
        const QString name = parser.value(method).trimmed();
        if (name == QLatin1String("exact"))
            source = SweepEstimateSource::Exact;
        else if (name == QLatin1String("paper"))
            source = SweepEstimateSource::Paper;
        else if (name == QLatin1String("board"))
            source = SweepEstimateSource::Board;
        else {
            printError(command, QStringLiteral("--method must be exact, paper or board, got '%1'").arg(name));
            return ExitUsageError;
        }
        return std::nullopt;
    }
};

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

} // namespace

int runCovmapCommand(const QStringList &arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "The covariance map of a recorded sweep (pdoa-math.md, \"Covariance map\"): one CSV row per cell with its "
        "readings, the mean azimuth, elevation and great-circle errors and det(Cov_e + Cov_s)."));
    parser.addPositionalArgument(QStringLiteral("FILE.db"), QStringLiteral("A session recording of a sweep."));
    const MapOptions options;
    options.addTo(parser);
    const QCommandLineOption correctionOption(
        QStringLiteral("correction"),
        QStringLiteral("Correct the station's estimates with this direction-dependent correction table "
                       "(reloki correction learn; exact or paper only)."),
        QStringLiteral("TABLE.json"));
    parser.addOption(correctionOption);
    if (const std::optional<int> code = parseCommandOptions(parser, arguments, kCovmap))
        return *code;
    SweepEstimateSource source = SweepEstimateSource::Exact;
    QString csvPath;
    if (const std::optional<int> code = options.read(parser, kCovmap, source, csvPath))
        return *code;
    std::shared_ptr<const CorrectionTable> correction;
    if (parser.isSet(correctionOption)) {
        if (source == SweepEstimateSource::Board) {
            printError(kCovmap, QStringLiteral("--correction applies to the station's estimates (--method exact or "
                                               "paper), not to the board's own"));
            return ExitUsageError;
        }
        Result<std::shared_ptr<const CorrectionTable>> table = loadCorrectionOption(parser.value(correctionOption));
        if (!table) {
            printError(kCovmap, QString::fromStdString(table.error()));
            return ExitUsageError;
        }
        correction = std::move(table).value();
    }
    std::variant<std::unique_ptr<SessionReader>, int> opened = openRecordingArgument(parser, kCovmap);
    if (const int *code = std::get_if<int>(&opened))
        return *code;
    CsvOutput output;
    const QStringList inputs{std::get<std::unique_ptr<SessionReader>>(opened)->path(), parser.value(correctionOption)};
    if (const std::optional<int> code = output.open(kCovmap, QStringLiteral("--csv"), csvPath, inputs))
        return *code;
    std::variant<CovarianceMap, int> map =
        mapOf(*std::get<std::unique_ptr<SessionReader>>(opened), source, kCovmap, correction);
    if (const int *code = std::get_if<int>(&map))
        return *code;

    const std::vector<CellFigures> figures = std::get<CovarianceMap>(map).figures();
    std::vector<std::string> lines;
    lines.reserve(figures.size());
    int withBearing = 0;
    int noBearing = 0;
    for (const CellFigures &cell : figures) {
        lines.push_back(formatCellFiguresCsv(cell));
        withBearing += cell.withPosition();
        noBearing += cell.noBearing;
    }
    if (const int code = writeCsv(kCovmap, output, kCovarianceMapHeader, lines); code != ExitOk)
        return code;
    std::fprintf(csvPath == QLatin1String("-") ? stderr : stdout,
                 "covariance map of %zu cells: %d readings with a position, %d without (method %s%s)%s%s\n",
                 figures.size(), withBearing, noBearing,
                 parser.value(options.method).trimmed().toLocal8Bit().constData(), correction ? ", corrected" : "",
                 csvPath == QLatin1String("-") ? "" : " to ",
                 csvPath == QLatin1String("-") ? "" : csvPath.toLocal8Bit().constData());
    return ExitOk;
}

int runCovmapCompareCommand(const QStringList &arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Compare the covariance maps of two recorded sweeps cell by cell (pdoa-math.md): E = |az err| + |el err|, "
        "D = E_A - E_B; green (A better) when D < -10 deg, red (B better) when D > 10 deg, yellow otherwise; none "
        "where either sweep has no reading with a position. Writes every cell with its class and prints the counts."));
    parser.addPositionalArgument(QStringLiteral("A.db"), QStringLiteral("The first sweep (A, e.g. the RTA)."));
    parser.addPositionalArgument(QStringLiteral("B.db"),
                                 QStringLiteral("The second sweep (B, e.g. the orthogonal array)."));
    const MapOptions options;
    options.addTo(parser);
    if (const std::optional<int> code = parseCommandOptions(parser, arguments, kCompare))
        return *code;
    SweepEstimateSource source = SweepEstimateSource::Exact;
    QString csvPath;
    if (const std::optional<int> code = options.read(parser, kCompare, source, csvPath))
        return *code;
    const QStringList files = parser.positionalArguments();
    if (files.size() != 2) {
        printError(kCompare, QStringLiteral("two recordings A.db and B.db are required, got %1").arg(files.size()));
        return ExitUsageError;
    }
    for (const QString &file : files) {
        if (const std::optional<Error> problem = SessionReader::checkPath(file)) {
            printError(kCompare, QString::fromStdString(problem->message));
            return ExitUsageError;
        }
    }
    CsvOutput output;
    if (const std::optional<int> code = output.open(kCompare, QStringLiteral("--csv"), csvPath, files))
        return *code;
    std::vector<std::vector<CellFigures>> maps;
    for (const QString &file : files) {
        Result<std::unique_ptr<SessionReader>> reader =
            openIntactRecording(file, kCompare, parser.isSet(verboseOption()));
        if (!reader)
            return ExitDataError;
        std::variant<CovarianceMap, int> map = mapOf(**reader, source, kCompare);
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
    std::fprintf(csvPath == QLatin1String("-") ? stderr : stdout,
                 "%zu cells: green %d (A better), yellow %d (comparable), red %d (B better), none %d\n",
                 comparison.cells.size(), comparison.green, comparison.yellow, comparison.red, comparison.none);
    return ExitOk;
}

} // namespace reloki::cli
