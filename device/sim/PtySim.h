#pragma once

#include "FaultInjector.h"
#include "Result.h"
#include "ScenarioConfig.h"
#include "SimulatedBoard.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace reloki::sim {

/// How `reloki sim --pty` serves its board.
struct PtySimSettings {
    ScenarioConfig scenario;
    std::uint16_t boardId = 0; ///< 0: the scenario's default (the static receiver)
    FaultConfig faults;
    /// Protocol rules the board breaks on purpose (`--misbehave`).
    std::vector<Misbehaviour> misbehaviours;
    double speed = 1.0;     ///< simulation seconds per wall-clock second
    double durationS = 0.0; ///< simulation seconds to serve; 0: until stopped
    /// When set, a symlink kept pointing at the current pseudo-terminal.
    std::string linkPath;
    int tickMs = 5;
    /// Bytes held for a host that is not reading before output is dropped.
    std::size_t outputBacklogBytes = 16 * 1024;
    /// Notable events (unplug, replug, drops), one line each.
    std::function<void(const std::string &)> log;
};

struct PtySimStats {
    std::uint64_t bytesWritten = 0;
    std::uint64_t bytesDropped = 0; ///< did not fit: the host was not reading
    std::uint64_t chunksDropped = 0;
    std::uint64_t bytesDiscardedUnread = 0; ///< written, but nobody read them before the queue filled
    std::uint64_t hostBytesRead = 0;
    std::uint64_t ptysOpened = 0;
    std::uint64_t unplugs = 0;
};

/// One simulated board behind a pseudo-terminal, so that the station's
/// real serial code reads it like a USB board. Qt-free POSIX: a
/// posix_openpt pair in raw mode; the board is served on the master side
/// in real time (times the speed), with non-blocking writes so a host that
/// does not read never blocks the simulator. The simulator keeps the slave
/// side open itself, so the raw terminal settings persist and the stream
/// survives a host closing and reopening the port; what nobody reads is
/// discarded once the terminal's input queue is nearly full, so a host
/// that connects late gets a few kilobytes of old frames at most. An unplug fault closes
/// both sides (the host sees the port go away), and after the pause a new
/// pair under a new name appears.
class PtySim {
public:
    explicit PtySim(PtySimSettings settings);
    ~PtySim();
    PtySim(const PtySim &) = delete;
    PtySim &operator=(const PtySim &) = delete;

    /// Opens the first pair; returns the path to announce: the link path
    /// when one is set, else the tty name.
    Result<std::string> open();
    /// Serves until `stop` becomes true or the duration has passed (then
    /// closes the pair and removes the link). `announce` is called with the
    /// path after every replug.
    void run(const std::atomic<bool> &stop, const std::function<void(const std::string &)> &announce = {});

    /// The tty name of the current pair ("" while unplugged).
    const std::string &ttyPath() const { return m_ttyPath; }
    const PtySimStats &stats() const { return m_stats; }
    const SimulatedBoard &board() const { return *m_board; }
    const FaultInjector &faults() const { return m_faults; }

private:
    std::optional<std::string> openPair();
    void closePair();
    std::optional<std::string> pointLink();
    void removeLink();
    void readHost();
    void flushBacklog();
    void discardUnread();
    void note(const std::string &line) const;

    PtySimSettings m_settings;
    std::unique_ptr<SimulatedBoard> m_board;
    FaultInjector m_faults;
    int m_master = -1;
    int m_slave = -1;
    std::string m_ttyPath;
    std::string m_previousTty;
    std::vector<std::uint8_t> m_boardBytes;
    std::vector<std::uint8_t> m_wireBytes;
    std::vector<std::uint8_t> m_backlog;
    std::size_t m_backlogSent = 0;
    PtySimStats m_stats;
    bool m_discardReported = false;
};

} // namespace reloki::sim
