#include "EstimateCommand.h"

#include "ArrayFile.h"
#include "BearingEstimator.h"
#include "CliCommon.h"
#include "EstimateCsv.h"
#include "MlBearingEstimator.h"

#include <QCommandLineParser>

#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("estimate");

// Everything the options decide, or the first problem found.
struct EstimateSetup {
    std::optional<BearingEstimator> linear;            ///< --method exact or paper
    std::optional<MlBearingEstimator> ml;              ///< --method ml
    std::shared_ptr<const CorrectionTable> correction; ///< --correction; nullptr: none
    QString input;
    QString output;
    QStringList inputs; ///< every file read (the output may be none of them)
};

Result<ArrayGeometry> buildGeometry(const QString &array, const Carrier &carrier, double spacing)
{
    if (array == QLatin1String("rta"))
        return ArrayGeometry::rta(carrier, spacing);
    if (array == QLatin1String("orthogonal"))
        return ArrayGeometry::orthogonal(carrier, spacing);
    const Result<std::string> text = readTextFile(array.toStdString());
    if (!text)
        return Error{text.error()};
    const Result<ArrayGeometry::Positions> positions = parsePositionsJson(*text);
    if (!positions)
        return Error{array.toStdString() + ": " + positions.error()};
    Result<ArrayGeometry> geometry = ArrayGeometry::fromPositions(*positions, carrier);
    if (!geometry)
        return Error{array.toStdString() + ": " + geometry.error()};
    return geometry;
}

/// Nullopt to go on; else the exit code, the problem already reported.
std::optional<int> parseOptions(const QStringList &arguments, EstimateSetup &setup)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral("Bearing and position from per-antenna phases and a range."));
    const QCommandLineOption arrayOption(QStringLiteral("array"),
                                         QStringLiteral("rta, orthogonal or an array file FILE.json (default rta)."),
                                         QStringLiteral("rta|orthogonal|FILE.json"), QStringLiteral("rta"));
    const QCommandLineOption channelOption(QStringLiteral("channel"),
                                           QStringLiteral("Radio channel, 5 or 9 (default 5)."), QStringLiteral("5|9"),
                                           QStringLiteral("5"));
    const QCommandLineOption spacingOption(
        QStringLiteral("spacing"),
        QStringLiteral("Edge as a fraction of lambda/2 for rta and orthogonal (default 0.95)."), QStringLiteral("S"),
        QStringLiteral("0.95"));
    const QCommandLineOption methodOption(QStringLiteral("method"),
                                          QStringLiteral("exact or paper (incidence model of the linear solve) or ml "
                                                         "(maximum likelihood over the sphere; default exact)."),
                                          QStringLiteral("exact|paper|ml"), QStringLiteral("exact"));
    const QCommandLineOption noiseOption(
        QStringLiteral("noise-deg"),
        QStringLiteral("With ml: the per-antenna phase noise it assumes, deg (default 4)."), QStringLiteral("S"),
        QStringLiteral("4"));
    const QCommandLineOption thresholdOption(
        QStringLiteral("threshold-deg"), QStringLiteral("Mask rows with |phase difference| above T deg (default 165)."),
        QStringLiteral("T"), QStringLiteral("165"));
    const QCommandLineOption biasOption(QStringLiteral("bias-deg"),
                                        QStringLiteral("Six per-pair biases in deg, pair order (default zeros)."),
                                        QStringLiteral("b1,b2,b3,b4,b5,b6"), QStringLiteral("0,0,0,0,0,0"));
    const QCommandLineOption correctionOption(
        QStringLiteral("correction"),
        QStringLiteral("Correct every estimate with this direction-dependent correction table (reloki correction "
                       "learn); it must be for this --array and --channel."),
        QStringLiteral("TABLE.json"));
    const QCommandLineOption inputOption(QStringLiteral("input"), QStringLiteral("Input CSV (default stdin)."),
                                         QStringLiteral("FILE"));
    const QCommandLineOption outputOption(QStringLiteral("output"), QStringLiteral("Output CSV (default stdout)."),
                                          QStringLiteral("FILE"));
    parser.addOptions({arrayOption, channelOption, spacingOption, methodOption, noiseOption, thresholdOption,
                       biasOption, correctionOption, inputOption, outputOption});
    if (const std::optional<int> code = parseOptionsOnly(parser, arguments, kCommand))
        return *code;

    const QString channelText = parser.value(channelOption).trimmed();
    bool channelOk = false;
    const int channel = channelText.toInt(&channelOk);
    const std::optional<Carrier> carrier = channelOk ? Carrier::forChannel(channel) : std::nullopt;
    if (!carrier)
        return usageError(kCommand, "--channel must be 5 or 9, got '" + channelText.toStdString() + "'");

    const std::optional<double> spacing = parseFiniteNumber(parser.value(spacingOption));
    if (!spacing || *spacing <= 0.0)
        return usageError(kCommand, "--spacing must be a positive number, got '" +
                                        parser.value(spacingOption).toStdString() + "'");

    EstimatorConfig config;
    const QString method = parser.value(methodOption).trimmed();
    const bool maximumLikelihood = method == QLatin1String("ml");
    if (method == QLatin1String("exact"))
        config.incidence = IncidenceModel::Exact;
    else if (method == QLatin1String("paper"))
        config.incidence = IncidenceModel::Paper;
    else if (!maximumLikelihood)
        return usageError(kCommand, "--method must be exact, paper or ml, got '" + method.toStdString() + "'");

    const std::optional<double> noiseDeg = parseFiniteNumber(parser.value(noiseOption));
    if (!noiseDeg || *noiseDeg <= 0.0 || *noiseDeg > 180.0)
        return usageError(kCommand, "--noise-deg must be a number within 0..180 and above 0, got '" +
                                        parser.value(noiseOption).toStdString() + "'");
    MlOptions mlOptions;
    mlOptions.phaseNoiseRad = degToRad(*noiseDeg);

    const std::optional<double> threshold = parseFiniteNumber(parser.value(thresholdOption));
    if (!threshold || *threshold < 0.0 || *threshold > 180.0)
        return usageError(kCommand, "--threshold-deg must be a number within 0..180, got '" +
                                        parser.value(thresholdOption).toStdString() + "'");
    config.thresholdRad = degToRad(*threshold);

    const QStringList biases = parser.value(biasOption).split(QLatin1Char(','));
    if (biases.size() != static_cast<qsizetype>(kPairCount))
        return usageError(
            kCommand,
            "--bias-deg takes 6 comma-separated numbers in pair order (2,1),(3,2),(1,3),(4,1),(4,2),(4,3); got " +
                std::to_string(biases.size()));
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const std::optional<double> bias = parseFiniteNumber(biases[static_cast<qsizetype>(pair)]);
        if (!bias)
            return usageError(kCommand, "--bias-deg value " + std::to_string(pair + 1) + " (pair " + pairLabel(pair) +
                                            ") is not a number: '" +
                                            biases[static_cast<qsizetype>(pair)].toStdString() + "'");
        config.biasRad[pair] = degToRad(*bias);
    }

    const Result<ArrayGeometry> geometry = buildGeometry(parser.value(arrayOption), *carrier, *spacing);
    if (!geometry)
        return usageError(kCommand, "--array: " + geometry.error());

    if (parser.isSet(correctionOption)) {
        Result<std::shared_ptr<const CorrectionTable>> table = loadCorrectionOption(parser.value(correctionOption));
        if (!table)
            return usageError(kCommand, table.error());
        if (const std::optional<std::string> problem = (*table)->target().mismatch(*geometry))
            return usageError(kCommand,
                              "--correction " + parser.value(correctionOption).toStdString() + ": " + *problem);
        setup.correction = std::move(table).value();
    }
    if (maximumLikelihood)
        setup.ml.emplace(*geometry, config, mlOptions);
    else
        setup.linear.emplace(*geometry, config);
    setup.input = parser.value(inputOption);
    setup.inputs = {setup.input, parser.value(arrayOption), parser.value(correctionOption)};
    setup.output = parser.value(outputOption);
    return std::nullopt;
}

} // namespace

int runEstimateCommand(const QStringList &arguments)
{
    EstimateSetup setup;
    if (const std::optional<int> code = parseOptions(arguments, setup))
        return *code;

    std::ifstream inputFile;
    if (!setup.input.isEmpty()) {
        inputFile.open(setup.input.toStdString(), std::ios::binary);
        if (!inputFile) {
            printError(kCommand, QStringLiteral("--input: cannot open ") + setup.input);
            return ExitUsageError;
        }
    }
    // Checked before a row is read: the input is left untouched.
    std::optional<OutputFile> outputFile;
    if (!setup.output.isEmpty()) {
        std::variant<OutputFile, int> opened = openOutput(kCommand, QStringLiteral("--output"), setup.output,
                                                          outputRules(setup.inputs, OutputOverwrite::Replace, true));
        if (const int *code = std::get_if<int>(&opened))
            return *code;
        outputFile.emplace(std::move(std::get<OutputFile>(opened)));
    }
    std::istream &input = setup.input.isEmpty() ? std::cin : inputFile;
    std::ostream &output = outputFile ? outputFile->stream() : std::cout;

    // The method's estimator, wrapped in the correction when one is given.
    const PhaseEstimator base =
        setup.ml ? PhaseEstimator([&ml = *setup.ml](const std::array<double, kAntennaCount> &phases) {
            return ml.estimate(phases);
        })
                 : PhaseEstimator([&linear = *setup.linear](const std::array<double, kAntennaCount> &phases) {
                       return linear.estimate(phases);
                   });
    const std::array<double, kPairCount> &biases =
        setup.ml ? setup.ml->config().biasRad : setup.linear->config().biasRad;
    const EstimateRunSummary summary =
        setup.correction
            ? runEstimateCsv(
                  input, output, std::cerr,
                  RowEstimator([&](const std::array<double, kAntennaCount> &phases, std::optional<double> gap) {
                      return estimateWithCorrection(*setup.correction, base, biases, phases, gap);
                  }))
            : runEstimateCsv(input, output, std::cerr, base);
    output.flush();
    if (!output) {
        printError(kCommand, QStringLiteral("writing the output failed"));
        return ExitDataError;
    }
    if (outputFile) {
        if (const std::optional<Error> error = outputFile->commit()) {
            printError(kCommand, QStringLiteral("--output: ") + QString::fromStdString(error->message));
            return ExitDataError;
        }
    }
    if (summary.badRows > 0)
        printError(kCommand, QStringLiteral("%1 of %2 rows were bad_input").arg(summary.badRows).arg(summary.rows));
    return summary.exitCode();
}

} // namespace reloki::cli
