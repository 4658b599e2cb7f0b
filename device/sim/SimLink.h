#pragma once

#include "FaultInjector.h"
#include "Link.h"
#include "ScenarioConfig.h"
#include "SimulatedBoard.h"

#include <QByteArray>
#include <QElapsedTimer>
#include <QString>
#include <QTimer>

#include <cstdint>
#include <memory>
#include <optional>

namespace reloki::sim {

/// How a SimLink runs its board.
struct SimLinkSettings {
    ScenarioConfig scenario;
    /// The board of the scenario to serve; 0 picks the scenario's default
    /// (the static receiver).
    std::uint16_t boardId = 0;
    FaultConfig faults;
    /// Simulation seconds per wall-clock second.
    double speed = 1.0;
    /// How often the board is advanced (wall-clock milliseconds).
    int tickMs = 5;
    /// Host bytes held while the board is stalled before write() refuses.
    qsizetype writeBacklogBytes = 64 * 1024;
    /// Set: the link's owner steps the simulation (SimLink::advanceTo) as
    /// fast as it likes instead of the wall clock driving it, and the bytes
    /// carry this host time plus the simulation time, as if the board had
    /// run in real time from then (a recording made faster than real time).
    std::optional<qint64> steppedFromHostUs;
};

/// The simulated board in-process, behind the Link interface: a QTimer
/// advances the board by the elapsed wall time times the speed, and its
/// bytes (after fault injection) come out of bytesReceived() stamped with
/// the host time. Simulation time starts at the first open() (the board is
/// plugged in then). Unplug faults close the link with errorOccurred();
/// open() fails until the port is back, then the board boots again. The
/// board keeps running while the link is closed, as a powered board does;
/// what it sends then is lost. A stepped link (steppedFromHostUs) has no
/// timer: the board runs only when advanceTo() says so.
class SimLink : public Link {
    Q_OBJECT
public:
    explicit SimLink(const SimLinkSettings &settings, QObject *parent = nullptr);
    ~SimLink() override;

    void open() override;
    void close() override;
    bool write(const QByteArray &bytes) override;
    QString description() const override;

    bool isOpen() const { return m_open; }
    const SimulatedBoard &board() const { return *m_board; }
    const FaultInjector &faults() const { return m_faults; }
    /// Simulation time now (microseconds since the first open(); 0 before;
    /// a stepped link: the time advanceTo() last reached).
    std::uint64_t simTimeUs() const;
    /// A stepped link: runs the board to `simTimeUs` and hands on what it
    /// sent, as a tick of the timer does in real time.
    void advanceTo(std::uint64_t simTimeUs);

private:
    void finishOpen();
    void tick();
    /// Runs the board and the fault schedule up to now; returns the bytes
    /// the host would read (empty while closed).
    QByteArray advance();
    /// Host bytes to the board, through the host-side faults.
    void deliverToBoard(const QByteArray &bytes);

    SimLinkSettings m_settings;
    std::unique_ptr<SimulatedBoard> m_board;
    FaultInjector m_faults;
    QTimer m_timer;
    QElapsedTimer m_clock;
    std::uint64_t m_steppedUs = 0;
    QByteArray m_stallBacklog;
    std::vector<std::uint8_t> m_boardBytes;
    std::vector<std::uint8_t> m_wireBytes;
    bool m_open = false;
    bool m_opening = false;
    bool m_backlogReported = false;
};

} // namespace reloki::sim
