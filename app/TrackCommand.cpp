#include "TrackCommand.h"

#include "Angles.h"
#include "BearingLowpass.h"
#include "BoardEstimator.h"
#include "CliCommon.h"
#include "Frame.h"
#include "FrameDecoder.h"
#include "NeighbourTracks.h"
#include "ParameterSchema.h"
#include "SimOptions.h"
#include "SimulatedBoard.h"

#include <QCommandLineParser>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <vector>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("track");

/// The simulated clock advances this much per step (frames come out of
/// the board in chunks, as from a port).
constexpr std::uint64_t kStepUs = 20'000;
constexpr double kMaxDurationS = 86'400.0;
/// The board's low-pass weight the comparison uses by default.
constexpr double kDefaultLowpassAlpha = 0.3;
/// The lag is searched over 0..1 s on a 1 ms grid, then refined to 1 us.
constexpr std::int64_t kMaxLagUs = 1'000'000;
constexpr std::int64_t kLagGridUs = 1'000;

struct TrackSettings {
    sim::ScenarioConfig scenario;
    double durationS = 60.0;
    double rangeSigmaM = kDefaultRangeSigmaM;
    double bearingSigmaRad = kDefaultBearingSigmaRad;
    double lowpassAlpha = kDefaultLowpassAlpha;
    TrackerConfig tracker;
    StationMethod method = StationMethod::BoardSetting;
    std::shared_ptr<const CorrectionTable> correction; ///< --correction; nullptr: none
    QString correctionPath;
    bool calibrated = true;
    bool json = false;
};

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
    const QCommandLineOption seedOption(QStringLiteral("seed"),
                                        QStringLiteral("Seed of the whole simulation (default 1)."),
                                        QStringLiteral("N"), QStringLiteral("1"));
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
        if (const std::optional<std::string> problem = readNumberOption(parser, *option, true, *target))
            return usageError(kCommand, QString::fromStdString(*problem));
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

    // The simulator's own option parser reads the scenario, so --seed means
    // (and is checked) exactly as for `reloki sim`.
    QCommandLineParser simParser;
    const SimOptions simOptions;
    simOptions.addTo(simParser);
    if (!simParser.parse({QStringLiteral("reloki"), QStringLiteral("--scenario=paper-3agents"),
                          QStringLiteral("--seed=") + parser.value(seedOption)}))
        return usageError(kCommand, simParser.errorText());
    Result<sim::ScenarioConfig> scenario = simOptions.scenario(simParser);
    if (!scenario)
        return usageError(kCommand, QString::fromStdString(scenario.error()));
    settings.scenario = std::move(scenario).value();
    return std::nullopt;
}

/// One RPP with a bearing: the three positions compared, at the time the
/// receiver reported it.
struct TrackPoint {
    std::int64_t timeUs = 0;
    Eigen::Vector3d raw;
    Eigen::Vector3d filtered;
    Eigen::Vector3d lowpass;
};

struct NeighbourRun {
    BearingLowpass lowpass;
    std::int64_t lastBearingUs = 0;
    std::vector<TrackPoint> points;
    std::uint64_t rpps = 0;
    std::uint64_t withoutBearing = 0;
    std::int64_t firstRppUs = 0;
    std::int64_t lastRppUs = 0;
};

struct ErrorFigures {
    double rawRmsM = 0.0;
    double filteredRmsM = 0.0;
    double lowpassRmsM = 0.0;
    double lagUs = 0.0;
    double rawLagUs = 0.0;
    double periodUs = 0.0;
};

/// Steps the paper scenario's static receiver through the simulation and
/// tracks every neighbour it hears.
class TrackRun {
public:
    explicit TrackRun(const TrackSettings &settings)
        : m_settings(settings), m_receiverId(settings.scenario.listenerBoard()),
          m_receiver(settings.scenario, m_receiverId),
          m_tracks(settings.tracker, settings.rangeSigmaM, settings.bearingSigmaRad)
    {
        m_estimator.setMethod(settings.method);
        m_estimator.setCorrection(settings.correction);
    }

    /// Why the correction table was not applied to the receiver (another
    /// array or channel); nullopt when it was or there is none.
    const std::optional<std::string> &correctionProblem() const { return m_estimator.correctionProblem(); }

    /// The whole --duration, or up to a stop request: then the simulated
    /// time reached (the comparison after a long run takes longer than a
    /// stopped command may, so a stopped run compares nothing).
    std::optional<double> run(const std::atomic<bool> &stopRequested)
    {
        const auto endUs = static_cast<std::uint64_t>(std::llround(m_settings.durationS * 1e6));
        std::vector<std::uint8_t> bytes;
        for (std::uint64_t t = kStepUs; t <= endUs + kStepUs - 1; t += kStepUs) {
            if (stopRequested.load())
                return static_cast<double>(t - kStepUs) / 1e6;
            const std::uint64_t at = std::min(t, endUs);
            bytes.clear();
            m_receiver.advanceTo(at, bytes);
            m_decoder.feed(bytes, [this, at](proto::DecodedFrame &&frame) { onFrame(frame, at); });
        }
        return std::nullopt;
    }

    const std::map<std::uint16_t, NeighbourRun> &neighbours() const { return m_neighbours; }
    const NeighbourTracks &tracks() const { return m_tracks; }
    std::uint16_t receiverId() const { return m_receiverId; }

    /// The neighbour's true position from the receiver at `timeUs`.
    Eigen::Vector3d truth(std::uint16_t neighbour, std::int64_t timeUs) const
    {
        const sim::RelativeGeometry g = m_receiver.world().relativeAt(
            m_receiverId, neighbour, static_cast<std::uint64_t>(std::max<std::int64_t>(timeUs, 0)));
        return g.rangeM * g.direction;
    }

    /// RMS distance (m) between `which` of the points and the truth `lagUs` earlier.
    double rmsAgainstTruth(std::uint16_t neighbour, const std::vector<TrackPoint> &points,
                           Eigen::Vector3d TrackPoint::*which, std::int64_t lagUs = 0) const
    {
        double sum = 0.0;
        for (const TrackPoint &p : points)
            sum += (p.*which - truth(neighbour, p.timeUs - lagUs)).squaredNorm();
        return points.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(points.size()));
    }

    /// The shift tau >= 0 that minimises the RMS between `which` and
    /// truth(t - tau): a 1 ms grid over 0..1 s, then a golden-section
    /// search around the best grid point down to 1 us.
    double lagUs(std::uint16_t neighbour, const std::vector<TrackPoint> &points,
                 Eigen::Vector3d TrackPoint::*which) const
    {
        std::int64_t best = 0;
        double bestRms = std::numeric_limits<double>::infinity();
        for (std::int64_t lag = 0; lag <= kMaxLagUs; lag += kLagGridUs) {
            if (const double r = rmsAgainstTruth(neighbour, points, which, lag); r < bestRms) {
                bestRms = r;
                best = lag;
            }
        }
        double lo = static_cast<double>(std::max<std::int64_t>(0, best - kLagGridUs));
        double hi = static_cast<double>(std::min(kMaxLagUs, best + kLagGridUs));
        const double invPhi = (std::sqrt(5.0) - 1.0) / 2.0;
        auto f = [&](double lag) { return rmsAgainstTruth(neighbour, points, which, std::llround(lag)); };
        double a = hi - invPhi * (hi - lo);
        double b = lo + invPhi * (hi - lo);
        double fa = f(a);
        double fb = f(b);
        while (hi - lo > 1.0) {
            if (fa < fb) {
                hi = b;
                b = a;
                fb = fa;
                a = hi - invPhi * (hi - lo);
                fa = f(a);
            } else {
                lo = a;
                a = b;
                fa = fb;
                b = lo + invPhi * (hi - lo);
                fb = f(b);
            }
        }
        const double refined = std::round((lo + hi) / 2.0);
        return f(refined) <= bestRms ? refined : static_cast<double>(best);
    }

private:
    void onFrame(const proto::DecodedFrame &frame, std::uint64_t hostUs)
    {
        if (const auto *info = std::get_if<proto::BoardInfo>(&frame.message)) {
            // As the pipeline does: the board's array, then its parameters.
            m_estimator.setBoardInfo(*info);
            if (m_settings.calibrated) {
                // What `reloki calibrate --write` leaves on a board: the
                // per-pair biases that cancel its cable offsets.
                const std::array<double, kPairCount> offsets =
                    m_receiver.physics().pairOffsetsRad(m_receiver.config().receiver.carrier);
                for (std::size_t pair = 0; pair < kPairCount; ++pair)
                    send(proto::ParamSet{biasParameterName(pair), radToDeg(-offsets[pair])});
            }
            send(proto::ParamListRequest{});
        } else if (const auto *value = std::get_if<proto::ParamValue>(&frame.message)) {
            m_estimator.setParameter(value->name, value->value);
        } else if (const auto *rpp = std::get_if<proto::RppReport>(&frame.message)) {
            onRpp(m_estimator.estimate(*rpp, static_cast<qint64>(hostUs), frame.deviceTimeUs));
        }
    }

    void onRpp(NeighbourSample sample)
    {
        NeighbourRun &n = m_neighbours[sample.neighbourId];
        const auto timeUs = static_cast<std::int64_t>(sample.deviceTimeUs);
        if (n.rpps++ == 0)
            n.firstRppUs = timeUs;
        n.lastRppUs = timeUs;
        if (!sample.hasBearing()) {
            ++n.withoutBearing;
            return;
        }
        // The station's own tracks, as the pipeline keeps them.
        m_tracks.apply(sample);
        if (sample.trackOutcome == TrackOutcome::Rejected || !sample.track)
            return; // counted by the tracker
        const Eigen::Vector3d &u = sample.station.direction;
        // The board forgets its filtered bearing of a neighbour lost for 3 s.
        if (n.lowpass.hasDirection() &&
            timeUs - n.lastBearingUs >= static_cast<std::int64_t>(sim::SimulatedBoard::kNeighbourLostUs))
            n.lowpass.reset();
        n.lastBearingUs = timeUs;
        const Eigen::Vector3d &lowpassDirection = n.lowpass.update(u, m_settings.lowpassAlpha);
        n.points.push_back(
            TrackPoint{timeUs, sample.position, sample.track->position, sample.rangeM * lowpassDirection});
    }

    void send(const proto::Message &message)
    {
        m_receiver.receiveHostBytes(proto::encodeFrame(message, m_hostSeq++, 0));
    }

    const TrackSettings &m_settings;
    std::uint16_t m_receiverId;
    sim::SimulatedBoard m_receiver;
    proto::FrameDecoder m_decoder;
    BoardEstimator m_estimator;
    std::uint16_t m_hostSeq = 0;
    std::map<std::uint16_t, NeighbourRun> m_neighbours;
    NeighbourTracks m_tracks;
};

QJsonObject figuresJson(const ErrorFigures &f)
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

void printRow(const char *name, std::size_t points, const ErrorFigures &f)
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

    TrackRun run(settings);
    if (const std::optional<double> stoppedAtS = run.run(installStopSignalHandlers())) {
        printError(kCommand, QStringLiteral("stopped at %1 of %2 s simulated: nothing compared")
                                 .arg(*stoppedAtS, 0, 'f', 1)
                                 .arg(settings.durationS));
        return ExitDataError;
    }
    if (settings.correction && run.correctionProblem()) {
        printError(kCommand, QStringLiteral("--correction %1 does not fit the receiver: %2")
                                 .arg(settings.correctionPath, QString::fromStdString(*run.correctionProblem())));
        return ExitDataError;
    }

    const std::string method(stationMethodName(settings.method));
    std::printf("track: paper scenario, seed %llu, %g s simulated; board %u tracks %zu neighbours "
                "(method %s%s, range sigma %.3g m, bearing sigma %.3g deg, process noise %.3g m^2/s^3, low-pass "
                "alpha %.3g)\n",
                static_cast<unsigned long long>(settings.scenario.seed), settings.durationS, run.receiverId(),
                run.neighbours().size(), method.c_str(), settings.correction ? " corrected" : "", settings.rangeSigmaM,
                radToDeg(settings.bearingSigmaRad), settings.tracker.accelerationPsd, settings.lowpassAlpha);
    std::printf("%-10s %7s %10s %10s %14s %13s %6s %8s %11s %11s\n", "neighbour", "points", "period_ms", "raw_rms_m",
                "filtered_rms_m", "lowpass_rms_m", "ratio", "lag_ms", "lag_periods", "raw_lag_ms");

    QJsonArray neighboursJson;
    double rawSum = 0.0;
    double filteredSum = 0.0;
    double lowpassSum = 0.0;
    std::size_t pointCount = 0;
    ErrorFigures overall;
    double worstLagPeriods = -1.0;
    std::uint64_t gated = 0;
    std::uint64_t restarts = 0;
    for (const auto &[id, n] : run.neighbours()) {
        if (n.points.empty())
            continue;
        ErrorFigures f;
        f.rawRmsM = run.rmsAgainstTruth(id, n.points, &TrackPoint::raw);
        f.filteredRmsM = run.rmsAgainstTruth(id, n.points, &TrackPoint::filtered);
        f.lowpassRmsM = run.rmsAgainstTruth(id, n.points, &TrackPoint::lowpass);
        f.lagUs = run.lagUs(id, n.points, &TrackPoint::filtered);
        f.rawLagUs = run.lagUs(id, n.points, &TrackPoint::raw);
        f.periodUs =
            n.rpps > 1 ? static_cast<double>(n.lastRppUs - n.firstRppUs) / static_cast<double>(n.rpps - 1) : 0.0;
        const double squares = static_cast<double>(n.points.size());
        rawSum += f.rawRmsM * f.rawRmsM * squares;
        filteredSum += f.filteredRmsM * f.filteredRmsM * squares;
        lowpassSum += f.lowpassRmsM * f.lowpassRmsM * squares;
        pointCount += n.points.size();
        // The overall lag is the worst neighbour's, against its own period.
        if (const double lagPeriods = f.periodUs > 0.0 ? f.lagUs / f.periodUs : 0.0; lagPeriods > worstLagPeriods) {
            worstLagPeriods = lagPeriods;
            overall.lagUs = f.lagUs;
            overall.rawLagUs = f.rawLagUs;
            overall.periodUs = f.periodUs;
        }
        const TrackCounters c = run.tracks().counters(id);
        gated += c.gated;
        restarts += c.restarts;
        printRow(QByteArray::number(id).constData(), n.points.size(), f);
        QJsonObject json = figuresJson(f);
        json.insert(QStringLiteral("id"), id);
        json.insert(QStringLiteral("rpps"), static_cast<qint64>(n.rpps));
        json.insert(QStringLiteral("without_bearing"), static_cast<qint64>(n.withoutBearing));
        json.insert(QStringLiteral("points"), static_cast<qint64>(n.points.size()));
        json.insert(QStringLiteral("gated"), static_cast<qint64>(c.gated));
        json.insert(QStringLiteral("restarts"), static_cast<qint64>(c.restarts));
        json.insert(QStringLiteral("gap_starts"), static_cast<qint64>(c.gapStarts));
        json.insert(QStringLiteral("rejected"), static_cast<qint64>(c.rejected));
        neighboursJson.append(json);
    }
    if (pointCount == 0) {
        printError(kCommand, QStringLiteral("no RPP with a bearing in %1 s: nothing to compare (a longer --duration?)")
                                 .arg(settings.durationS));
        return ExitDataError;
    }
    const double points = static_cast<double>(pointCount);
    overall.rawRmsM = std::sqrt(rawSum / points);
    overall.filteredRmsM = std::sqrt(filteredSum / points);
    overall.lowpassRmsM = std::sqrt(lowpassSum / points);
    printRow("all", pointCount, overall);
    const double ratio = overall.filteredRmsM / overall.rawRmsM;
    const bool targetMet = ratio <= 0.5 && worstLagPeriods <= 1.0;
    std::printf("target (filtered RMS <= 0.5 x raw, lag <= one RPP period): %s; %llu measurements gated, %llu track "
                "restarts\n",
                targetMet ? "met" : "not met", static_cast<unsigned long long>(gated),
                static_cast<unsigned long long>(restarts));

    if (settings.json) {
        QJsonObject json = figuresJson(overall);
        json.insert(QStringLiteral("seed"), static_cast<qint64>(settings.scenario.seed));
        json.insert(QStringLiteral("duration_s"), settings.durationS);
        json.insert(QStringLiteral("receiver"), run.receiverId());
        json.insert(QStringLiteral("points"), static_cast<qint64>(pointCount));
        json.insert(QStringLiteral("gated"), static_cast<qint64>(gated));
        json.insert(QStringLiteral("restarts"), static_cast<qint64>(restarts));
        json.insert(QStringLiteral("target_met"), targetMet);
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
