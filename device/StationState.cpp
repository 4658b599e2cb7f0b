#include "StationState.h"

#include "Frame.h"

#include <QByteArray>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace reloki {

namespace {
/// The span of fixed host time a trail keeps one point of: fixed, so a kept
/// point stays kept from one snapshot to the next and the trail does not
/// shimmer.
qint64 trailSpanOf(qint64 hostTimeUs, qint64 spacingUs)
{
    const qint64 spacing = std::max<qint64>(1, spacingUs);
    return hostTimeUs / spacing - (hostTimeUs % spacing < 0);
}

/// The first of a history's samples (oldest first) at or after `hostUs`.
std::deque<NeighbourSample>::const_iterator firstFrom(const std::deque<NeighbourSample> &samples, qint64 hostUs)
{
    return std::lower_bound(samples.begin(), samples.end(), hostUs,
                            [](const NeighbourSample &s, qint64 t) { return s.hostTimeUs < t; });
}

/// Keeps a history (oldest first) within the limits: at most
/// maxSamplesPerNeighbour entries, none older than retentionUs before nowUs.
template <typename History>
void trimHistory(History &history, const StationState::Limits &limits, qint64 nowUs)
{
    while (!history.empty() &&
           (history.size() > limits.maxSamplesPerNeighbour || history.front().hostTimeUs < nowUs - limits.retentionUs))
        history.pop_front();
}
} // namespace

StationState::StationState() : StationState(Limits{}) {}

StationState::StationState(Limits limits) : m_limits(limits) {}

void StationState::updateBoard(const BoardView &board)
{
    const std::lock_guard lock(m_mutex);
    m_boards[board.slot] = board;
    ++m_version;
}

void StationState::addSample(const NeighbourSample &sample)
{
    const std::lock_guard lock(m_mutex);
    Track &track = m_tracks[{sample.slot, sample.neighbourId}];
    track.samples.push_back(sample);
    addTrailPoint(track, sample);
    ++track.total;
    trim(track, sample.hostTimeUs);
    ++m_version;
}

void StationState::addLog(const StationLogEntry &entry)
{
    const std::lock_guard lock(m_mutex);
    m_logs.push_back(entry);
    while (m_logs.size() > m_limits.maxLogs)
        m_logs.pop_front();
    ++m_version;
}

void StationState::countMessage(int slot, qint64 hostTimeUs, const proto::DecodedFrame &frame)
{
    constexpr qint64 kDescribeIntervalUs = 200'000;
    const std::lock_guard lock(m_mutex);
    MessageTypeStats &stats = m_messages[{slot, frame.type}];
    if (stats.count == 0) {
        stats.slot = slot;
        stats.type = frame.type;
        stats.firstHostUs = hostTimeUs;
    }
    ++stats.count;
    stats.lastSeq = frame.seq;
    // Describing costs far more than counting: at most every interval per
    // type, which is more often than anyone reads the inspector.
    // In doubles: a damaged recording's host times may lie at the ends of
    // their range; a time that went back (a seek) describes again.
    const double sinceDescribedUs = static_cast<double>(hostTimeUs) - static_cast<double>(stats.describedHostUs);
    if (stats.lastValue.isEmpty() || sinceDescribedUs < 0.0 || sinceDescribedUs >= kDescribeIntervalUs) {
        stats.describedHostUs = hostTimeUs;
        stats.lastValue = QString::fromStdString(proto::describeMessage(frame.message));
        const std::vector<std::uint8_t> bytes = proto::encodeFrame(frame.message, frame.seq, frame.deviceTimeUs);
        stats.lastHex = QString::fromLatin1(
            QByteArray(reinterpret_cast<const char *>(bytes.data()), static_cast<qsizetype>(bytes.size())).toHex(' '));
    }
    stats.lastHostUs = hostTimeUs;
    ++m_version;
}

void StationState::startNewSegment(int slot)
{
    const std::lock_guard lock(m_mutex);
    for (auto &[key, track] : m_tracks) {
        if (key.first == slot) {
            track.samples.clear();
            track.trail.clear();
        }
    }
    ++m_version;
}

void StationState::rewind(qint64 hostUs)
{
    const std::lock_guard lock(m_mutex);
    for (auto &[key, track] : m_tracks) {
        auto &samples = track.samples;
        samples.erase(firstFrom(samples, hostUs), samples.end());
        // Made again: the newest kept point of the last span may be gone.
        track.trail.clear();
        for (const NeighbourSample &sample : samples)
            addTrailPoint(track, sample);
    }
    if (m_swarm) {
        for (auto &[boardId, trail] : m_swarm->trails)
            std::erase_if(trail, [hostUs](const SwarmTrailPoint &point) { return point.hostTimeUs >= hostUs; });
        if (static_cast<double>(hostUs) / 1e6 <= m_swarm->latest.updatedHostS) {
            m_swarm->latest.poses.clear();
            m_swarm->latest.updatedHostS = 0.0;
        }
    }
    ++m_rewinds;
    m_rewoundToUs = hostUs;
    ++m_version;
}

void StationState::setSwarm(std::optional<std::uint16_t> referenceBoardId, bool upright)
{
    const std::lock_guard lock(m_mutex);
    m_swarm.reset();
    if (referenceBoardId) {
        m_swarm.emplace();
        m_swarm->latest.referenceBoardId = *referenceBoardId;
        m_swarm->latest.upright = upright;
    }
    ++m_version;
}

void StationState::addSwarmUpdate(const std::vector<SwarmPose> &poses)
{
    const std::lock_guard lock(m_mutex);
    if (!m_swarm || poses.empty())
        return;
    m_swarm->latest.poses = poses;
    m_swarm->latest.updatedHostS = poses.front().hostTimeS;
    addSwarmTrailPoints(*m_swarm, poses);
    ++m_version;
}

void StationState::addSwarmTrailPoints(SwarmFrame &frame, const std::vector<SwarmPose> &poses)
{
    const auto hostUs = static_cast<qint64>(std::llround(poses.front().hostTimeS * 1e6));
    for (const SwarmPose &pose : poses)
        if (pose.status != SwarmStatus::Unplaced)
            frame.trails[pose.boardId].push_back({hostUs, pose.positionM});
    for (auto it = frame.trails.begin(); it != frame.trails.end();) {
        trimHistory(it->second, m_limits, hostUs);
        it = it->second.empty() ? frame.trails.erase(it) : std::next(it);
    }
}

SwarmView StationState::swarmView(const SwarmFrame &frame, qint64 nowUs, qint64 trailUs) const
{
    SwarmView view = frame.latest;
    for (const auto &[boardId, points] : frame.trails) {
        SwarmTrail trail{boardId, {}};
        std::optional<qint64> lastSpan;
        for (auto it = points.rbegin(); it != points.rend() && it->hostTimeUs >= nowUs - trailUs; ++it) {
            const qint64 span = trailSpanOf(it->hostTimeUs, m_limits.trailSpacingUs);
            if (lastSpan == span)
                continue;
            lastSpan = span;
            trail.positionsM.push_back(it->positionM);
        }
        if (trail.positionsM.empty())
            continue;
        std::reverse(trail.positionsM.begin(), trail.positionsM.end());
        view.trails.push_back(std::move(trail));
    }
    return view;
}

void StationState::addTrailPoint(Track &track, const NeighbourSample &sample) const
{
    if (!sample.hasBearing())
        return;
    NeighbourView::TrailPoint point{sample.hostTimeUs, sample.position,
                                    sample.track ? sample.track->position
                                                 : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
    // The newest of each span: a sample in the span of the last point
    // takes its place.
    if (!track.trail.empty() && trailSpanOf(track.trail.back().hostTimeUs, m_limits.trailSpacingUs) ==
                                    trailSpanOf(sample.hostTimeUs, m_limits.trailSpacingUs))
        track.trail.back() = point;
    else
        track.trail.push_back(point);
}

void StationState::trim(Track &track, qint64 nowUs)
{
    trimHistory(track.samples, m_limits, nowUs);
    // The trail holds no point older than the samples it came from.
    while (!track.trail.empty() &&
           (track.samples.empty() || track.trail.front().hostTimeUs < track.samples.front().hostTimeUs))
        track.trail.pop_front();
}

StationSnapshot StationState::snapshot(qint64 nowUs, qint64 trailUs) const
{
    const std::lock_guard lock(m_mutex);
    StationSnapshot snapshot;
    snapshot.takenHostUs = nowUs;
    snapshot.version = m_version;
    snapshot.rewinds = m_rewinds;
    snapshot.rewoundToUs = m_rewoundToUs;
    snapshot.boards.reserve(m_boards.size());
    for (const auto &[slot, board] : m_boards)
        snapshot.boards.push_back(board);
    for (const auto &[key, track] : m_tracks) {
        if (track.samples.empty())
            continue;
        NeighbourView view;
        view.slot = key.first;
        view.neighbourId = key.second;
        view.latest = track.samples.back();
        view.lastSeenHostUs = view.latest.hostTimeUs;
        view.totalSamples = track.total;
        const qint64 rateFrom = nowUs - m_limits.rateWindowUs;
        const qint64 trailFrom = nowUs - trailUs;
        const auto inWindow = static_cast<std::size_t>(track.samples.end() - firstFrom(track.samples, rateFrom));
        const auto trailStart =
            std::find_if(track.trail.rbegin(), track.trail.rend(), [trailFrom](const NeighbourView::TrailPoint &p) {
                return p.hostTimeUs < trailFrom;
            }).base();
        view.trail.assign(trailStart, track.trail.end());
        // A neighbour seen for less than the window is rated over its own span.
        const qint64 span = std::min(m_limits.rateWindowUs, nowUs - track.samples.front().hostTimeUs);
        view.rateHz =
            span > 0 && inWindow > 1 ? static_cast<double>(inWindow - 1) / (static_cast<double>(span) / 1e6) : 0.0;
        snapshot.neighbours.push_back(std::move(view));
    }
    snapshot.logs.assign(m_logs.begin(), m_logs.end());
    snapshot.messages.reserve(m_messages.size());
    for (const auto &[key, stats] : m_messages)
        snapshot.messages.push_back(stats);
    if (m_swarm)
        snapshot.swarm = swarmView(*m_swarm, nowUs, trailUs);
    return snapshot;
}

std::vector<NeighbourSample> StationState::samples(int slot, std::uint16_t neighbourId, qint64 sinceHostUs) const
{
    const std::lock_guard lock(m_mutex);
    std::vector<NeighbourSample> result;
    const auto found = m_tracks.find({slot, neighbourId});
    if (found == m_tracks.end())
        return result;
    const auto &samples = found->second.samples;
    auto first = std::upper_bound(samples.begin(), samples.end(), sinceHostUs,
                                  [](qint64 t, const NeighbourSample &s) { return t < s.hostTimeUs; });
    result.assign(first, samples.end());
    return result;
}

} // namespace reloki
