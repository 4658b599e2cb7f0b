#include "TrackingEvaluation.h"

#include "Angles.h"
#include "BearingLowpass.h"
#include "Frame.h"
#include "ParameterSchema.h"
#include "SimulatedBoard.h"
#include "SimulatedSession.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace reloki::sim {

namespace {

/// The simulated clock advances this much per step (frames come out of
/// the board in chunks, as from a port).
constexpr std::uint64_t kStepUs = 20'000;

struct NeighbourRun {
    BearingLowpass lowpass;
    std::int64_t lastBearingUs = 0;
    std::vector<TrackPoint> points;
    std::uint64_t rpps = 0;
    std::uint64_t withoutBearing = 0;
    std::int64_t firstRppUs = 0;
    std::int64_t lastRppUs = 0;
};

} // namespace

std::vector<proto::Message> calibrationWrites(const SimulatedBoard &board)
{
    const std::array<double, kPairCount> offsets = board.physics().pairOffsetsRad(board.config().receiver.carrier);
    std::vector<proto::Message> writes;
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        writes.emplace_back(proto::ParamSet{biasParameterName(pair), radToDeg(-offsets[pair])});
    return writes;
}

/// The receiver, the station's pipeline on its port, and what was tracked.
struct TrackingEvaluation::Receiver {
    explicit Receiver(const TrackingEvaluationSettings &s)
        : settings(s), id(s.scenario.listenerBoard()), board(s.scenario, id)
    {
        pipeline.setStationMethod(settings.method);
        pipeline.setTracking(settings.tracker, settings.rangeSigmaM, settings.bearingSigmaRad);
        auto owned = std::make_unique<SimulatedSessionLink>(QStringLiteral("simulated board %1").arg(id));
        link = owned.get();
        slot = pipeline.addBoard(std::move(owned));
        pipeline.setCorrection(slot, settings.correction);
        // After the pipeline's own handler: the estimator has the board's array.
        QObject::connect(&pipeline.session(slot), &BoardSession::frameReceived, &pipeline,
                         [this](const BoardFrame &frame) { onFrame(frame); });
        QObject::connect(&pipeline, &Pipeline::sampleAdded, &pipeline,
                         [this](const NeighbourSample &sample) { onSample(sample); });
    }

    void onFrame(const BoardFrame &frame)
    {
        if (!std::holds_alternative<proto::BoardInfo>(frame.frame.message))
            return;
        if (settings.calibrated) {
            for (const proto::Message &write : calibrationWrites(board))
                send(write);
        }
        send(proto::ParamListRequest{});
    }

    /// What the station's port would write, straight to the board.
    void send(const proto::Message &message) { board.receiveHostBytes(proto::encodeFrame(message, hostSeq++, 0)); }

    void onSample(const NeighbourSample &sample)
    {
        NeighbourRun &n = neighbours[sample.neighbourId];
        const auto timeUs = static_cast<std::int64_t>(sample.deviceTimeUs);
        if (n.rpps++ == 0)
            n.firstRppUs = timeUs;
        n.lastRppUs = timeUs;
        if (!sample.hasBearing()) {
            ++n.withoutBearing;
            return;
        }
        if (sample.trackOutcome == TrackOutcome::Rejected || !sample.track)
            return; // counted by the tracker
        const Eigen::Vector3d &u = sample.station.direction;
        // The board forgets its filtered bearing of a neighbour lost for 3 s.
        if (n.lowpass.hasDirection() &&
            timeUs - n.lastBearingUs >= static_cast<std::int64_t>(SimulatedBoard::kNeighbourLostUs))
            n.lowpass.reset();
        n.lastBearingUs = timeUs;
        const Eigen::Vector3d &lowpassDirection = n.lowpass.update(u, settings.lowpassAlpha);
        n.points.push_back(
            TrackPoint{timeUs, sample.position, sample.track->position, sample.rangeM * lowpassDirection});
    }

    /// The neighbour's true position from the receiver.
    TruthAt truthOf(std::uint16_t neighbour) const
    {
        return [this, neighbour](std::int64_t timeUs) {
            const RelativeGeometry g =
                board.world().relativeAt(id, neighbour, static_cast<std::uint64_t>(std::max<std::int64_t>(timeUs, 0)));
            return Eigen::Vector3d(g.rangeM * g.direction);
        };
    }

    NeighbourTrackFigures figuresOf(std::uint16_t neighbour, const NeighbourRun &n) const
    {
        const TruthAt truth = truthOf(neighbour);
        NeighbourTrackFigures result{neighbour,       n.rpps, n.withoutBearing,
                                     n.points.size(), {},     pipeline.tracks(slot).counters(neighbour)};
        TrackErrorFigures &f = result.figures;
        f.rawRmsM = rmsAgainstTruth(n.points, &TrackPoint::raw, truth);
        f.filteredRmsM = rmsAgainstTruth(n.points, &TrackPoint::filtered, truth);
        f.lowpassRmsM = rmsAgainstTruth(n.points, &TrackPoint::lowpass, truth);
        f.lagUs = trackLagUs(n.points, &TrackPoint::filtered, truth);
        f.rawLagUs = trackLagUs(n.points, &TrackPoint::raw, truth);
        f.periodUs =
            n.rpps > 1 ? static_cast<double>(n.lastRppUs - n.firstRppUs) / static_cast<double>(n.rpps - 1) : 0.0;
        return result;
    }

    const TrackingEvaluationSettings settings;
    std::uint16_t id;
    SimulatedBoard board;
    StationState state;
    Pipeline pipeline{state};
    SimulatedSessionLink *link = nullptr;
    int slot = 0;
    std::uint16_t hostSeq = 0;
    std::map<std::uint16_t, NeighbourRun> neighbours;
};

TrackingEvaluation::TrackingEvaluation(const TrackingEvaluationSettings &settings)
    : m_receiver(std::make_unique<Receiver>(settings))
{}

TrackingEvaluation::~TrackingEvaluation() = default;

std::optional<double> TrackingEvaluation::run(const std::atomic<bool> &stopRequested)
{
    Receiver &r = *m_receiver;
    const auto endUs = static_cast<std::uint64_t>(std::llround(r.settings.durationS * 1e6));
    std::vector<std::uint8_t> bytes;
    for (std::uint64_t t = kStepUs; t <= endUs + kStepUs - 1; t += kStepUs) {
        if (stopRequested.load())
            return static_cast<double>(t - kStepUs) / 1e6;
        const std::uint64_t at = std::min(t, endUs);
        bytes.clear();
        r.board.advanceTo(at, bytes);
        if (!bytes.empty())
            r.link->deliver(SimulatedRead{
                r.slot, static_cast<qint64>(at),
                QByteArray(reinterpret_cast<const char *>(bytes.data()), static_cast<qsizetype>(bytes.size()))});
    }
    return std::nullopt;
}

TrackingEvaluationResult TrackingEvaluation::result() const
{
    const Receiver &r = *m_receiver;
    TrackingEvaluationResult result;
    result.receiver = r.id;
    result.neighboursHeard = r.neighbours.size();
    if (r.settings.correction)
        result.correctionProblem = r.pipeline.estimator(r.slot).correctionProblem();
    if (result.correctionProblem)
        return result;
    double rawSum = 0.0;
    double filteredSum = 0.0;
    double lowpassSum = 0.0;
    double worstLagPeriods = -1.0;
    for (const auto &[id, n] : r.neighbours) {
        if (n.points.empty())
            continue;
        const NeighbourTrackFigures &neighbour = result.neighbours.emplace_back(r.figuresOf(id, n));
        const TrackErrorFigures &f = neighbour.figures;
        const double squares = static_cast<double>(n.points.size());
        rawSum += f.rawRmsM * f.rawRmsM * squares;
        filteredSum += f.filteredRmsM * f.filteredRmsM * squares;
        lowpassSum += f.lowpassRmsM * f.lowpassRmsM * squares;
        result.points += n.points.size();
        // The overall lag is the worst neighbour's, against its own period.
        if (const double lagPeriods = f.periodUs > 0.0 ? f.lagUs / f.periodUs : 0.0; lagPeriods > worstLagPeriods) {
            worstLagPeriods = lagPeriods;
            result.overall.lagUs = f.lagUs;
            result.overall.rawLagUs = f.rawLagUs;
            result.overall.periodUs = f.periodUs;
        }
        result.gated += neighbour.counters.gated;
        result.restarts += neighbour.counters.restarts;
    }
    if (result.points == 0)
        return result;
    const double points = static_cast<double>(result.points);
    result.overall.rawRmsM = std::sqrt(rawSum / points);
    result.overall.filteredRmsM = std::sqrt(filteredSum / points);
    result.overall.lowpassRmsM = std::sqrt(lowpassSum / points);
    result.targetMet = result.overall.filteredRmsM / result.overall.rawRmsM <= 0.5 && worstLagPeriods <= 1.0;
    return result;
}

} // namespace reloki::sim
