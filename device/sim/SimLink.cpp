#include "SimLink.h"

#include <QLoggingCategory>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace reloki::sim {

namespace {

Q_LOGGING_CATEGORY(lcSim, "reloki.sim")

qint64 hostTimeUs()
{
    using namespace std::chrono;
    return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

std::uint16_t chooseBoard(const SimLinkSettings &settings)
{
    return settings.boardId != 0 ? settings.boardId : settings.scenario.defaultBoard();
}

} // namespace

SimLink::SimLink(const SimLinkSettings &settings, QObject *parent)
    : Link(parent), m_settings(settings),
      m_board(std::make_unique<SimulatedBoard>(settings.scenario, chooseBoard(settings))),
      m_faults(settings.faults, settings.scenario.seed ^ chooseBoard(settings))
{
    if (!(m_settings.speed > 0.0))
        m_settings.speed = 1.0;
    m_timer.setTimerType(Qt::PreciseTimer);
    m_timer.setInterval(std::max(1, m_settings.tickMs));
    connect(&m_timer, &QTimer::timeout, this, &SimLink::tick);
}

SimLink::~SimLink() = default;

std::uint64_t SimLink::simTimeUs() const
{
    if (m_settings.steppedFromHostUs)
        return m_steppedUs;
    if (!m_clock.isValid())
        return 0;
    return static_cast<std::uint64_t>(
        std::llround(static_cast<double>(m_clock.nsecsElapsed()) / 1000.0 * m_settings.speed));
}

QString SimLink::description() const
{
    return QStringLiteral("simulated board %1 (%2, seed %3)")
        .arg(m_board->boardId())
        .arg(QString::fromUtf8(scenarioName(m_settings.scenario.kind)))
        .arg(m_settings.scenario.seed);
}

void SimLink::open()
{
    if (m_open || m_opening)
        return;
    // The board is plugged in when the link is first opened.
    if (!m_clock.isValid())
        m_clock.start();
    // Asynchronous like a real port: opened() or errorOccurred() follows.
    m_opening = true;
    QTimer::singleShot(0, this, &SimLink::finishOpen);
}

void SimLink::finishOpen()
{
    m_opening = false;
    advance(); // catch up: what the board sent while closed is lost
    const std::uint64_t now = simTimeUs();
    if (m_faults.unplugged(now)) {
        emit errorOccurred(QStringLiteral("cannot open %1: unplugged (back in %2 s)")
                               .arg(description())
                               .arg(static_cast<double>(m_faults.replugAtUs(now) - now) / 1e6, 0, 'f', 1));
        return;
    }
    if (!m_board->poweredOn())
        m_board->powerOn(now);
    m_open = true;
    m_backlogReported = false;
    m_stallBacklog.clear();
    if (!m_settings.steppedFromHostUs)
        m_timer.start();
    emit opened();
}

void SimLink::close()
{
    m_opening = false;
    if (!m_open)
        return;
    m_timer.stop();
    m_open = false;
    m_stallBacklog.clear();
    emit closed();
}

bool SimLink::write(const QByteArray &bytes)
{
    if (!m_open)
        return false;
    if (m_faults.stalled(simTimeUs()) || !m_stallBacklog.isEmpty()) {
        if (m_stallBacklog.size() + bytes.size() > m_settings.writeBacklogBytes) {
            if (!m_backlogReported) {
                m_backlogReported = true;
                qCWarning(lcSim) << description() << "is not reading: write backlog full";
            }
            return false;
        }
        m_stallBacklog.append(bytes);
        return true;
    }
    deliverToBoard(bytes);
    return true;
}

void SimLink::deliverToBoard(const QByteArray &bytes)
{
    std::vector<std::uint8_t> delivered;
    m_faults.processHost(
        std::span(reinterpret_cast<const std::uint8_t *>(bytes.constData()), static_cast<std::size_t>(bytes.size())),
        delivered);
    m_board->receiveHostBytes(delivered);
}

QByteArray SimLink::advance()
{
    const std::uint64_t now = simTimeUs();
    for (int i = m_faults.rebootsDue(now); i > 0; --i)
        m_board->reboot(now);

    if (m_faults.unplugged(now)) {
        if (m_board->poweredOn())
            m_board->powerOff(now);
        m_boardBytes.clear();
        m_board->advanceTo(now, m_boardBytes);
        return {};
    }
    if (!m_board->poweredOn())
        m_board->powerOn(now); // replugged while nobody had the port open

    m_boardBytes.clear();
    m_board->advanceTo(now, m_boardBytes);
    if (m_open && !m_stallBacklog.isEmpty() && !m_faults.stalled(now)) {
        deliverToBoard(std::exchange(m_stallBacklog, {}));
        m_board->advanceTo(now, m_boardBytes);
    }
    if (!m_open)
        return {};
    m_wireBytes.clear();
    m_faults.process(m_boardBytes, m_wireBytes);
    return QByteArray(reinterpret_cast<const char *>(m_wireBytes.data()), static_cast<qsizetype>(m_wireBytes.size()));
}

void SimLink::tick()
{
    const QByteArray bytes = advance();
    if (m_open && m_faults.unplugged(simTimeUs())) {
        m_timer.stop();
        m_open = false;
        emit errorOccurred(QStringLiteral("%1 unplugged").arg(description()));
        return;
    }
    if (!bytes.isEmpty())
        emit bytesReceived(bytes, m_settings.steppedFromHostUs
                                      ? *m_settings.steppedFromHostUs + static_cast<qint64>(simTimeUs())
                                      : hostTimeUs());
}

void SimLink::advanceTo(std::uint64_t simTimeUs)
{
    Q_ASSERT(m_settings.steppedFromHostUs);
    m_steppedUs = std::max(m_steppedUs, simTimeUs);
    tick();
}

} // namespace reloki::sim
