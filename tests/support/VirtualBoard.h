#pragma once

// A simulated board run in simulated time behind a FakeLink, for device
// tests of what the pipeline and the recorder make of a board's bytes.

#include "FakeLink.h"
#include "HostClock.h"
#include "Pipeline.h"
#include "SimulatedBoard.h"

#include <QByteArray>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace reloki::test {

inline QByteArray bytesOf(const std::vector<std::uint8_t> &bytes)
{
    return QByteArray(reinterpret_cast<const char *>(bytes.data()), static_cast<qsizetype>(bytes.size()));
}

/// A simulated board run in simulated time behind a FakeLink: its bytes go
/// to the pipeline exactly as it sent them, the host's requests come back
/// to it, and the test keeps the whole byte stream to compare with the file.
class VirtualBoard {
public:
    /// Host times: the simulated time after kHostStartUs, or the host's
    /// clock when bytes are delivered (to compare with markers the
    /// pipeline takes at the current host time).
    enum class HostTimes { Simulated, Clock };

    VirtualBoard(Pipeline &pipeline, const sim::ScenarioConfig &scenario, std::uint16_t boardId,
                 HostTimes hostTimes = HostTimes::Simulated)
        : m_board(scenario, boardId), m_hostTimes(hostTimes)
    {
        auto owned = std::make_unique<FakeLink>();
        m_link = owned.get();
        m_slot = pipeline.addBoard(std::move(owned));
    }
    void runFor(double seconds)
    {
        const std::uint64_t until = m_board.simTimeUs() + static_cast<std::uint64_t>(seconds * 1e6);
        std::vector<std::uint8_t> bytes;
        while (m_board.simTimeUs() < until) {
            for (const QByteArray &request : m_link->written)
                m_board.receiveHostBytes(std::span(reinterpret_cast<const std::uint8_t *>(request.constData()),
                                                   static_cast<std::size_t>(request.size())));
            m_link->written.clear();
            bytes.clear();
            m_board.advanceTo(std::min(until, m_board.simTimeUs() + 20'000), bytes);
            if (bytes.empty())
                continue;
            m_stream.append(bytesOf(bytes));
            emit m_link->bytesReceived(bytesOf(bytes), m_hostTimes == HostTimes::Clock
                                                           ? hostTimeUs()
                                                           : kHostStartUs + static_cast<qint64>(m_board.simTimeUs()));
        }
    }
    /// Runs the board for `seconds` unheard, as with its port unplugged:
    /// what it sends is lost, what the host asked waits for it.
    void runUnheard(double seconds)
    {
        std::vector<std::uint8_t> lost;
        m_board.advanceTo(m_board.simTimeUs() + static_cast<std::uint64_t>(seconds * 1e6), lost);
    }
    int slot() const { return m_slot; }
    const QByteArray &stream() const { return m_stream; }
    FakeLink &link() { return *m_link; }

    static constexpr qint64 kHostStartUs = 1'700'000'000'000'000;

private:
    sim::SimulatedBoard m_board;
    HostTimes m_hostTimes;
    FakeLink *m_link = nullptr;
    int m_slot = -1;
    QByteArray m_stream;
};

} // namespace reloki::test
