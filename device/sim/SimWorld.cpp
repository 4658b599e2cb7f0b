#include "SimWorld.h"

#include "Angles.h"
#include "Direction.h"
#include "SwarmPose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace reloki::sim {

namespace {

constexpr double kUsPerS = 1e6;
constexpr std::uint64_t kAppIntervalUs = 2'000'000;
constexpr std::size_t kStatusEveryNthBlob = 5; // every 5th app message is a larger blob
constexpr std::size_t kBlobBytes = 300;
constexpr std::uint64_t kBenchFirstStartUs = 300'000;
constexpr double kBenchJitter = 0.1;

double seconds(std::uint64_t us) { return static_cast<double>(us) / kUsPerS; }

// Position and yaw along a path given as a function of time: yaw follows
// the velocity, taken by a central difference.
template <typename Path>
Pose poseAlong(const Path &path, double t)
{
    constexpr double dt = 1e-3;
    const Eigen::Vector3d p = path(t);
    const Eigen::Vector3d v = path(t + dt) - path(t - dt);
    Pose pose;
    pose.position = p;
    pose.yawRad = (v.x() == 0.0 && v.y() == 0.0) ? 0.0 : std::atan2(v.y(), v.x());
    return pose;
}

// Agent 1: a circle in front of the receiver, 1.5 m radius, 20 s a lap,
// half a metre above it.
Eigen::Vector3d circlePath(double t)
{
    const double angle = 2.0 * kPi * t / 20.0;
    return {2.5 + 1.5 * std::cos(angle), 0.8 + 1.5 * std::sin(angle), 0.5};
}

// Agent 2: a curved forward path, driven there and back every 30 s.
Eigen::Vector3d curvedForwardPath(double t)
{
    const double phase = std::fmod(t / 30.0, 1.0);
    const double s = phase < 0.5 ? 2.0 * phase : 2.0 - 2.0 * phase;
    return {1.0 + 5.0 * s, -2.5 + 2.0 * std::sin(kPi * s), 0.2 + 0.1 * std::sin(2.0 * kPi * s)};
}

// Further agents: small circles spread around the receiver at the golden
// angle, each with its own radius, lap time and height.
Eigen::Vector3d extraAgentPath(int k, double t)
{
    const double around = degToRad(137.5) * k;
    const double radius = 0.6 + 0.3 * (k % 3);
    const double lap = 12.0 + 3.0 * k;
    const double angle = 2.0 * kPi * t / lap + k;
    const Eigen::Vector3d centre(3.0 * std::cos(around), 3.0 * std::sin(around), 0.3 + 0.5 * std::sin(k));
    return centre + Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), 0.0);
}

} // namespace

Eigen::Matrix3d Pose::rotation() const { return orientation().toRotationMatrix(); }

Eigen::Quaterniond Pose::orientation() const
{
    return quaternionFromYawPitchRoll({radToDeg(yawRad), radToDeg(pitchRad), radToDeg(rollRad)});
}

Eigen::Vector3d Pose::toBoardFrame(const Eigen::Vector3d &world) const
{
    // Rz(-yaw) first, then Ry(-pitch), then Rx(-roll); a zero angle's step
    // is skipped rather than multiplied by one.
    const double cy = std::cos(yawRad);
    const double sy = std::sin(yawRad);
    Eigen::Vector3d v(cy * world.x() + sy * world.y(), -sy * world.x() + cy * world.y(), world.z());
    if (pitchRad != 0.0) {
        const double cp = std::cos(pitchRad);
        const double sp = std::sin(pitchRad);
        v = Eigen::Vector3d(cp * v.x() - sp * v.z(), v.y(), sp * v.x() + cp * v.z());
    }
    if (rollRad != 0.0) {
        const double cr = std::cos(rollRad);
        const double sr = std::sin(rollRad);
        v = Eigen::Vector3d(v.x(), cr * v.y() + sr * v.z(), -sr * v.y() + cr * v.z());
    }
    return v;
}

Pose sweepRigPose(const SweepCell &cell)
{
    // The pan stage turns about the world z, the tilt stage about the
    // panned y: the source on the world x axis is seen at
    // (cos p cos y, -sin y, sin p cos y), which (cos el cos az, cos el sin az,
    // sin el) fixes with the yaw's cosine not negative.
    const double cosEl = std::cos(cell.tiltRad);
    const double sinEl = std::sin(cell.tiltRad);
    const double forward = cosEl * std::cos(cell.panRad);
    Pose pose;
    pose.yawRad = std::atan2(-cosEl * std::sin(cell.panRad), std::hypot(forward, sinEl));
    pose.pitchRad = std::atan2(sinEl, forward);
    return pose;
}

SimWorld::SimWorld(const ScenarioConfig &config)
    : m_config(config), m_rng(Rng::mix({config.seed, 0x574F524C44ull /* "WORLD" */}))
{
    const std::size_t slots = static_cast<std::size_t>(config.boardCount()) + 1; // index = board id
    m_rppSeq.assign(slots, 0);
    m_silent.assign(slots, false);
    m_backoffs.assign(slots, 0);
    m_appCount.assign(slots, 0);
    m_nextAppUs.resize(slots);
    for (std::size_t b = 0; b < slots; ++b)
        m_nextAppUs[b] = 1'000'000 + 370'000 * b; // staggered so agents do not all send at once
    if (config.kind == ScenarioKind::Sweep)
        m_cellCount = config.sweep.cellCount();
    if (config.kind == ScenarioKind::BenchLoad && config.bench.rateHz > 0.0) {
        // Once the listeners have booted, the agents start spread over one
        // period, so their RPPs do not all end together.
        const double periodUs = kUsPerS / config.bench.rateHz;
        m_benchPending.resize(slots);
        m_benchNextStartUs.assign(slots, 0);
        for (int agent = 1; agent <= config.bench.agents; ++agent)
            m_benchNextStartUs[static_cast<std::size_t>(agent)] =
                kBenchFirstStartUs +
                static_cast<std::uint64_t>(std::llround(periodUs * (agent - 1) / config.bench.agents));
    }
}

void SimWorld::setSwarmSettings(const SwarmSettings &settings) { m_settings = settings; }

void SimWorld::setSilent(std::uint16_t boardId, bool silent)
{
    if (boardId < m_silent.size())
        m_silent[boardId] = silent;
}

std::uint64_t SimWorld::csmaBackoffs(std::uint16_t boardId) const
{
    return boardId < m_backoffs.size() ? m_backoffs[boardId] : 0;
}

void SimWorld::noteSweepReading(std::uint32_t cellIndex)
{
    if (cellIndex == m_cell)
        ++m_readingsInCell;
}

void SimWorld::restartSweep()
{
    if (m_config.kind != ScenarioKind::Sweep)
        return;
    m_cell = 0;
    m_attemptsInCell = 0;
    m_readingsInCell = 0;
    m_next.reset(); // an RPP of the cell the rig left is not one of the first cell
}

bool SimWorld::sweepFinished() const { return m_config.kind == ScenarioKind::Sweep && m_cell >= m_cellCount; }

const RppEvent *SimWorld::peek(std::uint64_t untilUs)
{
    scheduleNext(untilUs);
    if (m_next && m_next->endUs <= untilUs)
        return &*m_next;
    return nullptr;
}

void SimWorld::pop() { m_next.reset(); }

std::optional<AppPayload> SimWorld::takeAppPayload(std::uint16_t sender, std::uint64_t startUs)
{
    if (m_config.kind == ScenarioKind::Sweep || startUs < m_nextAppUs[sender])
        return std::nullopt;
    m_nextAppUs[sender] = startUs + kAppIntervalUs;
    AppPayload app;
    app.messageId = m_appCount[sender]++;
    if (app.messageId % kStatusEveryNthBlob == kStatusEveryNthBlob - 1) {
        // A larger message (a map tile, say): needs several radio packets.
        Rng bytes(Rng::mix({m_config.seed, sender, app.messageId, 0x424C4F42ull}));
        app.data.resize(kBlobBytes);
        for (std::uint8_t &b : app.data)
            b = static_cast<std::uint8_t>(bytes.next());
    } else {
        const Pose pose = poseAt(sender, startUs);
        char text[128];
        const int n = std::snprintf(text, sizeof text, "agent %u t=%.2f s pos=(%.2f, %.2f, %.2f) m yaw=%.0f deg",
                                    sender, seconds(startUs), pose.position.x(), pose.position.y(), pose.position.z(),
                                    radToDeg(pose.yawRad));
        app.data.assign(text, text + std::clamp(n, 0, static_cast<int>(sizeof text) - 1));
    }
    return app;
}

RppEvent SimWorld::startRpp(std::uint16_t sender, std::uint64_t startUs)
{
    RppEvent event;
    event.senderId = sender;
    event.rppSeq = m_rppSeq[sender]++;
    event.startUs = startUs;
    event.app = takeAppPayload(sender, startUs);
    if (event.app) {
        const int size = std::max(1, m_settings.packetSizeBytes);
        event.dataPackets = static_cast<int>((event.app->data.size() + static_cast<std::size_t>(size) - 1) /
                                             static_cast<std::size_t>(size));
    }
    event.durations = rppDurations(m_settings, event.dataPackets);
    event.endUs = event.startUs + event.durations.totalUs();
    return event;
}

void SimWorld::scheduleBenchLoad()
{
    // No air to share: every agent keeps an RPP under way on its own clock,
    // and the next event is whichever of them ends first.
    const double periodUs = kUsPerS / m_config.bench.rateHz;
    const auto lo = static_cast<std::int64_t>(std::llround(periodUs * (1.0 - kBenchJitter)));
    const auto hi = static_cast<std::int64_t>(std::llround(periodUs * (1.0 + kBenchJitter)));
    std::optional<std::size_t> first;
    for (std::size_t id = 1; id <= static_cast<std::size_t>(m_config.bench.agents); ++id) {
        if (m_silent[id])
            continue;
        std::optional<RppEvent> &pending = m_benchPending[id];
        if (!pending) {
            pending = startRpp(static_cast<std::uint16_t>(id), m_benchNextStartUs[id]);
            m_benchNextStartUs[id] += static_cast<std::uint64_t>(std::max<std::int64_t>(1, m_rng.integer(lo, hi)));
        }
        if (!first || pending->endUs < m_benchPending[*first]->endUs)
            first = id;
    }
    if (first)
        m_next = *std::exchange(m_benchPending[*first], std::nullopt);
}

void SimWorld::scheduleNext(std::uint64_t untilUs)
{
    if (m_next)
        return;
    if (m_config.kind == ScenarioKind::BenchLoad) {
        scheduleBenchLoad();
        return;
    }
    const bool sweep = m_config.kind == ScenarioKind::Sweep;
    if (sweep) {
        const int readings = m_config.sweep.readingsPerCell;
        if (m_cell < m_cellCount && (m_readingsInCell >= readings || m_attemptsInCell >= 4 * readings)) {
            // The rig moves to the next cell while the source waits.
            ++m_cell;
            m_attemptsInCell = 0;
            m_readingsInCell = 0;
            m_airFreeUs += static_cast<std::uint64_t>(std::llround(m_config.sweep.settleS * kUsPerS));
        }
        if (m_cell >= m_cellCount)
            return;
    }

    std::vector<std::uint16_t> senders;
    for (int b = 1; b <= m_config.boardCount(); ++b) {
        const auto id = static_cast<std::uint16_t>(b);
        if (m_config.transmits(id) && !m_silent[id])
            senders.push_back(id);
    }
    if (senders.empty()) {
        // Nobody wants the air: it stays idle up to now.
        m_airFreeUs = std::max(m_airFreeUs, untilUs);
        return;
    }

    // CSMA: every waiting sender draws a backoff; the shortest goes first
    // and the others sense the air busy and defer.
    const int lo = std::min(m_settings.backoffMinMs, m_settings.backoffMaxMs) * 1000;
    const int hi = std::max(m_settings.backoffMinMs, m_settings.backoffMaxMs) * 1000;
    std::uint16_t winner = senders.front();
    std::int64_t best = -1;
    for (std::uint16_t id : senders) {
        const std::int64_t backoff = m_rng.integer(lo, hi);
        if (best < 0 || backoff < best) {
            best = backoff;
            winner = id;
        }
    }
    for (std::uint16_t id : senders) {
        if (id != winner)
            ++m_backoffs[id];
    }

    RppEvent event = startRpp(winner, m_airFreeUs + static_cast<std::uint64_t>(best));
    m_airFreeUs = event.endUs;

    if (sweep) {
        event.cell = m_config.sweep.cell(m_cell);
        ++m_attemptsInCell;
    }
    m_next = std::move(event);
}

Pose SimWorld::poseAt(std::uint16_t boardId, std::uint64_t timeUs) const
{
    const double t = seconds(timeUs);
    if (m_config.kind == ScenarioKind::Sweep) {
        // The rig at the origin, turned to the cell; the source on its world x axis.
        if (m_cellCount == 0)
            return Pose{};
        const SweepCell cell = m_config.sweep.cell(std::min(m_cell, m_cellCount - 1));
        if (boardId == m_config.listenerBoard())
            return sweepRigPose(cell);
        Pose source;
        source.position = Eigen::Vector3d(cell.rangeM, 0.0, 0.0);
        return source;
    }
    if (boardId == m_config.listenerBoard())
        return Pose{}; // the static receiver sits at the origin
    if (!m_config.transmits(boardId)) {
        // Further bench-load listeners: static, on a 1 m circle around the first.
        const int k = boardId - m_config.listenerBoard();
        const double around = 2.0 * kPi * k / m_config.bench.listeners;
        Pose pose;
        pose.position = Eigen::Vector3d(std::cos(around), std::sin(around), 0.0);
        return pose;
    }
    if (boardId == 1)
        return poseAlong(circlePath, t);
    if (boardId == 2)
        return poseAlong(curvedForwardPath, t);
    return poseAlong([boardId](double s) { return extraAgentPath(boardId, s); }, t);
}

RelativeGeometry SimWorld::relative(std::uint16_t receiverId, const RppEvent &event) const
{
    RelativeGeometry geometry;
    if (event.cell) {
        // The rig turns the receiver so that the source sits at (pan, tilt).
        geometry.direction = directionFromAzEl(event.cell->panRad, event.cell->tiltRad);
        geometry.rangeM = event.cell->rangeM;
        return geometry;
    }
    // The bearing is measured in the last phase; take the poses then.
    return relativeAt(receiverId, event.senderId, event.endUs - event.durations.phaseUs[3] / 2);
}

RelativeGeometry SimWorld::relativeAt(std::uint16_t receiverId, std::uint16_t senderId, std::uint64_t timeUs) const
{
    RelativeGeometry geometry;
    const Pose receiver = poseAt(receiverId, timeUs);
    const Pose sender = poseAt(senderId, timeUs);
    const Eigen::Vector3d local = receiver.toBoardFrame(sender.position - receiver.position);
    geometry.rangeM = local.norm();
    if (geometry.rangeM > 1e-3)
        geometry.direction = local / geometry.rangeM;
    return geometry;
}

std::map<std::uint16_t, Pose> SimWorld::posesAt(std::uint64_t timeUs) const
{
    std::map<std::uint16_t, Pose> poses;
    for (int b = 1; b <= m_config.boardCount(); ++b)
        poses.emplace(static_cast<std::uint16_t>(b), poseAt(static_cast<std::uint16_t>(b), timeUs));
    return poses;
}

RelativePose SimWorld::poseInFrameOf(std::uint16_t referenceId, std::uint16_t boardId, std::uint64_t timeUs) const
{
    const Pose reference = poseAt(referenceId, timeUs);
    const Pose board = poseAt(boardId, timeUs);
    RelativePose relative;
    relative.position = reference.toBoardFrame(board.position - reference.position);
    relative.orientation = (reference.orientation().conjugate() * board.orientation()).normalized();
    return relative;
}

} // namespace reloki::sim
