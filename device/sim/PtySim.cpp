#include "PtySim.h"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

namespace reloki::sim {

namespace {

std::string errnoText(const char *what) { return std::string(what) + ": " + std::strerror(errno); }

// The terminal's line discipline holds at most 4095 bytes; this close to
// full, nobody has been reading for a while.
constexpr int kUnreadInputLimit = 4000;

std::uint16_t chooseBoard(const PtySimSettings &settings)
{
    return settings.boardId != 0 ? settings.boardId : settings.scenario.defaultBoard();
}

std::string readLink(const std::string &path)
{
    char target[4096];
    const ssize_t n = ::readlink(path.c_str(), target, sizeof target - 1);
    return n > 0 ? std::string(target, static_cast<std::size_t>(n)) : std::string();
}

} // namespace

PtySim::PtySim(PtySimSettings settings)
    : m_settings(std::move(settings)),
      m_board(std::make_unique<SimulatedBoard>(m_settings.scenario, chooseBoard(m_settings))),
      m_faults(m_settings.faults, m_settings.scenario.seed ^ chooseBoard(m_settings))
{
    if (!(m_settings.speed > 0.0))
        m_settings.speed = 1.0;
    for (const Misbehaviour misbehaviour : m_settings.misbehaviours)
        m_board->misbehave(misbehaviour);
}

PtySim::~PtySim()
{
    removeLink();
    closePair();
}

void PtySim::note(const std::string &line) const
{
    if (m_settings.log)
        m_settings.log(line);
}

std::optional<std::string> PtySim::openPair()
{
    // Linux hands out the lowest free pts number, which after an unplug is
    // often the old one; a replug must show a new name, so a pair that got
    // the old name is held while another is opened.
    int placeholder = -1;
    for (int attempt = 0; attempt < 2; ++attempt) {
        const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
        if (master < 0)
            return errnoText("posix_openpt");
        char name[256];
        if (::grantpt(master) != 0 || ::unlockpt(master) != 0 || ::ptsname_r(master, name, sizeof name) != 0) {
            const std::string error = errnoText("grantpt/unlockpt/ptsname");
            ::close(master);
            if (placeholder >= 0)
                ::close(placeholder);
            return error;
        }
        if (attempt == 0 && !m_previousTty.empty() && m_previousTty == name) {
            placeholder = master;
            continue;
        }
        const int slave = ::open(name, O_RDWR | O_NOCTTY);
        if (slave < 0) {
            const std::string error = errnoText(name);
            ::close(master);
            if (placeholder >= 0)
                ::close(placeholder);
            return error;
        }
        termios raw{};
        if (::tcgetattr(slave, &raw) == 0) {
            ::cfmakeraw(&raw);
            ::cfsetispeed(&raw, B115200);
            ::cfsetospeed(&raw, B115200);
            ::tcsetattr(slave, TCSANOW, &raw);
        }
        const int flags = ::fcntl(master, F_GETFL);
        ::fcntl(master, F_SETFL, flags | O_NONBLOCK);
        m_master = master;
        m_slave = slave;
        m_ttyPath = name;
        m_previousTty = name;
        ++m_stats.ptysOpened;
        break;
    }
    if (placeholder >= 0)
        ::close(placeholder);
    m_backlog.clear();
    m_backlogSent = 0;
    return std::nullopt;
}

void PtySim::closePair()
{
    if (m_slave >= 0)
        ::close(m_slave);
    if (m_master >= 0)
        ::close(m_master);
    m_slave = -1;
    m_master = -1;
    m_ttyPath.clear();
}

std::optional<std::string> PtySim::pointLink()
{
    if (m_settings.linkPath.empty())
        return std::nullopt;
    const std::string &link = m_settings.linkPath;
    struct stat info {};
    if (::lstat(link.c_str(), &info) == 0 && !S_ISLNK(info.st_mode))
        return "--link: " + link + " exists and is not a symlink";
    // Point a fresh link at the new tty and rename it over the old one, so
    // the path never dangles for a reader that opens it meanwhile.
    const std::string temporary = link + ".tmp" + std::to_string(::getpid());
    ::unlink(temporary.c_str());
    if (::symlink(m_ttyPath.c_str(), temporary.c_str()) != 0)
        return errnoText(("--link: " + temporary).c_str());
    if (::rename(temporary.c_str(), link.c_str()) != 0) {
        const std::string error = errnoText(("--link: " + link).c_str());
        ::unlink(temporary.c_str());
        return error;
    }
    return std::nullopt;
}

void PtySim::removeLink()
{
    if (m_settings.linkPath.empty() || m_previousTty.empty())
        return;
    // Only our own link: the user may have pointed the path elsewhere.
    if (readLink(m_settings.linkPath) == m_previousTty)
        ::unlink(m_settings.linkPath.c_str());
}

Result<std::string> PtySim::open()
{
    if (std::optional<std::string> error = openPair())
        return Error{*error};
    if (std::optional<std::string> error = pointLink()) {
        closePair();
        m_previousTty.clear();
        return Error{*error};
    }
    return m_settings.linkPath.empty() ? m_ttyPath : m_settings.linkPath;
}

void PtySim::readHost()
{
    std::uint8_t buffer[4096];
    for (;;) {
        const ssize_t n = ::read(m_master, buffer, sizeof buffer);
        if (n <= 0)
            return; // EAGAIN: nothing more; EIO cannot happen while we hold the slave
        m_stats.hostBytesRead += static_cast<std::uint64_t>(n);
        std::vector<std::uint8_t> delivered;
        m_faults.processHost(std::span(buffer, static_cast<std::size_t>(n)), delivered);
        m_board->receiveHostBytes(delivered);
    }
}

void PtySim::flushBacklog()
{
    while (m_backlogSent < m_backlog.size()) {
        const ssize_t n = ::write(m_master, m_backlog.data() + m_backlogSent, m_backlog.size() - m_backlogSent);
        if (n <= 0)
            break; // the terminal's buffer is full: the host is not reading
        m_backlogSent += static_cast<std::size_t>(n);
        m_stats.bytesWritten += static_cast<std::uint64_t>(n);
    }
    if (m_backlogSent == m_backlog.size()) {
        m_backlog.clear();
        m_backlogSent = 0;
    } else if (m_backlogSent > m_backlog.size() / 2) {
        m_backlog.erase(m_backlog.begin(), m_backlog.begin() + static_cast<std::ptrdiff_t>(m_backlogSent));
        m_backlogSent = 0;
    }
}

void PtySim::discardUnread()
{
    // Unread bytes wait in the slave's input queue, and a host that opens
    // the port later would read them as a burst of stale frames. A real
    // board's USB buffer is small too: drop what nobody read.
    int unread = 0;
    if (::ioctl(m_slave, FIONREAD, &unread) != 0 || unread < kUnreadInputLimit)
        return;
    ::tcflush(m_slave, TCIFLUSH);
    m_stats.bytesDiscardedUnread += static_cast<std::uint64_t>(unread);
    if (!m_discardReported) {
        m_discardReported = true;
        note("nobody is reading " + m_ttyPath + ": discarding unread output");
    }
}

void PtySim::run(const std::atomic<bool> &stop, const std::function<void(const std::string &)> &announce)
{
    using Clock = std::chrono::steady_clock;
    const Clock::time_point start = Clock::now();
    const auto durationUs = static_cast<std::uint64_t>(std::llround(m_settings.durationS * 1e6));
    auto simNow = [&]() {
        const double wallUs = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
        return static_cast<std::uint64_t>(std::llround(wallUs * m_settings.speed));
    };
    bool droppingReported = false;

    while (!stop.load()) {
        std::uint64_t now = simNow();
        const bool last = durationUs > 0 && now >= durationUs;
        if (last)
            now = durationUs;

        for (int i = m_faults.rebootsDue(now); i > 0; --i) {
            m_board->reboot(now);
            note("watchdog reset (--reboot-every)");
        }

        if (m_faults.unplugged(now)) {
            if (m_master >= 0) {
                m_board->powerOff(now);
                removeLink();
                closePair();
                ++m_stats.unplugs;
                note("unplugged for " + std::to_string(m_settings.faults.unplugForS) + " s");
            }
            m_boardBytes.clear();
            m_board->advanceTo(now, m_boardBytes); // the world goes on without the board
        } else {
            if (m_master < 0) {
                if (std::optional<std::string> error = openPair()) {
                    note("cannot open a new pseudo-terminal: " + *error);
                } else {
                    m_board->powerOn(now);
                    if (std::optional<std::string> linkError = pointLink())
                        note(*linkError);
                    const std::string path = m_settings.linkPath.empty() ? m_ttyPath : m_settings.linkPath;
                    note("replugged as " + m_ttyPath);
                    if (announce)
                        announce(path);
                }
            }
            if (m_master >= 0) {
                if (!m_faults.stalled(now))
                    readHost();
                m_boardBytes.clear();
                m_board->advanceTo(now, m_boardBytes);
                m_wireBytes.clear();
                m_faults.process(m_boardBytes, m_wireBytes);
                if (m_backlog.size() - m_backlogSent + m_wireBytes.size() <= m_settings.outputBacklogBytes) {
                    m_backlog.insert(m_backlog.end(), m_wireBytes.begin(), m_wireBytes.end());
                    droppingReported = false;
                } else {
                    // Whole chunks go, so the stream stays frame-aligned.
                    m_stats.bytesDropped += m_wireBytes.size();
                    ++m_stats.chunksDropped;
                    if (!droppingReported) {
                        droppingReported = true;
                        note("host is not reading: dropping output");
                    }
                }
                flushBacklog();
                discardUnread();
            }
        }
        if (last)
            break;

        // Sleep a tick, waking early for host bytes unless stalled (a stall
        // must not spin on readable data it will not read).
        pollfd fd{m_master, static_cast<short>(m_master >= 0 && !m_faults.stalled(now) ? POLLIN : 0), 0};
        ::poll(&fd, m_master >= 0 ? 1 : 0, m_settings.tickMs);
    }
    removeLink();
    closePair();
}

} // namespace reloki::sim
