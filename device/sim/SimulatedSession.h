#pragma once

#include "Link.h"
#include "Pipeline.h"
#include "ScenarioConfig.h"
#include "StationState.h"

#include <QByteArray>
#include <QString>

#include <cstdint>
#include <vector>

namespace reloki::sim {

/// What one read of one board's port returned.
struct SimulatedRead {
    int slot = 0;
    qint64 hostUs = 0;
    QByteArray bytes;
};

/// Every board of a scenario run for a while, as the station's ports would
/// have read them: the input of the station's paths measured without
/// waiting for real time (`reloki bench`).
struct SimulatedSession {
    std::vector<QString> boardNames;  ///< per slot, "simulated board N"
    std::vector<SimulatedRead> reads; ///< in host time order
    std::uint64_t frames = 0;
    std::uint64_t rppReports = 0;
    std::uint64_t bytes = 0;
    qint64 durationUs = 0;
};

/// Runs every board of `scenario` (of bench-load, its listeners: its agents
/// only transmit) for `durationS` seconds of its own clock,
/// reading each port every `readIntervalUs` (each port at its own moment,
/// so host times interleave), from `startHostUs`. The station asks every
/// board for its parameter list half a second in, as a recording station
/// does. Reads that returned nothing are left out.
SimulatedSession simulateSession(const ScenarioConfig &scenario, double durationS, qint64 startHostUs,
                                 std::uint64_t readIntervalUs = 5000);

/// A link fed by whoever holds it: the reads of a simulated session handed
/// to the station's pipeline as a port read would hand them, as fast as it
/// takes them (for measuring the pipeline). What the station writes goes
/// nowhere: the session's answers are already in its bytes.
class SimulatedSessionLink : public Link {
    Q_OBJECT
public:
    explicit SimulatedSessionLink(QString name) : m_name(std::move(name)) {}
    void open() override { emit opened(); }
    void close() override { emit closed(); }
    bool write(const QByteArray &) override { return true; }
    QString description() const override { return m_name; }
    void deliver(const SimulatedRead &read) { emit bytesReceived(read.bytes, read.hostUs); }

private:
    QString m_name;
};

/// The station's live pipeline on a session's boards (every link a
/// SimulatedSessionLink), counting the samples it made.
struct SimulatedSessionPipeline {
    explicit SimulatedSessionPipeline(const SimulatedSession &session);
    ~SimulatedSessionPipeline();
    /// Every read of the session, in order, to its board's link.
    void feed(const SimulatedSession &session);
    /// Reads [first, last) of the session, in order.
    void feed(const SimulatedSession &session, std::size_t first, std::size_t last);

    StationState state;
    Pipeline pipeline{state};
    std::vector<SimulatedSessionLink *> links;
    std::uint64_t samples = 0;
};

} // namespace reloki::sim
