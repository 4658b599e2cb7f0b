#include "Commands.h"

#include "ArrayFile.h"
#include "CliCommon.h"
#include "CommandOptions.h"
#include "EstimateCsv.h"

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
    // What the options read, before the estimator is made of them.
    std::optional<Carrier> carrier;
    double spacing = 0.0;
    std::optional<ArrayGeometry> geometry;

    EstimateMethod method; ///< --method, its settings, --correction
    QString input;
    QString output;
    QStringList inputs; ///< every file read (the output may be none of them)
};

OptionCheck readBiases(const QString &text, EstimatorConfig &config)
{
    const QStringList biases = text.split(QLatin1Char(','));
    if (biases.size() != static_cast<qsizetype>(kPairCount))
        return refuse("--bias-deg takes 6 comma-separated numbers in pair order (2,1),(3,2),(1,3),(4,1),(4,2),(4,3); "
                      "got " +
                      std::to_string(biases.size()));
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const std::optional<double> bias = parseFiniteNumber(biases[static_cast<qsizetype>(pair)]);
        if (!bias)
            return refuse("--bias-deg value " + std::to_string(pair + 1) + " (pair " + pairLabel(pair) +
                          ") is not a number: '" + biases[static_cast<qsizetype>(pair)].toStdString() + "'");
        config.biasRad[pair] = degToRad(*bias);
    }
    return std::nullopt;
}

/// A row's reader: an angle in degrees within 0..180 (`aboveZero`: 0
/// refused too), as radians into `field(setup)`.
template <class Field>
CommandOptions<EstimateSetup>::Reader halfTurnDegrees(const QCommandLineOption &option, bool aboveZero, Field field)
{
    return [option, aboveZero, field](const QCommandLineParser &parser, EstimateSetup &setup) -> OptionCheck {
        const std::optional<double> degrees = parseFiniteNumber(parser.value(option));
        if (!degrees || *degrees < 0.0 || (aboveZero && *degrees <= 0.0) || *degrees > 180.0)
            return refuse("--" + option.names().first().toStdString() + " must be a number within 0..180" +
                          (aboveZero ? " and above 0" : "") + ", got '" + parser.value(option).toStdString() + "'");
        field(setup) = degToRad(*degrees);
        return std::nullopt;
    };
}

/// The rows that make the estimator: the array, its radio and the method.
void addEstimatorOptions(CommandOptions<EstimateSetup> &options)
{
    const QCommandLineOption array =
        makeOption("array", QStringLiteral("rta, orthogonal or an array file FILE.json (default rta)."),
                   "rta|orthogonal|FILE.json", QStringLiteral("rta"));
    options.add(array);
    const QCommandLineOption channel =
        makeOption("channel", QStringLiteral("Radio channel, 5 or 9 (default 5)."), "5|9", QStringLiteral("5"));
    options.add(channel, [channel](const QCommandLineParser &parser, EstimateSetup &setup) -> OptionCheck {
        const QString text = parser.value(channel).trimmed();
        bool ok = false;
        const int number = text.toInt(&ok);
        setup.carrier = ok ? Carrier::forChannel(number) : std::nullopt;
        if (!setup.carrier)
            return refuse("--channel must be 5 or 9, got '" + text.toStdString() + "'");
        return std::nullopt;
    });
    const QCommandLineOption spacing =
        makeOption("spacing", QStringLiteral("Edge as a fraction of lambda/2 for rta and orthogonal (default 0.95)."),
                   "S", QStringLiteral("0.95"));
    options.add(spacing, [spacing](const QCommandLineParser &parser, EstimateSetup &setup) -> OptionCheck {
        const std::optional<double> edge = parseFiniteNumber(parser.value(spacing));
        if (!edge || *edge <= 0.0)
            return refuse("--spacing must be a positive number, got '" + parser.value(spacing).toStdString() + "'");
        setup.spacing = *edge;
        return std::nullopt;
    });
    const QCommandLineOption method =
        makeOption("method",
                   QStringLiteral("exact or paper (incidence model of the linear solve) or ml (maximum likelihood "
                                  "over the sphere; default exact)."),
                   "exact|paper|ml", QStringLiteral("exact"));
    options.add(method, [method](const QCommandLineParser &parser, EstimateSetup &setup) -> OptionCheck {
        const QString name = parser.value(method).trimmed();
        setup.method.maximumLikelihood = name == QLatin1String("ml");
        if (name == QLatin1String("exact"))
            setup.method.config.incidence = IncidenceModel::Exact;
        else if (name == QLatin1String("paper"))
            setup.method.config.incidence = IncidenceModel::Paper;
        else if (!setup.method.maximumLikelihood)
            return refuse("--method must be exact, paper or ml, got '" + name.toStdString() + "'");
        return std::nullopt;
    });
    const QCommandLineOption noise =
        makeOption("noise-deg", QStringLiteral("With ml: the per-antenna phase noise it assumes, deg (default 4)."),
                   "S", QStringLiteral("4"));
    options.add(noise, halfTurnDegrees(noise, true,
                                       [](EstimateSetup &setup) -> double & { return setup.method.ml.phaseNoiseRad; }));
    const QCommandLineOption threshold =
        makeOption("threshold-deg", QStringLiteral("Mask rows with |phase difference| above T deg (default 165)."), "T",
                   QStringLiteral("165"));
    options.add(threshold, halfTurnDegrees(threshold, false, [](EstimateSetup &setup) -> double & {
                    return setup.method.config.thresholdRad;
                }));
    const QCommandLineOption bias =
        makeOption("bias-deg", QStringLiteral("Six per-pair biases in deg, pair order (default zeros)."),
                   "b1,b2,b3,b4,b5,b6", QStringLiteral("0,0,0,0,0,0"));
    options.add(bias, [bias](const QCommandLineParser &parser, EstimateSetup &setup) {
        return readBiases(parser.value(bias), setup.method.config);
    });
    options.check([array](const QCommandLineParser &parser, EstimateSetup &setup) -> OptionCheck {
        Result<ArrayGeometry> geometry =
            arrayFromNameOrFile(parser.value(array).toStdString(), *setup.carrier, setup.spacing);
        if (!geometry)
            return refuse("--array: " + geometry.error());
        setup.geometry = std::move(geometry).value();
        setup.inputs.append(parser.value(array));
        return std::nullopt;
    });
}

CommandOptions<EstimateSetup> estimateOptions()
{
    CommandOptions<EstimateSetup> options(kCommand,
                                          QStringLiteral("Bearing and position from per-antenna phases and a range."));
    addEstimatorOptions(options);
    const QCommandLineOption correction =
        makeOption("correction",
                   QStringLiteral("Correct every estimate with this direction-dependent correction table (reloki "
                                  "correction learn); it must be for this --array and --channel."),
                   "TABLE.json");
    const QCommandLineOption input = makeOption("input", QStringLiteral("Input CSV (default stdin)."), "FILE");
    const QCommandLineOption output = makeOption("output", QStringLiteral("Output CSV (default stdout)."), "FILE");
    options.add(correction, [correction](const QCommandLineParser &parser, EstimateSetup &setup) -> OptionCheck {
        setup.inputs.append(parser.value(correction));
        if (!parser.isSet(correction))
            return std::nullopt;
        Result<std::shared_ptr<const CorrectionTable>> table = loadCorrectionOption(parser.value(correction));
        if (!table)
            return refuse(table.error());
        if (const std::optional<std::string> problem = (*table)->target().mismatch(*setup.geometry))
            return refuse("--correction " + parser.value(correction).toStdString() + ": " + *problem);
        setup.method.correction = std::move(table).value();
        return std::nullopt;
    });
    options.add({input, output}, [input, output](const QCommandLineParser &parser, EstimateSetup &setup) {
        setup.input = parser.value(input);
        setup.inputs.prepend(setup.input);
        setup.output = parser.value(output);
        return OptionCheck();
    });
    return options;
}

int runEstimate(EstimateSetup &setup)
{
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

    const EstimateRunSummary summary = runEstimateCsv(input, output, std::cerr, *setup.geometry, setup.method);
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

} // namespace

int runEstimateCommand(const QStringList &arguments) { return estimateOptions().run(arguments, runEstimate); }

} // namespace reloki::cli
