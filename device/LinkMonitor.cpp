#include "LinkMonitor.h"

#include "Link.h"

namespace reloki {

double NeighbourLinkStats::rateHz() const
{
    const double span = static_cast<double>(lastHostUs - firstHostUs) / 1e6;
    return rpp >= 2 && span > 0.0 ? static_cast<double>(rpp - 1) / span : 0.0;
}

double NeighbourLinkStats::meanRangeM() const { return rangeCount ? rangeSum / static_cast<double>(rangeCount) : 0.0; }

LinkMonitor::LinkMonitor(std::unique_ptr<Link> link, double durationS, const std::atomic<bool> &stopRequested,
                         QObject *parent)
    : QObject(parent), m_session(std::move(link)),
      m_limit(stopRequested, durationS, [this](const QString &) { finish(); })
{
    connect(&m_session, &BoardSession::frameReceived, this, [this](const BoardFrame &frame) { onFrame(frame); });
    connect(&m_session, &BoardSession::stateChanged, this, [this](BoardState state) {
        if (state == BoardState::Incompatible)
            finish();
    });
    m_secondTimer.setInterval(1000);
    connect(&m_secondTimer, &QTimer::timeout, this, [this] { emit second(m_limit.elapsedMs()); });
}

void LinkMonitor::start()
{
    m_limit.start();
    m_session.start();
    m_secondTimer.start();
}

void LinkMonitor::onFrame(const BoardFrame &frame)
{
    const auto *rpp = std::get_if<proto::RppReport>(&frame.frame.message);
    if (!rpp)
        return;
    NeighbourLinkStats &n = m_neighbours[rpp->sourceId];
    if (n.rpp == 0)
        n.firstHostUs = frame.hostTimeUs;
    n.lastHostUs = frame.hostTimeUs;
    ++n.rpp;
    if (rpp->twrOk) {
        n.rangeSum += rpp->rangeM;
        ++n.rangeCount;
    }
    if (rpp->boardStatus == proto::BoardBearingStatus::Ok)
        ++n.bearingOk;
}

void LinkMonitor::finish()
{
    if (m_finished)
        return;
    m_finished = true;
    m_secondTimer.stop();
    m_limit.stop();
    const BoardState finalState = m_session.state();
    m_session.close();
    emit finished(finalState);
}

} // namespace reloki
