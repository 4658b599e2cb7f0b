#pragma once

// The paper scenario's boards live through the station's pipeline with the
// swarm frame on, each a VirtualBoard stepped in simulated time, their
// steps interleaved as the ports' reads are: the poses of every update as
// the pipeline handed them on (to the state, the recording tap and
// swarmUpdated), to compare a recording's replay with.

#include "Pipeline.h"
#include "PipelineRecording.h"
#include "ScenarioConfig.h"
#include "VirtualBoard.h"

#include <QCoreApplication>
#include <QString>

#include <cstdint>
#include <memory>
#include <vector>

namespace reloki::test {

/// Every update's poses of a live run, in the order they came.
struct LiveSwarm {
    std::vector<SwarmPose> poses;
    std::size_t updates = 0;

    explicit LiveSwarm(Pipeline &pipeline)
    {
        QObject::connect(&pipeline, &Pipeline::swarmUpdated, &pipeline, [this](const std::vector<SwarmPose> &update) {
            ++updates;
            poses.insert(poses.end(), update.begin(), update.end());
        });
    }
};

/// The boards of `scenario` (every station board, the static receiver
/// first) on `pipeline`, stepped together.
class LiveBoards {
public:
    LiveBoards(Pipeline &pipeline, const sim::ScenarioConfig &scenario)
    {
        for (std::uint16_t id : scenario.stationBoards())
            m_boards.push_back(std::make_unique<VirtualBoard>(pipeline, scenario, id));
    }
    /// Runs the boards for `seconds` of simulated time in 20 ms steps, every
    /// board a step in turn; `heard` says which boards the station hears
    /// (empty: all), the others run unheard (VirtualBoard::runUnheard).
    void runFor(double seconds, const std::vector<bool> &heard = {})
    {
        const auto steps = static_cast<int>(seconds / kStepS + 0.5);
        for (int step = 0; step < steps; ++step) {
            for (std::size_t n = 0; n < m_boards.size(); ++n) {
                if (heard.empty() || heard[n])
                    m_boards[n]->runFor(kStepS);
                else
                    m_boards[n]->runUnheard(kStepS);
            }
            QCoreApplication::processEvents();
        }
    }
    std::size_t size() const { return m_boards.size(); }

    static constexpr double kStepS = 0.02;

private:
    std::vector<std::unique_ptr<VirtualBoard>> m_boards;
};

/// `seconds` of the paper scenario recorded to `path` through the station's
/// recording path with the swarm frame on; the poses the pipeline handed to
/// the recording. Empty when the file could not be made or closed.
inline std::vector<SwarmPose> recordLiveSwarm(const QString &path, double seconds, const SwarmFeedSettings &settings)
{
    PipelineRecording recording;
    if (recording.start(path, {}))
        return {};
    recording.pipeline().setSwarm(settings);
    LiveSwarm live(recording.pipeline());
    LiveBoards boards(recording.pipeline(), sim::ScenarioConfig{});
    boards.runFor(seconds);
    if (!recording.finish(QStringLiteral("duration")))
        return {};
    return live.poses;
}

} // namespace reloki::test
