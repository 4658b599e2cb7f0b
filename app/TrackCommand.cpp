#include "Commands.h"

#include "Angles.h"
#include "BoardEstimator.h"
#include "CliCommon.h"
#include "CommandOptions.h"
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

/// --correction with --method board.
const QString kBoardCorrection =
    QStringLiteral("--correction applies to the station's estimates, not to --method board");

struct TrackSettings : sim::TrackingEvaluationSettings {
    QString correctionPath; ///< --correction
    bool json = false;
};

/// A positive number row of the table into what `field` names.
template <class Field>
CommandOptions<TrackSettings>::Reader positive(const QCommandLineOption &option, Field field)
{
    return readNumber<TrackSettings>(option, true, field);
}

CommandOptions<TrackSettings> trackOptions()
{
    const QCommandLineOption simulate =
        simulateOption(QStringLiteral("Track the in-process simulated boards (required)."));
    const QCommandLineOption seed = SimOptions::seedOption();
    const QCommandLineOption duration =
        makeOption("duration", QStringLiteral("Simulated seconds (default 60: three laps of the circle)."), "S",
                   QStringLiteral("60"));
    const QCommandLineOption rangeSigma =
        makeOption("range-sigma", QStringLiteral("Range noise the tracker assumes, metres (default 0.1)."), "M",
                   QString::number(kDefaultRangeSigmaM));
    const QCommandLineOption bearingSigma = makeOption(
        "bearing-sigma-deg",
        QStringLiteral("Bearing error the tracker assumes beyond the estimator's own covariance (all of it when the "
                       "estimator gives none), degrees (default %1).")
            .arg(radToDeg(kDefaultBearingSigmaRad)),
        "D", QString::number(radToDeg(kDefaultBearingSigmaRad)));
    const QCommandLineOption processNoise =
        makeOption("process-noise",
                   QStringLiteral("Spectral density of the white acceleration, m^2/s^3 per axis (default %1).")
                       .arg(TrackerConfig{}.accelerationPsd),
                   "Q", QString::number(TrackerConfig{}.accelerationPsd));
    const QCommandLineOption lowpass =
        makeOption("lowpass-alpha",
                   QStringLiteral("Weight of a new bearing in the board's low-pass filter compared with (default %1).")
                       .arg(kDefaultLowpassAlpha),
                   "A", QString::number(kDefaultLowpassAlpha));
    const QCommandLineOption calibration =
        makeOption("calibration",
                   QStringLiteral("exact (default): the receiver's per-pair biases cancel its cable offsets, as a "
                                  "calibration leaves them; none: the factory biases (zero)."),
                   "exact|none", QStringLiteral("exact"));
    const QCommandLineOption method =
        makeOption("method",
                   QStringLiteral("The estimates tracked: board-setting (default: the station's linear solve with the "
                                  "board's incidence model), exact, paper, ml (maximum likelihood over the sphere) or "
                                  "board (the board's own)."),
                   "board-setting|exact|paper|ml|board", QStringLiteral("board-setting"));
    const QCommandLineOption correction =
        makeOption("correction",
                   QStringLiteral("Correct every station estimate with this direction-dependent correction table "
                                  "(reloki correction learn; learned for the receiver, board 3, with `reloki sweep "
                                  "--rig-board 3`)."),
                   "TABLE.json");
    const QCommandLineOption json =
        jsonOption(QStringLiteral("Also print the result as one JSON object on the last line."));

    CommandOptions<TrackSettings> options(
        kCommand,
        QStringLiteral("Run the paper scenario (a static receiver, one agent circling, one on a curved path) in the "
                       "simulator as fast as the computer allows, estimate every RPP the receiver gets with the "
                       "station's estimator, track each neighbour with the constant-velocity Kalman filter and "
                       "compare with the simulator's truth: RMS position error of the raw estimates, of the filtered "
                       "track and of the board's low-pass filter, and the filtered track's lag. With --json, one JSON "
                       "object on the last line."));
    options.add(simulate, [simulate](const QCommandLineParser &parser, TrackSettings &) -> OptionCheck {
        if (!parser.isSet(simulate))
            return refuse(QStringLiteral("--simulate is required (the measurement needs the simulator's truth)"));
        return std::nullopt;
    });
    options.add(seed, [seed](const QCommandLineParser &parser, TrackSettings &settings) -> OptionCheck {
        // Read by the simulator's own options: --seed means (and is checked) exactly as for `reloki sim`.
        Result<sim::ScenarioConfig> scenario = SimOptions::scenarioOf(
            {QStringLiteral("--scenario=paper-3agents"), QStringLiteral("--seed=") + parser.value(seed)});
        if (!scenario)
            return refuse(scenario.error());
        settings.scenario = std::move(scenario).value();
        return std::nullopt;
    });
    options.add(duration, positive(duration, [](TrackSettings &s) -> double & { return s.durationS; }));
    options.check([duration](const QCommandLineParser &parser, const TrackSettings &settings) -> OptionCheck {
        if (settings.durationS > kMaxDurationS)
            return refuse(QStringLiteral("--duration must be at most %1 s, got '%2'")
                              .arg(kMaxDurationS)
                              .arg(parser.value(duration)));
        return std::nullopt;
    });
    options.add(rangeSigma, positive(rangeSigma, [](TrackSettings &s) -> double & { return s.rangeSigmaM; }));
    options.add(bearingSigma, [bearingSigma](const QCommandLineParser &parser, TrackSettings &settings) -> OptionCheck {
        const Result<double> degrees = readNumberOption(parser, bearingSigma, true);
        if (!degrees)
            return refuse(degrees.error());
        if (*degrees >= 90.0)
            return refuse(
                QStringLiteral("--bearing-sigma-deg must be below 90, got '%1'").arg(parser.value(bearingSigma)));
        settings.bearingSigmaRad = degToRad(*degrees);
        return std::nullopt;
    });
    options.add(processNoise,
                positive(processNoise, [](TrackSettings &s) -> double & { return s.tracker.accelerationPsd; }));
    options.add(lowpass, positive(lowpass, [](TrackSettings &s) -> double & { return s.lowpassAlpha; }));
    options.check([lowpass](const QCommandLineParser &parser, const TrackSettings &settings) -> OptionCheck {
        if (settings.lowpassAlpha > 1.0)
            return refuse(QStringLiteral("--lowpass-alpha must be within (0, 1], got '%1'").arg(parser.value(lowpass)));
        if (const std::optional<std::string> problem = settings.tracker.problem())
            return refuse(*problem);
        return std::nullopt;
    });
    options.add(calibration, [calibration](const QCommandLineParser &parser, TrackSettings &settings) -> OptionCheck {
        const QString name = parser.value(calibration).trimmed();
        if (name != QLatin1String("exact") && name != QLatin1String("none"))
            return refuse(QStringLiteral("--calibration must be exact or none, got '%1'").arg(name));
        settings.calibrated = name == QLatin1String("exact");
        return std::nullopt;
    });
    options.add(method, [method](const QCommandLineParser &parser, TrackSettings &settings) -> OptionCheck {
        const QString name = parser.value(method).trimmed();
        const std::optional<StationMethod> stationMethod = stationMethodFromName(name.toStdString());
        if (!stationMethod)
            return refuse(
                QStringLiteral("--method must be board-setting, exact, paper, ml or board, got '%1'").arg(name));
        settings.method = *stationMethod;
        return std::nullopt;
    });
    options.add(correction, [correction](const QCommandLineParser &parser, TrackSettings &settings) {
        return readCorrectionTable(parser, correction, settings.method == StationMethod::Board, kBoardCorrection,
                                   settings.correctionPath, settings.correction);
    });
    options.add(json, readFlag(json, &TrackSettings::json));
    return options;
}

QJsonObject figuresJson(const sim::TrackErrorFigures &f)
{
    return {
        {QStringLiteral("raw_rms_m"), f.rawRmsM},
        {QStringLiteral("filtered_rms_m"), f.filteredRmsM},
        {QStringLiteral("lowpass_rms_m"), f.lowpassRmsM},
        {QStringLiteral("ratio"), f.ratio()},
        {QStringLiteral("lowpass_ratio"), f.lowpassRatio()},
        {QStringLiteral("lag_ms"), f.lagUs / 1000.0},
        {QStringLiteral("raw_lag_ms"), f.rawLagUs / 1000.0},
        {QStringLiteral("rpp_period_ms"), f.periodUs / 1000.0},
        {QStringLiteral("lag_periods"), f.lagPeriods()},
    };
}

void printRow(const char *name, std::size_t points, const sim::TrackErrorFigures &f)
{
    std::printf("%-10s %7zu %10.1f %10.3f %14.3f %13.3f %6.2f %8.1f %11.2f %11.1f\n", name, points, f.periodUs / 1000.0,
                f.rawRmsM, f.filteredRmsM, f.lowpassRmsM, f.ratio(), f.lagUs / 1000.0, f.lagPeriods(),
                f.rawLagUs / 1000.0);
}

int runTracking(const TrackSettings &settings)
{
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

} // namespace

int runTrackCommand(const QStringList &arguments) { return trackOptions().run(arguments, runTracking); }

} // namespace reloki::cli
