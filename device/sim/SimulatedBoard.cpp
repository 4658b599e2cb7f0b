#include "SimulatedBoard.h"

#include "Angles.h"
#include "BoardInfo.h"
#include "Direction.h"
#include "Frame.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>

namespace reloki::sim {

namespace {

static_assert(std::is_same_v<ParameterValue, proto::ParamWireValue>, "the schema's values must be the wire's values");

constexpr double kPulseWidthTaps = 0.7; // the DW1000 pulse, about 2 ns wide at 1 ns taps

constexpr std::uint64_t kTimeBackUs = 500'000; // Misbehaviour::TimeBack's step back

// Where a frame's header holds its payload length and its type.
constexpr std::size_t kLengthOffset = 2;
constexpr std::size_t kTypeOffset = 4;
using proto::kCrcBytes;
using proto::kHeaderBytes;
using proto::kMaxPayloadBytes;

struct MisbehaviourEntry {
    Misbehaviour misbehaviour;
    std::string_view name;
};
constexpr std::array<MisbehaviourEntry, 10> kMisbehaviours{{
    {Misbehaviour::WrongCrcInit, "wrong-crc-init"},
    {Misbehaviour::SeqNotReset, "seq-not-reset"},
    {Misbehaviour::TimeBack, "time-back"},
    {Misbehaviour::OversizeFrame, "oversize-frame"},
    {Misbehaviour::EchoBeforeAck, "echo-before-ack"},
    {Misbehaviour::AcceptOutOfRange, "accept-out-of-range"},
    {Misbehaviour::NoEcho, "no-echo"},
    {Misbehaviour::SilentOnMalformed, "silent-on-malformed"},
    {Misbehaviour::InvalidUtf8, "invalid-utf8"},
    {Misbehaviour::HealthInterval, "health-interval"},
}};
constexpr std::array<Misbehaviour, kMisbehaviours.size()> kMisbehaviourOrder = [] {
    std::array<Misbehaviour, kMisbehaviours.size()> order{};
    for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = kMisbehaviours[i].misbehaviour;
    return order;
}();

std::int16_t toInt16(double v) { return static_cast<std::int16_t>(std::clamp(std::lround(v), -32768l, 32767l)); }

const char *resetCauseText(ResetCause cause)
{
    switch (cause) {
    case ResetCause::PowerOn:
        return "power-on";
    case ResetCause::HostRequest:
        return "host request";
    case ResetCause::Watchdog:
        break;
    }
    return "watchdog";
}

proto::AckCode ackCodeFor(ParameterErrorKind kind)
{
    switch (kind) {
    case ParameterErrorKind::UnknownParameter:
        return proto::AckCode::UnknownParameter;
    case ParameterErrorKind::WrongType:
        return proto::AckCode::WrongType;
    case ParameterErrorKind::ReadOnly:
        return proto::AckCode::ReadOnly;
    case ParameterErrorKind::OutOfRange:
        break;
    }
    return proto::AckCode::OutOfRange;
}

proto::BoardBearingStatus boardStatus(BearingStatus status)
{
    switch (status) {
    case BearingStatus::Ok:
        return proto::BoardBearingStatus::Ok;
    case BearingStatus::TooFewRows:
        return proto::BoardBearingStatus::TooFewRows;
    case BearingStatus::RankDeficient:
    case BearingStatus::Ambiguous: // the protocol has no word for it (boards do not run the ML)
        return proto::BoardBearingStatus::RankDeficient;
    case BearingStatus::BadInput:
        break;
    }
    return proto::BoardBearingStatus::NoMeasurement;
}

std::string formatMetres(double m)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.2f m", m);
    return text;
}

const char *phaseName(std::size_t phase)
{
    static constexpr const char *kNames[kRppPhaseCount] = {"init", "data", "ranging", "bearing"};
    return kNames[phase];
}

} // namespace

std::span<const Misbehaviour> allMisbehaviours() { return kMisbehaviourOrder; }

std::string_view misbehaviourName(Misbehaviour misbehaviour)
{
    for (const MisbehaviourEntry &entry : kMisbehaviours) {
        if (entry.misbehaviour == misbehaviour)
            return entry.name;
    }
    return "unknown";
}

std::optional<Misbehaviour> misbehaviourFromName(std::string_view name)
{
    for (const MisbehaviourEntry &entry : kMisbehaviours) {
        if (entry.name == name)
            return entry.misbehaviour;
    }
    return std::nullopt;
}

SimulatedBoard::SimulatedBoard(const ScenarioConfig &scenario, std::uint16_t boardId)
    : m_scenario(scenario), m_id(boardId), m_world(scenario),
      m_physics(scenario.hardwareSeed(), scenario.hardwareId(boardId), scenario.array),
      m_params(BoardParameters::factoryDefaultsFor(boardId, scenario.array))
{
    m_config = m_params.config();
    startBoot(0, ResetCause::PowerOn);
}

proto::BoardInfo SimulatedBoard::boardInfo() const
{
    proto::BoardInfo info;
    info.boardId = m_config.nodeId;
    char serial[32];
    // The serial names the hardware (a board on the rig keeps its own).
    std::snprintf(serial, sizeof serial, "RLKSIM-%04X-%08llX", m_scenario.hardwareId(m_id),
                  static_cast<unsigned long long>(m_scenario.hardwareSeed() & 0xFFFFFFFFull));
    info.usbSerial = serial;
    info.firmwareVersion = kFirmwareVersion;
    info.protocolVersion = proto::kProtocolVersion;
    info.arrayKind = arrayKindCodeOf(m_config.arrayKind);
    for (std::size_t n = 0; n < kAntennaCount; ++n)
        for (std::size_t axis = 0; axis < 3; ++axis)
            info.antennaPositionsMm[n][axis] =
                static_cast<float>(m_config.positionsM[n](static_cast<Eigen::Index>(axis)) * 1000.0);
    info.channel = static_cast<std::uint8_t>(m_config.swarm.channel);
    return info;
}

std::optional<std::size_t> SimulatedBoard::send(const proto::Message &message, std::uint64_t atUs)
{
    return sendFrame([&](std::uint16_t seq, std::uint64_t deviceTimeUs,
                         std::vector<std::uint8_t> &out) { return BoardWire::encode(message, seq, deviceTimeUs, out); },
                     atUs);
}

std::optional<std::size_t> SimulatedBoard::sendFrame(
    const std::function<bool(std::uint16_t seq, std::uint64_t deviceTimeUs, std::vector<std::uint8_t> &out)> &encode,
    std::uint64_t atUs)
{
    if (m_timeBackAtUs && std::max(atUs, m_lastSentUs) >= *m_timeBackAtUs) {
        m_timeBackAtUs.reset();
        m_timeWentBack = true;
        m_bootStartUs = std::min(m_bootStartUs + kTimeBackUs, std::max(atUs, m_lastSentUs));
    }
    // Device time never goes back within one boot: the station reads a step
    // back as a reboot.
    const std::uint64_t at = std::max({atUs, m_lastSentUs, m_bootStartUs});
    m_lastSentUs = at;
    const std::size_t start = m_pending.size();
    if (!encode(m_seq, at - m_bootStartUs, m_pending))
        return std::nullopt; // the encoder refused it: nothing sent, the seq is the next frame's
    ++m_seq;
    ++m_framesSent[m_pending[start + kTypeOffset]];
    if (misbehaves(Misbehaviour::WrongCrcInit))
        resealPending(start);
    return start;
}

void SimulatedBoard::resealPending(std::size_t start)
{
    // The CRC continues from 0xFFFFFFFF, so it starts from the value 0.
    BoardWire::reseal(std::span(m_pending).subspan(start), misbehaves(Misbehaviour::WrongCrcInit) ? 0xFFFFFFFFu : 0u);
}

std::uint64_t SimulatedBoard::healthIntervalUs() const
{
    const std::uint64_t intervalUs = static_cast<std::uint64_t>(m_config.healthIntervalMs) * 1000u;
    return misbehaves(Misbehaviour::HealthInterval) ? 2 * intervalUs : intervalUs;
}

void SimulatedBoard::log(proto::Severity severity, std::string text)
{
    send(proto::LogLine{severity, std::move(text)});
}

void SimulatedBoard::ack(const HostRequest &request, proto::AckCode code, std::string detail)
{
    send(proto::Ack{request.type, request.seq, code, std::move(detail)});
}

void SimulatedBoard::applyConfig()
{
    m_config = m_params.config();
    m_world.setSwarmSettings(m_config.swarm);
    if (m_config.geometry)
        m_estimator.emplace(*m_config.geometry, m_config.estimator);
    else
        m_estimator.reset();
}

void SimulatedBoard::startBoot(std::uint64_t simTimeUs, ResetCause cause)
{
    m_state = State::Booting;
    m_resetCause = cause;
    m_bootStartUs = simTimeUs;
    m_lastSentUs = simTimeUs;
    m_nowUs = std::max(m_nowUs, simTimeUs);
    if (!misbehaves(Misbehaviour::SeqNotReset))
        m_seq = 0;
    ++m_bootCount;
    m_world.setSilent(m_id, true);
    m_wire.reset();
}

void SimulatedBoard::finishBoot()
{
    m_state = State::Running;
    m_params.boot();
    applyConfig();
    m_health = proto::Health{};
    m_backoffsAtBoot = m_world.csmaBackoffs(m_id);
    m_neighbours.clear();
    m_cirRequest.reset();
    m_sweepDoneLogged = false;
    if (m_scenario.kind == ScenarioKind::Sweep && m_id == m_scenario.defaultBoard())
        m_world.restartSweep(); // the rig homes when its board boots
    m_announcedCell.reset();
    m_timeoutWarned = false;
    m_world.setSilent(m_id, false);

    send(boardInfo());
    char text[160];
    std::snprintf(text, sizeof text,
                  "booted (reset cause: %s): simulated ReLoki board %u, firmware %u.%u.%u, channel %d",
                  resetCauseText(m_resetCause), m_config.nodeId, kFirmwareVersion[0], kFirmwareVersion[1],
                  kFirmwareVersion[2], m_config.swarm.channel);
    log(proto::Severity::Info, text);
    if (!m_config.geometry)
        log(proto::Severity::Warning, "array geometry invalid, no bearing: " + m_config.geometryProblem);
    m_nextHealthUs = m_nowUs + healthIntervalUs();
}

void SimulatedBoard::reboot(std::uint64_t simTimeUs, ResetCause cause)
{
    run(simTimeUs);
    if (m_state == State::Off)
        return;
    startBoot(m_nowUs, cause);
}

void SimulatedBoard::powerOff(std::uint64_t simTimeUs)
{
    run(simTimeUs);
    m_state = State::Off;
    m_pending.clear(); // what had not left the board is gone with the power
    m_world.setSilent(m_id, true);
    m_wire.reset();
}

void SimulatedBoard::powerOn(std::uint64_t simTimeUs)
{
    run(simTimeUs);
    if (m_state == State::Off)
        startBoot(m_nowUs, ResetCause::PowerOn);
}

void SimulatedBoard::advanceTo(std::uint64_t simTimeUs, std::vector<std::uint8_t> &out)
{
    run(simTimeUs);
    out.insert(out.end(), m_pending.begin(), m_pending.end());
    m_pending.clear();
}

void SimulatedBoard::run(std::uint64_t untilUs)
{
    untilUs = std::max(untilUs, m_nowUs);
    for (;;) {
        // The earliest of: boot completing, the next RPP ending, the next
        // health report. Ties go in that order.
        std::optional<std::uint64_t> bootAt;
        if (m_state == State::Booting && m_bootStartUs + kBootUs <= untilUs)
            bootAt = m_bootStartUs + kBootUs;
        const RppEvent *event = m_world.peek(untilUs);
        if (m_world.sweepFinished() && !m_sweepDoneLogged && m_state == State::Running) {
            m_sweepDoneLogged = true;
            log(proto::Severity::Info, "sweep finished: " + std::to_string(m_scenario.sweep.cellCount()) + " cells");
        }
        std::optional<std::uint64_t> healthAt;
        if (m_state == State::Running && m_nextHealthUs <= untilUs)
            healthAt = m_nextHealthUs;

        if (bootAt && (!event || *bootAt <= event->endUs) && (!healthAt || *bootAt <= *healthAt)) {
            m_nowUs = *bootAt;
            finishBoot();
        } else if (event && (!healthAt || event->endUs <= *healthAt)) {
            m_nowUs = std::max(m_nowUs, event->endUs);
            const RppEvent current = *event;
            m_world.pop();
            handleEvent(current);
        } else if (healthAt) {
            m_nowUs = *healthAt;
            sendHealth();
            m_nextHealthUs += healthIntervalUs();
        } else {
            break;
        }
    }
    m_nowUs = untilUs;
}

void SimulatedBoard::sendHealth()
{
    m_health.uptimeS = static_cast<std::uint32_t>((m_nowUs - m_bootStartUs) / 1'000'000u);
    m_health.csmaBackoffs = static_cast<std::uint32_t>(m_world.csmaBackoffs(m_id) - m_backoffsAtBoot);
    // An agent with data waiting has one RPP queued; the listener never has.
    m_health.queueDepth = m_scenario.transmits(m_id) ? 1 : 0;
    send(m_health);
    if (misbehaves(Misbehaviour::OversizeFrame)) {
        // An empty app_message from the encoder (payload all zeros) grown
        // past the limit. Zeros hold no sync bytes: a receiver
        // resynchronises on the next frame. Its seq is used again: no gap
        // besides it.
        const std::size_t start = m_pending.size();
        if (BoardWire::encode(proto::AppMessage{}, m_seq, m_lastSentUs - m_bootStartUs, m_pending)) {
            const std::size_t payloadBytes = kMaxPayloadBytes + 76;
            m_pending.resize(start + kHeaderBytes);
            m_pending[start + kLengthOffset] = static_cast<std::uint8_t>(payloadBytes);
            m_pending[start + kLengthOffset + 1] = static_cast<std::uint8_t>(payloadBytes >> 8);
            m_pending.resize(start + kHeaderBytes + payloadBytes + kCrcBytes, 0);
            BoardWire::reseal(std::span(m_pending).subspan(start));
        }
    }
    if (misbehaves(Misbehaviour::InvalidUtf8)) {
        // Latin-1 bytes put in place of the encoder's text, past its UTF-8 repair.
        const std::string text = "caf\xE9 \xFF\xFE temperature";
        if (const std::optional<std::size_t> start =
                send(proto::LogLine{proto::Severity::Info, std::string(text.size(), '?')})) {
            std::copy(text.begin(), text.end(),
                      m_pending.begin() + static_cast<std::ptrdiff_t>(*start + kHeaderBytes + 2));
            resealPending(*start);
        }
    }

    for (auto &[id, neighbour] : m_neighbours) {
        if (!neighbour.lost && m_nowUs - neighbour.lastHeardUs >= kNeighbourLostUs) {
            neighbour.lost = true;
            neighbour.lowpass.reset();
            log(proto::Severity::Warning, "neighbour " + std::to_string(id) + " lost (no RPP for 3 s)");
        }
    }
}

proto::RppReport SimulatedBoard::buildReport(const RppEvent &event, const RppMeasurement &m, bool withBearing)
{
    proto::RppReport report;
    report.sourceId = event.senderId;
    report.rppSeq = event.rppSeq;
    report.twrOk = m.outcome != RppOutcome::FailedRanging;
    report.rangeM = report.twrOk ? static_cast<float>(m.rangeM) : 0.0f;
    report.boardStatus = proto::BoardBearingStatus::NoMeasurement;
    if (!report.twrOk)
        return report; // the transaction ended at the ranging phase

    std::array<double, kAntennaCount> phase{};
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        const AntennaMeasurement &a = m.antennas[n];
        proto::AntennaSample &s = report.antennas[n];
        s.rxPowerDbm = static_cast<float>(a.rxPowerDbm);
        if (a.missed) {
            s.firstPathPowerDbm = -120.0f;
            continue;
        }
        const double cirPhase = a.phaseRad + a.sfdRad;
        s.i = toInt16(a.amplitude * std::cos(cirPhase));
        s.q = toInt16(a.amplitude * std::sin(cirPhase));
        s.sfdAngleRad = static_cast<float>(wrapAngle(a.sfdRad));
        s.firstPathIndex = static_cast<std::uint16_t>(std::lround(a.firstPathTap * 64.0)); // 10.6 fixed point
        s.firstPathPowerDbm = static_cast<float>(a.firstPathPowerDbm);
        // The board computes from the same quantised samples it reports.
        phase[n] = std::atan2(static_cast<double>(s.q), static_cast<double>(s.i)) -
                   (m_config.sfdCorrection ? static_cast<double>(s.sfdAngleRad) : 0.0);
    }

    if (withBearing) {
        if (!m_estimator) {
            report.boardStatus = proto::BoardBearingStatus::RankDeficient;
        } else {
            const BearingEstimate estimate = m_estimator->estimate(phase);
            report.boardStatus = boardStatus(estimate.status);
            report.boardMask = estimate.mask;
            if (estimate.hasBearing()) {
                Neighbour &neighbour = m_neighbours[event.senderId];
                const AzEl azEl =
                    azElFromDirection(neighbour.lowpass.update(estimate.direction, m_config.lowpassAlpha));
                report.boardAzimuthRad = static_cast<float>(azEl.azimuth);
                report.boardElevationRad = static_cast<float>(azEl.elevation);
            }
        }
    }

    if (!m_config.rawIq) {
        for (proto::AntennaSample &s : report.antennas) {
            s.i = 0;
            s.q = 0;
            s.sfdAngleRad = 0.0f;
        }
    }
    return report;
}

void SimulatedBoard::handleEvent(const RppEvent &event)
{
    if (m_state != State::Running)
        return;
    ++m_health.rppAttempts;
    if (event.senderId == m_id)
        return; // our own RPP: the others measure us

    // Announce each cell before its first reading, again after a reset.
    if (event.cell && m_id == m_scenario.listenerBoard() && m_announcedCell != event.cell->index) {
        m_announcedCell = event.cell->index;
        proto::CellMarker marker;
        marker.cellIndex = event.cell->index;
        marker.trueRangeM = static_cast<float>(event.cell->rangeM);
        marker.panRad = static_cast<float>(event.cell->panRad);
        marker.tiltRad = static_cast<float>(event.cell->tiltRad);
        marker.readings = static_cast<std::uint16_t>(m_scenario.sweep.readingsPerCell);
        send(marker, event.startUs);
    }

    // A phase slower than the board's timeout ends every transaction there.
    std::optional<std::size_t> timedOut;
    for (std::size_t phase = 0; phase < kRppPhaseCount; ++phase) {
        if (event.durations.longestWaitUs[phase] > static_cast<std::uint32_t>(m_config.timeoutMs) * 1000u) {
            timedOut = phase;
            break;
        }
    }

    Rng rng(Rng::mix({m_scenario.seed, m_id, event.senderId, event.rppSeq, event.startUs}));
    const RelativeGeometry geometry = m_world.relative(m_id, event);
    RppMeasurement m = m_physics.measure(geometry, m_config.receiver, rng);
    if (timedOut) {
        static constexpr RppOutcome kOutcome[kRppPhaseCount] = {RppOutcome::FailedInit, RppOutcome::FailedData,
                                                                RppOutcome::FailedRanging, RppOutcome::FailedBearing};
        m.outcome = kOutcome[*timedOut];
        if (m.outcome == RppOutcome::FailedBearing)
            m.antennas[0].missed = true;
        if (!m_timeoutWarned) {
            m_timeoutWarned = true;
            log(proto::Severity::Warning,
                std::string("RPP ") + phaseName(*timedOut) + " phase waits " +
                    std::to_string(event.durations.longestWaitUs[*timedOut] / 1000u) +
                    " ms, longer than rpp.timeout_ms = " + std::to_string(m_config.timeoutMs) + " ms");
        }
    }

    switch (m.outcome) {
    case RppOutcome::FailedInit:
        ++m_health.failuresInit;
        return;
    case RppOutcome::FailedData:
        ++m_health.failuresData;
        return;
    case RppOutcome::FailedRanging:
        ++m_health.failuresRanging;
        break;
    case RppOutcome::FailedBearing:
        ++m_health.failuresBearing;
        break;
    case RppOutcome::Ok:
        break;
    }

    const bool known = m_neighbours.contains(event.senderId);
    Neighbour &neighbour = m_neighbours[event.senderId];
    if (!known || neighbour.lost) {
        log(proto::Severity::Info, "neighbour " + std::to_string(event.senderId) + (known ? " heard again" : " heard") +
                                       " at " + formatMetres(m.rangeM));
        neighbour.lost = false;
    }
    neighbour.lastHeardUs = m_nowUs;

    send(buildReport(event, m, m.outcome == RppOutcome::Ok));
    if (event.cell)
        m_world.noteSweepReading(event.cell->index);

    if (m.outcome != RppOutcome::FailedRanging && m_cirRequest) {
        // The bearing frame was sampled: this RPP answers the CIR request.
        sendCirReply(event, m, *m_cirRequest);
        m_cirRequest.reset();
    }

    if (m.outcome == RppOutcome::Ok && event.app) {
        proto::AppMessage app;
        app.sourceId = event.senderId;
        app.messageId = event.app->messageId;
        app.packetCount = static_cast<std::uint8_t>(event.dataPackets);
        app.data = event.app->data;
        send(app);
    }
}

void SimulatedBoard::receiveHostBytes(std::span<const std::uint8_t> bytes)
{
    // Requests after a Reboot in the same chunk reach a board that is
    // already resetting: they are lost, as on the real board.
    const auto listening = [this] { return m_state == State::Running && !m_rebootRequested; };
    m_wire.receive(bytes, [&](const HostRequest &request) {
        if (!listening())
            return;
        if (request.message) {
            handleHostRequest(request);
        } else if (!misbehaves(Misbehaviour::SilentOnMalformed)) {
            // Every request gets an answer, one it cannot read too.
            sendFrame(
                [&](std::uint16_t seq, std::uint64_t deviceTimeUs, std::vector<std::uint8_t> &out) {
                    return BoardWire::encodeBadRequest(request, seq, deviceTimeUs, out);
                },
                m_nowUs);
        }
    });
    // The reset also resets the parser, which must not happen inside receive().
    if (m_rebootRequested) {
        m_rebootRequested = false;
        startBoot(m_nowUs, ResetCause::HostRequest);
    }
}

void SimulatedBoard::handleHostRequest(const HostRequest &frame)
{
    using namespace proto;
    const Message &message = *frame.message;
    if (misbehaves(Misbehaviour::TimeBack) && !m_timeBackAtUs && !m_timeWentBack)
        m_timeBackAtUs = m_nowUs + 1'000'000;
    // The answers follow docs/protocol.md: data requests are answered by
    // their data (an ack only for an error), commands by an ack.
    if (std::holds_alternative<BoardInfoRequest>(message)) {
        send(boardInfo());
    } else if (std::holds_alternative<ParamListRequest>(message)) {
        const auto count = static_cast<std::uint16_t>(m_params.size());
        for (std::uint16_t i = 0; i < count; ++i)
            send(ParamValue{i, count, m_params.schema().at(i).name, m_params.live(i)});
    } else if (const auto *get = std::get_if<ParamGet>(&message)) {
        const std::optional<std::size_t> index = m_params.schema().indexOf(get->name);
        if (!index) {
            ack(frame, AckCode::UnknownParameter, "unknown parameter '" + get->name + "'");
            return;
        }
        send(ParamValue{static_cast<std::uint16_t>(*index), static_cast<std::uint16_t>(m_params.size()), get->name,
                        m_params.live(*index)});
    } else if (const auto *set = std::get_if<ParamSet>(&message)) {
        answerParamSet(frame, *set);
    } else if (std::holds_alternative<ParamSave>(message)) {
        m_params.save();
        ack(frame, AckCode::Ok);
        log(Severity::Info, "parameters saved to flash");
    } else if (std::holds_alternative<ParamReset>(message)) {
        m_params.resetToDefaults();
        applyConfig();
        ack(frame, AckCode::Ok,
            m_params.rebootPending() ? "defaults restored; reboot-required parameters take effect after save and reboot"
                                     : "defaults restored (not saved)");
        log(Severity::Info, "parameters reset to defaults");
    } else if (std::holds_alternative<Reboot>(message)) {
        ack(frame, AckCode::Ok);
        log(Severity::Info, "rebooting on host request");
        m_rebootRequested = true;
    } else if (const auto *cir = std::get_if<CirRequest>(&message)) {
        answerCir(frame, *cir);
    }
}

void SimulatedBoard::answerParamSet(const HostRequest &frame, const proto::ParamSet &request)
{
    using namespace proto;
    if (const std::optional<ParameterError> error = m_params.set(request.name, request.value)) {
        if (error->kind != ParameterErrorKind::OutOfRange || !misbehaves(Misbehaviour::AcceptOutOfRange)) {
            ack(frame, ackCodeFor(error->kind), error->message);
            return;
        }
        m_params.setUnchecked(*m_params.schema().indexOf(request.name), request.value);
    }
    const std::size_t index = *m_params.schema().indexOf(request.name);
    const ParameterSpec &spec = m_params.schema().at(index);
    if (!spec.rebootRequired)
        applyConfig();
    // The echo carries what the board now stores, for the host to verify.
    const ParamValue echo{static_cast<std::uint16_t>(index), static_cast<std::uint16_t>(m_params.size()), request.name,
                          m_params.live(index)};
    if (misbehaves(Misbehaviour::EchoBeforeAck))
        send(echo);
    ack(frame, AckCode::Ok, spec.rebootRequired ? "takes effect after save and reboot" : "");
    if (!misbehaves(Misbehaviour::EchoBeforeAck) && !misbehaves(Misbehaviour::NoEcho))
        send(echo);
    log(Severity::Info, spec.name + " = " + ParameterSchema::formatValue(spec, request.value));
    if (!spec.rebootRequired && spec.group == "array" && !m_config.geometry)
        log(Severity::Warning, "array geometry invalid, no bearing: " + m_config.geometryProblem);
}

void SimulatedBoard::answerCir(const HostRequest &frame, const proto::CirRequest &request)
{
    using namespace proto;
    if (!m_config.cirSnapshots) {
        ack(frame, AckCode::BadRequest, "CIR snapshots are off (report.cir_snapshots)");
        return;
    }
    const std::size_t count = std::size_t{request.tapsBefore} + 1u + request.tapsAfter;
    if (count > kMaxCirTaps) {
        ack(frame, AckCode::BadRequest,
            "at most " + std::to_string(kMaxCirTaps) + " taps per antenna fit a cir_reply frame, asked for " +
                std::to_string(count));
        return;
    }
    // The accumulator is read out with the next RPP's bearing frame.
    m_cirRequest = request;
    ack(frame, AckCode::Ok);
}

void SimulatedBoard::sendCirReply(const RppEvent &event, const RppMeasurement &m, const proto::CirRequest &request)
{
    using namespace proto;
    const std::size_t count = std::size_t{request.tapsBefore} + 1u + request.tapsAfter;
    double firstPath = m.antennas[0].firstPathTap;
    for (const AntennaMeasurement &a : m.antennas)
        firstPath = std::min(firstPath, a.firstPathTap);
    const int firstTap = std::max(0, static_cast<int>(std::floor(firstPath)) - request.tapsBefore);

    CirReply reply;
    reply.sourceId = event.senderId;
    reply.rppSeq = event.rppSeq;
    reply.firstTapIndex = static_cast<std::uint16_t>(firstTap);
    Rng rng(Rng::mix({m_scenario.seed, m_id, event.senderId, event.rppSeq, event.startUs, 0x434952ull /* "CIR" */}));
    // Later paths: a few echoes, stronger when the first path is weak
    // against the total power (multipath).
    const double multipathDb = m.antennas[0].rxPowerDbm - m.antennas[0].firstPathPowerDbm;
    const double echoScale = std::clamp(std::pow(10.0, (multipathDb - 2.0) / 20.0), 1.0, 2.5);
    auto pulse = [](double d) { return std::exp(-0.5 * (d / kPulseWidthTaps) * (d / kPulseWidthTaps)); };
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        const AntennaMeasurement &a = m.antennas[n];
        struct Echo {
            double delay, amplitude, phase;
        };
        std::array<Echo, 3> echoes{};
        for (Echo &e : echoes)
            e = {rng.uniform(1.5, 10.0), std::min(0.9, rng.uniform(0.15, 0.5) * echoScale), rng.uniform(-kPi, kPi)};
        // A module that missed the first path saw only noise.
        const double amplitude = a.missed ? 0.0 : a.amplitude;
        const double cirPhase = a.phaseRad + a.sfdRad;
        const double noise = 25.0 + 0.01 * amplitude;
        reply.taps[n].resize(count);
        for (std::size_t t = 0; t < count; ++t) {
            const double x = firstTap + static_cast<double>(t) - a.firstPathTap;
            double re = amplitude * pulse(x) * std::cos(cirPhase);
            double im = amplitude * pulse(x) * std::sin(cirPhase);
            for (const Echo &e : echoes) {
                const double g = amplitude * e.amplitude * pulse(x - e.delay);
                re += g * std::cos(cirPhase + e.phase);
                im += g * std::sin(cirPhase + e.phase);
            }
            reply.taps[n][t] = CirTap{toInt16(re + rng.normal(0.0, noise)), toInt16(im + rng.normal(0.0, noise))};
        }
    }
    send(reply);
}

} // namespace reloki::sim
