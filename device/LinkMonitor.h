#pragma once

#include "BoardSession.h"
#include "RunLimit.h"

#include <QObject>
#include <QTimer>

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>

namespace reloki {

class Link;

/// What one neighbour's RPP reports on a link amounted to.
struct NeighbourLinkStats {
    std::uint64_t rpp = 0;
    std::uint64_t rangeCount = 0;
    double rangeSum = 0.0;
    std::uint64_t bearingOk = 0;
    qint64 firstHostUs = 0;
    qint64 lastHostUs = 0;

    /// Reports a second between the first and the last (0 below two).
    double rateHz() const;
    /// Mean of the ranges the board measured (0 without any).
    double meanRangeM() const;
};

/// One board watched on its link for `reloki monitor`: it owns the board's
/// session, counts the RPP reports of each neighbour, says once a second
/// how the link is doing and ends once, on a stop request, after the
/// duration or when the board is incompatible.
class LinkMonitor : public QObject {
    Q_OBJECT
public:
    /// `durationS` <= 0: until a stop is requested.
    LinkMonitor(std::unique_ptr<Link> link, double durationS, const std::atomic<bool> &stopRequested,
                QObject *parent = nullptr);

    void start();

    const BoardSession &session() const { return m_session; }
    BoardSession &session() { return m_session; }
    const std::map<std::uint16_t, NeighbourLinkStats> &neighbours() const { return m_neighbours; }
    qint64 elapsedMs() const { return m_limit.elapsedMs(); }
    /// The board sent at least one frame.
    bool heardBoard() const { return m_session.counters().frames > 0; }

signals:
    /// Once a second while watching.
    void second(qint64 elapsedMs);
    /// Once, after the session was closed; `finalState` is the board's state
    /// just before.
    void finished(reloki::BoardState finalState);

private:
    void onFrame(const BoardFrame &frame);
    void finish();

    BoardSession m_session;
    RunLimit m_limit;
    QTimer m_secondTimer;
    std::map<std::uint16_t, NeighbourLinkStats> m_neighbours;
    bool m_finished = false;
};

} // namespace reloki
