#pragma once

// The whole station window on a state and pipeline of its own, with the
// paper's three simulated boards (3, 1 and 2) and the placeholder scene:
// for tests of the window on Qt's offscreen platform.

#include "MainWindow.h"
#include "PipelineHost.h"
#include "SimLink.h"
#include "StationState.h"

#include <memory>

namespace reloki::test {

struct PaperStation {
    StationState state;
    PipelineHost pipeline{state};
    std::unique_ptr<MainWindow> window;

    PaperStation()
    {
        sim::SimLinkSettings settings;
        for (std::uint16_t id : {3, 1, 2}) {
            settings.boardId = id;
            pipeline.addSimulatedBoard(settings);
        }
        window = std::make_unique<MainWindow>(StationOptions{}, state, pipeline, SceneBackend::Placeholder);
    }
    ~PaperStation()
    {
        window.reset();
        pipeline.shutdown();
    }
};

} // namespace reloki::test
