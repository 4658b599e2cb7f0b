#include "TrackCommand.h"

#include "Angles.h"
#include "BoardEstimator.h"
#include "CliCommon.h"
#include "SimOptions.h"
#include "TrackingEvaluation.h"

#include <QCommandLineParser>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cstdio>
#include <memory>
#include <optional>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("track");

constexpr double kMaxDurationS = 86'400.0;
/// The board's low-pass weight the comparison uses by default.
constexpr double kDefaultLowpassAlpha = sim::kDefaultLowpassAlpha;

struct TrackSettings : sim::TrackingEvaluationSettings {
    QString correctionPath; ///< --correction
    bool json = false;
};

/// The paper scenario with `seed`, read by the simulator's own option
/// parser, so --seed means (and is checked) exactly as for `reloki sim`.
Result<sim::ScenarioConfig> paperScenario(const QString &seed)
{
    QCommandLineParser simParser;
    const SimOptions simOptions;
    simOptions.addTo(simParser);
    if (!simParser.parse(
            {QStringLiteral("reloki"), QStringLiteral("--scenario=paper-3agents"), QStringLiteral("--seed=") + seed}))
        return Error{simParser.errorText().toStdString()};
    return simOptions.scenario(simParser);
}

/// Nullopt to go on; else the exit code, the problem already reported.
std::optional<int> parseOptions(const QStringList &arguments, TrackSettings &settings)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Run the paper scenario (a static receiver, one agent circling, one on a curved path) in the simulator as fast "
        "as the computer allows, estimate every RPP the receiver gets with the station's estimator, track each "
        "neighbour with the constant-velocity Kalman filter and compare with the simulator's truth: RMS position error "
        "of the raw estimates, of the filtered track and of the board's low-pass filter, and the filtered track's lag. "
        "With --json, one JSON object on the last line."));
    const QCommandLineOption simulateOption(QStringLiteral("simulate"),
                                            QStringLiteral("Track the in-process simulated boards (required)."));
    const QCommandLineOption seedOption = SimOptions::seedOption();
    const QCommandLineOption durationOption(QStringLiteral("duration"),
                                            QStringLiteral("Simulated seconds (default 60: three laps of the circle)."),
                                            QStringLiteral("S"), QStringLiteral("60"));
    const QCommandLineOption rangeSigmaOption(QStringLiteral("range-sigma"),
                                              QStringLiteral("Range noise the tracker assumes, metres (default 0.1)."),
                                              QStringLiteral("M"), QString::number(kDefaultRangeSigmaM));
    const QCommandLineOption bearingSigmaOption(
        QStringLiteral("bearing-sigma-deg"),
        QStringLiteral("Bearing error the tracker assumes beyond the estimator's own covariance (all of it when the "
                       "estimator gives none), degrees (default %1).")
            .arg(radToDeg(kDefaultBearingSigmaRad)),
        QStringLiteral("D"), QString::number(radToDeg(kDefaultBearingSigmaRad)));
    const QCommandLineOption processNoiseOption(
        QStringLiteral("process-noise"),
        QStringLiteral("Spectral density of the white acceleration, m^2/s^3 per axis (default %1).")
            .arg(TrackerConfig{}.accelerationPsd),
        QStringLiteral("Q"), QString::number(TrackerConfig{}.accelerationPsd));
    const QCommandLineOption lowpassOption(
        QStringLiteral("lowpass-alpha"),
        QStringLiteral("Weight of a new bearing in the board's low-pass filter compared with (default %1).")
            .arg(kDefaultLowpassAlpha),
        QStringLiteral("A"), QString::number(kDefaultLowpassAlpha));
    const QCommandLineOption calibrationOption(
        QStringLiteral("calibration"),
        QStringLiteral("exact (default): the receiver's per-pair biases cancel its cable offsets, as a calibration "
                       "leaves them; none: the factory biases (zero)."),
        QStringLiteral("exact|none"), QStringLiteral("exact"));
    const QCommandLineOption methodOption(
        QStringLiteral("method"),
        QStringLiteral("The estimates tracked: board-setting (default: the station's linear solve with the board's "
                       "incidence model), exact, paper, ml (maximum likelihood over the sphere) or board (the "
                       "board's own)."),
        QStringLiteral("board-setting|exact|paper|ml|board"), QStringLiteral("board-setting"));
    const QCommandLineOption correctionOption(
        QStringLiteral("correction"),
        QStringLiteral("Correct every station estimate with this direction-dependent correction table (reloki "
                       "correction learn; learned for the receiver, board 3, with `reloki sweep --rig-board 3`)."),
        QStringLiteral("TABLE.json"));
    const QCommandLineOption jsonOption(QStringLiteral("json"),
                                        QStringLiteral("Also print the result as one JSON object on the last line."));
    parser.addOptions({simulateOption, seedOption, durationOption, rangeSigmaOption, bearingSigmaOption,
                       processNoiseOption, lowpassOption, calibrationOption, methodOption, correctionOption,
                       jsonOption});
    if (const std::optional<int> code = parseOptionsOnly(parser, arguments, kCommand))
        return *code;

    if (!parser.isSet(simulateOption))
        return usageError(kCommand,
                          QStringLiteral("--simulate is required (the measurement needs the simulator's truth)"));
    settings.json = parser.isSet(jsonOption);
    const QString calibration = parser.value(calibrationOption).trimmed();
    if (calibration != QLatin1String("exact") && calibration != QLatin1String("none"))
        return usageError(kCommand, QStringLiteral("--calibration must be exact or none, got '%1'").arg(calibration));
    settings.calibrated = calibration == QLatin1String("exact");
    const QString method = parser.value(methodOption).trimmed();
    const std::optional<StationMethod> stationMethod = stationMethodFromName(method.toStdString());
    if (!stationMethod)
        return usageError(
            kCommand,
            QStringLiteral("--method must be board-setting, exact, paper, ml or board, got '%1'").arg(method));
    settings.method = *stationMethod;
    if (parser.isSet(correctionOption)) {
        if (settings.method == StationMethod::Board)
            return usageError(kCommand, QStringLiteral("--correction applies to the station's estimates, not to "
                                                       "--method board"));
        settings.correctionPath = parser.value(correctionOption);
        Result<std::shared_ptr<const CorrectionTable>> table = loadCorrectionOption(settings.correctionPath);
        if (!table)
            return usageError(kCommand, QString::fromStdString(table.error()));
        settings.correction = std::move(table).value();
    }

    for (const auto &[option, target] :
         {std::pair{&durationOption, &settings.durationS}, std::pair{&rangeSigmaOption, &settings.rangeSigmaM},
          std::pair{&bearingSigmaOption, &settings.bearingSigmaRad},
          std::pair{&processNoiseOption, &settings.tracker.accelerationPsd},
          std::pair{&lowpassOption, &settings.lowpassAlpha}}) {
        const Result<double> value = readNumberOption(parser, *option, true);
        if (!value)
            return usageError(kCommand, value.error());
        *target = *value;
    }
    if (settings.durationS > kMaxDurationS)
        return usageError(kCommand, QStringLiteral("--duration must be at most %1 s, got '%2'")
                                        .arg(kMaxDurationS)
                                        .arg(parser.value(durationOption)));
    if (settings.bearingSigmaRad >= 90.0)
        return usageError(
            kCommand,
            QStringLiteral("--bearing-sigma-deg must be below 90, got '%1'").arg(parser.value(bearingSigmaOption)));
    settings.bearingSigmaRad = degToRad(settings.bearingSigmaRad);
    if (settings.lowpassAlpha > 1.0)
        return usageError(
            kCommand,
            QStringLiteral("--lowpass-alpha must be within (0, 1], got '%1'").arg(parser.value(lowpassOption)));
    if (const std::optional<std::string> problem = settings.tracker.problem())
        return usageError(kCommand, QString::fromStdString(*problem));

    Result<sim::ScenarioConfig> scenario = paperScenario(parser.value(seedOption));
    if (!scenario)
        return usageError(kCommand, QString::fromStdString(scenario.error()));
    settings.scenario = std::move(scenario).value();
    return std::nullopt;
}

QJsonObject figuresJson(const sim::TrackErrorFigures &f)
{
    return {
        {QStringLiteral("raw_rms_m"), f.rawRmsM},
        {QStringLiteral("filtered_rms_m"), f.filteredRmsM},
        {QStringLiteral("lowpass_rms_m"), f.lowpassRmsM},
        {QStringLiteral("ratio"), f.rawRmsM > 0.0 ? f.filteredRmsM / f.rawRmsM : 0.0},
        {QStringLiteral("lowpass_ratio"), f.rawRmsM > 0.0 ? f.lowpassRmsM / f.rawRmsM : 0.0},
        {QStringLiteral("lag_ms"), f.lagUs / 1000.0},
        {QStringLiteral("raw_lag_ms"), f.rawLagUs / 1000.0},
        {QStringLiteral("rpp_period_ms"), f.periodUs / 1000.0},
        {QStringLiteral("lag_periods"), f.periodUs > 0.0 ? f.lagUs / f.periodUs : 0.0},
    };
}

void printRow(const char *name, std::size_t points, const sim::TrackErrorFigures &f)
{
    std::printf("%-10s %7zu %10.1f %10.3f %14.3f %13.3f %6.2f %8.1f %11.2f %11.1f\n", name, points, f.periodUs / 1000.0,
                f.rawRmsM, f.filteredRmsM, f.lowpassRmsM, f.rawRmsM > 0.0 ? f.filteredRmsM / f.rawRmsM : 0.0,
                f.lagUs / 1000.0, f.periodUs > 0.0 ? f.lagUs / f.periodUs : 0.0, f.rawLagUs / 1000.0);
}

} // namespace

int runTrackCommand(const QStringList &arguments)
{
    TrackSettings settings;
    if (const std::optional<int> code = parseOptions(arguments, settings))
        return *code;

    sim::TrackingEvaluation evaluation(settings);
    if (const std::optional<double> stoppedAtS = evaluation.run(installStopSignalHandlers())) {
        printError(kCommand, QStringLiteral("stopped at %1 of %2 s simulated: nothing compared")
                                 .arg(*stoppedAtS, 0, 'f', 1)
                                 .arg(settings.durationS));
        return ExitDataError;
    }
    const sim::TrackingEvaluationResult result = evaluation.result();
    if (result.correctionProblem) {
        printError(kCommand, QStringLiteral("--correction %1 does not fit the receiver: %2")
                                 .arg(settings.correctionPath, QString::fromStdString(*result.correctionProblem)));
        return ExitDataError;
    }

    const std::string method(stationMethodName(settings.method));
    std::printf("track: paper scenario, seed %llu, %g s simulated; board %u tracks %zu neighbours "
                "(method %s%s, range sigma %.3g m, bearing sigma %.3g deg, process noise %.3g m^2/s^3, low-pass "
                "alpha %.3g)\n",
                static_cast<unsigned long long>(settings.scenario.seed), settings.durationS, result.receiver,
                result.neighboursHeard, method.c_str(), settings.correction ? " corrected" : "", settings.rangeSigmaM,
                radToDeg(settings.bearingSigmaRad), settings.tracker.accelerationPsd, settings.lowpassAlpha);
    std::printf("%-10s %7s %10s %10s %14s %13s %6s %8s %11s %11s\n", "neighbour", "points", "period_ms", "raw_rms_m",
                "filtered_rms_m", "lowpass_rms_m", "ratio", "lag_ms", "lag_periods", "raw_lag_ms");

    QJsonArray neighboursJson;
    for (const sim::NeighbourTrackFigures &n : result.neighbours) {
        printRow(QByteArray::number(n.id).constData(), n.points, n.figures);
        QJsonObject json = figuresJson(n.figures);
        json.insert(QStringLiteral("id"), n.id);
        json.insert(QStringLiteral("rpps"), static_cast<qint64>(n.rpps));
        json.insert(QStringLiteral("without_bearing"), static_cast<qint64>(n.withoutBearing));
        json.insert(QStringLiteral("points"), static_cast<qint64>(n.points));
        json.insert(QStringLiteral("gated"), static_cast<qint64>(n.counters.gated));
        json.insert(QStringLiteral("restarts"), static_cast<qint64>(n.counters.restarts));
        json.insert(QStringLiteral("gap_starts"), static_cast<qint64>(n.counters.gapStarts));
        json.insert(QStringLiteral("rejected"), static_cast<qint64>(n.counters.rejected));
        neighboursJson.append(json);
    }
    if (result.points == 0) {
        printError(kCommand, QStringLiteral("no RPP with a bearing in %1 s: nothing to compare (a longer --duration?)")
                                 .arg(settings.durationS));
        return ExitDataError;
    }
    printRow("all", result.points, result.overall);
    std::printf("target (filtered RMS <= 0.5 x raw, lag <= one RPP period): %s; %llu measurements gated, %llu track "
                "restarts\n",
                result.targetMet ? "met" : "not met", static_cast<unsigned long long>(result.gated),
                static_cast<unsigned long long>(result.restarts));

    if (settings.json) {
        QJsonObject json = figuresJson(result.overall);
        json.insert(QStringLiteral("seed"), static_cast<qint64>(settings.scenario.seed));
        json.insert(QStringLiteral("duration_s"), settings.durationS);
        json.insert(QStringLiteral("receiver"), result.receiver);
        json.insert(QStringLiteral("points"), static_cast<qint64>(result.points));
        json.insert(QStringLiteral("gated"), static_cast<qint64>(result.gated));
        json.insert(QStringLiteral("restarts"), static_cast<qint64>(result.restarts));
        json.insert(QStringLiteral("target_met"), result.targetMet);
        json.insert(QStringLiteral("range_sigma_m"), settings.rangeSigmaM);
        json.insert(QStringLiteral("bearing_sigma_deg"), radToDeg(settings.bearingSigmaRad));
        json.insert(QStringLiteral("process_noise"), settings.tracker.accelerationPsd);
        json.insert(QStringLiteral("lowpass_alpha"), settings.lowpassAlpha);
        json.insert(QStringLiteral("method"), QString::fromStdString(method));
        json.insert(QStringLiteral("corrected"), settings.correction != nullptr);
        json.insert(QStringLiteral("neighbours"), neighboursJson);
        std::printf("%s\n", QJsonDocument(json).toJson(QJsonDocument::Compact).constData());
    }
    std::fflush(stdout);
    return ExitOk;
}

} // namespace reloki::cli
