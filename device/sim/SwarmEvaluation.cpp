#include "SwarmEvaluation.h"

#include "Frame.h"
#include "SimulatedBoard.h"
#include "SimulatedSession.h"
#include "TrackingEvaluation.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace reloki::sim {

namespace {

/// The simulated clock advances this much per step (frames come out of
/// the boards in chunks, as from their ports).
constexpr std::uint64_t kStepUs = 20'000;

std::uint64_t microseconds(double seconds)
{
    return static_cast<std::uint64_t>(std::llround(std::max(seconds, 0.0) * 1e6));
}

/// `boardId`'s pose in `referenceId`'s board frame at `timeUs`, as the simulator has it.
SwarmTruth truthInFrameOf(const SimWorld &world, std::uint16_t referenceId, std::uint16_t boardId, std::uint64_t timeUs)
{
    const RelativePose truth = world.poseInFrameOf(referenceId, boardId, timeUs);
    return {truth.position, truth.orientation};
}

double quantile(std::vector<double> values, double fraction)
{
    if (values.empty())
        return 0.0;
    const auto at = static_cast<std::size_t>(std::lround(fraction * static_cast<double>(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(at), values.end());
    return values[at];
}

struct ReferenceEstimate {
    double hostTimeS = 0.0;
    Eigen::Vector3d positionM = Eigen::Vector3d::Zero();
};

} // namespace

/// The boards, the station's pipeline on their ports, the swarm and the comparison.
struct SwarmEvaluation::Run {
    explicit Run(const SwarmEvaluationSettings &s)
        : settings(s), ids(s.scenario.stationBoards()),
          reference(s.referenceBoardId.value_or(s.scenario.listenerBoard()))
    {
        pipeline.setSwarm(SwarmFeedSettings{.estimator = {.referenceBoardId = reference, .upright = s.upright}});
        for (std::uint16_t id : ids) {
            boards.push_back(std::make_unique<SimulatedBoard>(settings.scenario, id));
            auto owned = std::make_unique<SimulatedSessionLink>(QStringLiteral("simulated board %1").arg(id));
            links.push_back(owned.get());
            const int slot = pipeline.addBoard(std::move(owned));
            // After the pipeline's own handler: the estimator has the board's array.
            QObject::connect(&pipeline.session(slot), &BoardSession::frameReceived, &pipeline,
                             [this, slot](const BoardFrame &frame) { onFrame(slot, frame); });
        }
        // The pipeline's swarm frame solves each update before it hands on
        // the sample that completed it.
        QObject::connect(&pipeline, &Pipeline::swarmUpdated, &pipeline,
                         [this](const std::vector<SwarmPose> &poses) { compare(poses); });
        QObject::connect(&pipeline, &Pipeline::sampleAdded, &pipeline,
                         [this](const NeighbourSample &sample) { onSample(sample); });
    }

    void onFrame(int slot, const BoardFrame &frame)
    {
        if (!std::holds_alternative<proto::BoardInfo>(frame.frame.message))
            return;
        SimulatedBoard &board = *boards[static_cast<std::size_t>(slot)];
        std::vector<proto::Message> writes;
        if (settings.calibrated)
            writes = calibrationWrites(board);
        writes.emplace_back(proto::ParamListRequest{});
        for (const proto::Message &message : writes)
            board.receiveHostBytes(proto::encodeFrame(message, hostSeq++, 0));
    }

    void onSample(const NeighbourSample &sample)
    {
        if (sample.boardId == reference && sample.hasBearing())
            referenceEstimates[sample.neighbourId] = {static_cast<double>(sample.hostTimeUs) / 1e6, sample.position};
    }

    void compare(const std::vector<SwarmPose> &poses)
    {
        ++updates;
        std::vector<SwarmRow> rows;
        const SimWorld &world = boards.front()->world();
        for (const SwarmPose &pose : poses) {
            const SwarmRow &row = rows.emplace_back(
                SwarmRow{pose, truthInFrameOf(world, reference, pose.boardId, microseconds(pose.hostTimeS))});
            // An underdetermined board's position is fixed all the same; its orientation is not.
            if (pose.boardId == reference || pose.status == SwarmStatus::Unplaced)
                continue;
            if (pose.status == SwarmStatus::Ok)
                orientationErrorsDeg.push_back(orientationErrorDeg(pose.orientation, row.truth.orientation));
            const auto single = referenceEstimates.find(pose.boardId);
            if (single == referenceEstimates.end() ||
                single->second.hostTimeS < pose.hostTimeS - pipeline.swarm()->settings().estimator.windowS)
                continue;
            const SwarmTruth then =
                truthInFrameOf(world, reference, pose.boardId, microseconds(single->second.hostTimeS));
            swarmSquares += (pose.positionM - row.truth.positionM).squaredNorm();
            singleSquares += (single->second.positionM - then.positionM).squaredNorm();
            ++compared;
        }
        if (onRows)
            onRows(rows);
    }

    const SwarmEvaluationSettings settings;
    const std::vector<std::uint16_t> ids;
    const std::uint16_t reference;
    std::vector<std::unique_ptr<SimulatedBoard>> boards;
    StationState state;
    Pipeline pipeline{state};
    std::vector<SimulatedSessionLink *> links;
    std::uint16_t hostSeq = 0;
    std::map<std::uint16_t, ReferenceEstimate> referenceEstimates;
    std::function<void(const std::vector<SwarmRow> &)> onRows;
    std::size_t updates = 0;
    std::size_t compared = 0;
    double swarmSquares = 0.0;
    double singleSquares = 0.0;
    std::vector<double> orientationErrorsDeg;
};

SwarmEvaluation::SwarmEvaluation(const SwarmEvaluationSettings &settings) : m_run(std::make_unique<Run>(settings)) {}

SwarmEvaluation::~SwarmEvaluation() = default;

const std::vector<std::uint16_t> &SwarmEvaluation::boards() const { return m_run->ids; }

std::uint16_t SwarmEvaluation::referenceBoardId() const { return m_run->reference; }

std::optional<double> SwarmEvaluation::run(const std::atomic<bool> &stopRequested,
                                           const std::function<void(const std::vector<SwarmRow> &)> &onRows)
{
    Run &r = *m_run;
    r.onRows = onRows;
    const std::uint64_t endUs = microseconds(r.settings.durationS);
    std::vector<std::uint8_t> bytes;
    for (std::uint64_t t = kStepUs; t <= endUs + kStepUs - 1; t += kStepUs) {
        if (stopRequested.load())
            return static_cast<double>(t - kStepUs) / 1e6;
        const std::uint64_t at = std::min(t, endUs);
        for (std::size_t i = 0; i < r.boards.size(); ++i) {
            bytes.clear();
            r.boards[i]->advanceTo(at, bytes);
            if (!bytes.empty())
                r.links[i]->deliver(SimulatedRead{
                    static_cast<int>(i), static_cast<qint64>(at),
                    QByteArray(reinterpret_cast<const char *>(bytes.data()), static_cast<qsizetype>(bytes.size()))});
        }
    }
    return std::nullopt;
}

SwarmFigures SwarmEvaluation::figures() const
{
    const Run &r = *m_run;
    SwarmFigures f;
    f.boards = r.ids.size();
    f.referenceBoardId = r.reference;
    f.updates = r.updates;
    f.comparedPoses = r.compared;
    if (r.compared > 0) {
        f.positionRmsM = std::sqrt(r.swarmSquares / static_cast<double>(r.compared));
        f.singleBoardPositionRmsM = std::sqrt(r.singleSquares / static_cast<double>(r.compared));
    }
    f.orientationErrorMedianDeg = quantile(r.orientationErrorsDeg, 0.5);
    f.orientationErrorP90Deg = quantile(r.orientationErrorsDeg, 0.9);
    return f;
}

} // namespace reloki::sim
