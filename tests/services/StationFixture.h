#pragma once

// A station without a window: the state, the pipeline host and its
// services, over in-process simulated boards (SimLink), as the window
// composes them.

#include "HostClock.h"
#include "PipelineHost.h"
#include "SimLink.h"
#include "StationState.h"
#include "WaitFor.h"

#include <cstdint>
#include <initializer_list>

namespace reloki::test {

/// How long a simulated board may take to connect or answer.
constexpr int kBoardTimeoutMs = 20000;

struct ServicesStation {
    StationState state;
    PipelineHost host{state};

    explicit ServicesStation(std::initializer_list<std::uint16_t> boardIds = {3})
    {
        for (const std::uint16_t id : boardIds) {
            sim::SimLinkSettings settings;
            settings.boardId = id;
            host.addSimulatedBoard(settings);
        }
    }
    ~ServicesStation() { host.shutdown(); }

    /// Every board connected and identified.
    bool connected(int boards = 1) const
    {
        int up = 0;
        for (const BoardView &board : state.snapshot(hostTimeUs(), 0).boards)
            up += board.state == BoardState::Connected && board.info ? 1 : 0;
        return up == boards;
    }
    bool waitConnected(int boards = 1)
    {
        return waitFor([this, boards] { return connected(boards); }, kBoardTimeoutMs);
    }
};

} // namespace reloki::test
