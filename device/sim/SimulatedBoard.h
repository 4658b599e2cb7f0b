#pragma once

#include "BearingLowpass.h"
#include "BoardParameters.h"
#include "BoardWire.h"
#include "Messages.h"
#include "RadioPhysics.h"
#include "ScenarioConfig.h"
#include "SimWorld.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string_view>
#include <vector>

namespace reloki::sim {

enum class ResetCause : std::uint8_t { PowerOn, HostRequest, Watchdog };

/// Ways a board breaks docs/protocol.md on purpose, so that a conformance
/// check (`reloki conform`) can be seen to catch each one.
enum class Misbehaviour : std::uint8_t {
    WrongCrcInit,      ///< CRC-32 with initial value 0 instead of 0xFFFFFFFF
    SeqNotReset,       ///< seq continues across a reboot
    TimeBack,          ///< time_us goes back once, a second after the host's first request, without a reboot
    OversizeFrame,     ///< a frame of more than 1024 payload bytes with every health report
    EchoBeforeAck,     ///< a param_set's value echo goes before its ack
    AcceptOutOfRange,  ///< an out-of-range param_set is acknowledged ok and stored
    NoEcho,            ///< a param_set is answered without its value echo
    SilentOnMalformed, ///< no answer to a request the board cannot read
    InvalidUtf8,       ///< a log line with bytes that are not UTF-8 with every health report
    HealthInterval,    ///< health at twice board.health_interval_ms
};

/// Every misbehaviour, in the order help lists them.
std::span<const Misbehaviour> allMisbehaviours();
/// "wrong-crc-init", "seq-not-reset", ...: the word `--misbehave` takes.
std::string_view misbehaviourName(Misbehaviour misbehaviour);
std::optional<Misbehaviour> misbehaviourFromName(std::string_view name);

/// One simulated ReLoki board as its host sees it: a protocol endpoint
/// driven by simulation time, with the physics of RadioPhysics behind it
/// and its parameters served over the protocol. Qt-free and
/// deterministic: the same scenario, board, call sequence and times give
/// the same bytes, however the time is chunked.
///
/// Time is the simulation's clock in microseconds, monotonic and never
/// restarting; frames carry the board's device time (microseconds since
/// its last reset), which does restart at every reboot.
class SimulatedBoard {
public:
    /// Board `boardId` (1-based) of `scenario`, powered on at time 0.
    SimulatedBoard(const ScenarioConfig &scenario, std::uint16_t boardId);

    /// Runs the board up to `simTimeUs` and appends the frames it sent in
    /// the meantime: BoardInfo after boot, RppReports (with the board's own
    /// mask and bearing) and AppMessages, Health every interval, LogLines,
    /// CellMarkers in a sweep, and the answers to host requests.
    void advanceTo(std::uint64_t simTimeUs, std::vector<std::uint8_t> &out);
    /// Bytes from the host, in any chunking; requests are answered at the
    /// current time (the answers come out with the next advanceTo()), as
    /// docs/protocol.md says: board info and parameter values for the
    /// requests that ask for them (an Ack only on error), an Ack for
    /// param_set (then the value echo), save, reset, reboot and CIR
    /// requests; a CirReply follows the next RPP. Ignored while the board
    /// is off or booting.
    void receiveHostBytes(std::span<const std::uint8_t> bytes);

    /// A reset at `simTimeUs` (watchdog, or what a host Reboot does):
    /// sequence and device time restart, parameters reload from flash.
    void reboot(std::uint64_t simTimeUs, ResetCause cause = ResetCause::Watchdog);
    /// Power goes away at `simTimeUs` (unplug): unsent frames are lost.
    void powerOff(std::uint64_t simTimeUs);
    /// Power comes back at `simTimeUs`: the board boots.
    void powerOn(std::uint64_t simTimeUs);
    /// From now on the board breaks the protocol this way too.
    void misbehave(Misbehaviour misbehaviour) { m_misbehaviours.insert(misbehaviour); }

    bool poweredOn() const { return m_state != State::Off; }
    /// Booted and serving (not off, not booting).
    bool running() const { return m_state == State::Running; }
    std::uint16_t boardId() const { return m_id; }
    std::uint64_t simTimeUs() const { return m_nowUs; }
    std::uint64_t deviceTimeUs() const { return m_nowUs - m_bootStartUs; }
    std::uint32_t bootCount() const { return m_bootCount; }

    proto::BoardInfo boardInfo() const;
    const BoardParameters &parameters() const { return m_params; }
    const BoardConfig &config() const { return m_config; }
    /// The board's physical truth (for tests and calibration checks).
    const RadioPhysics &physics() const { return m_physics; }
    const SimWorld &world() const { return m_world; }
    /// Frames sent since construction, by message type.
    const std::array<std::uint64_t, 256> &framesSent() const { return m_framesSent; }

    static constexpr std::uint64_t kBootUs = 250'000;
    static constexpr std::array<std::uint8_t, 3> kFirmwareVersion{0, 4, 0};
    /// A neighbour not heard for this long is reported lost.
    static constexpr std::uint64_t kNeighbourLostUs = 3'000'000;

private:
    enum class State : std::uint8_t { Off, Booting, Running };

    struct Neighbour {
        std::uint64_t lastHeardUs = 0;
        bool lost = false;
        BearingLowpass lowpass;
    };

    void run(std::uint64_t untilUs);
    void startBoot(std::uint64_t simTimeUs, ResetCause cause);
    void finishBoot();
    void applyConfig();
    void handleEvent(const RppEvent &event);
    void sendHealth();
    void handleHostRequest(const HostRequest &request);
    void answerParamSet(const HostRequest &frame, const proto::ParamSet &request);
    void answerCir(const HostRequest &frame, const proto::CirRequest &request);
    void sendCirReply(const RppEvent &event, const RppMeasurement &m, const proto::CirRequest &request);
    void ack(const HostRequest &request, proto::AckCode code, std::string detail = {});
    void log(proto::Severity severity, std::string text);
    /// Sends `message` as the next frame, encoded by firmware/'s library
    /// (BoardWire); where it starts in m_pending, nullopt when refused.
    std::optional<std::size_t> send(const proto::Message &message, std::uint64_t atUs);
    std::optional<std::size_t> send(const proto::Message &message) { return send(message, m_nowUs); }
    /// Appends the frame `encode` makes with the next seq and device time.
    std::optional<std::size_t> sendFrame(const std::function<bool(std::uint16_t seq, std::uint64_t deviceTimeUs,
                                                                  std::vector<std::uint8_t> &out)> &encode,
                                         std::uint64_t atUs);
    /// Puts the CRC the board computes on the frame at m_pending[start]
    /// after its bytes were changed.
    void resealPending(std::size_t start);
    bool misbehaves(Misbehaviour misbehaviour) const { return m_misbehaviours.contains(misbehaviour); }
    std::uint64_t healthIntervalUs() const;
    proto::RppReport buildReport(const RppEvent &event, const RppMeasurement &m, bool withBearing);

    ScenarioConfig m_scenario;
    std::uint16_t m_id;
    SimWorld m_world;
    RadioPhysics m_physics;
    BoardParameters m_params;
    BoardConfig m_config;
    std::optional<BearingEstimator> m_estimator;

    State m_state = State::Off;
    ResetCause m_resetCause = ResetCause::PowerOn;
    std::uint64_t m_nowUs = 0;
    std::uint64_t m_bootStartUs = 0;
    std::uint64_t m_lastSentUs = 0;
    std::uint64_t m_nextHealthUs = 0;
    std::uint32_t m_bootCount = 0;
    std::uint16_t m_seq = 0;
    std::vector<std::uint8_t> m_pending;
    BoardWire m_wire; ///< firmware/'s encoders and request parser

    proto::Health m_health;
    std::uint64_t m_backoffsAtBoot = 0;
    std::map<std::uint16_t, Neighbour> m_neighbours;
    std::optional<proto::CirRequest> m_cirRequest;
    std::optional<std::uint32_t> m_announcedCell;
    bool m_timeoutWarned = false;
    bool m_rebootRequested = false;
    bool m_sweepDoneLogged = false;
    std::array<std::uint64_t, 256> m_framesSent{};
    std::set<Misbehaviour> m_misbehaviours;
    std::optional<std::uint64_t> m_timeBackAtUs; ///< TimeBack: when device time steps back
    bool m_timeWentBack = false;
};

} // namespace reloki::sim
