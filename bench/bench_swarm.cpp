// The swarm estimator's cost: 16 boards, each reporting 20 RPP estimates a
// second of its neighbours, solved at 5 Hz. One iteration is one second of
// the swarm; its time over one second is the share of a core it needs.
#include "SwarmEstimator.h"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

using namespace reloki;

namespace {

constexpr int kRppPerBoardPerS = 20;
constexpr double kUpdateIntervalS = 0.2;

struct Board {
    Eigen::Vector3d position;
    Eigen::Quaterniond orientation;
};

void swarmSecond(benchmark::State &state)
{
    const int boardCount = static_cast<int>(state.range(0));
    std::mt19937 random(42);
    std::uniform_real_distribution<double> place(-5.0, 5.0);
    std::uniform_real_distribution<double> angle(-180.0, 180.0);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<Board> boards;
    for (int i = 0; i < boardCount; ++i)
        boards.push_back({Eigen::Vector3d(place(random), place(random), 0.3 * place(random)),
                          quaternionFromYawPitchRoll({angle(random), 0.1 * angle(random), 0.1 * angle(random)})});
    SwarmEstimator estimator({.referenceBoardId = 1});
    double timeS = 0.0;
    std::uint64_t observations = 0;
    for (auto _ : state) {
        // Each board's RPPs, heard by every other board in turn.
        const int perUpdate = static_cast<int>(kRppPerBoardPerS * kUpdateIntervalS);
        for (int update = 0; update < static_cast<int>(1.0 / kUpdateIntervalS); ++update) {
            for (int k = 0; k < perUpdate; ++k) {
                for (int observer = 0; observer < boardCount; ++observer) {
                    const int target = (observer + 1 + (k + update * perUpdate) % (boardCount - 1)) % boardCount;
                    SwarmObservation o;
                    o.hostTimeS = timeS + (k + 0.5) * kUpdateIntervalS / perUpdate;
                    o.observerId = static_cast<std::uint16_t>(observer + 1);
                    o.targetId = static_cast<std::uint16_t>(target + 1);
                    const Board &a = boards[static_cast<std::size_t>(observer)];
                    const Board &b = boards[static_cast<std::size_t>(target)];
                    o.positionM = a.orientation.inverse() * (b.position - a.position) +
                                  Eigen::Vector3d(noise(random), noise(random), noise(random));
                    o.covariance = Eigen::Matrix3d::Identity() * 0.05 * 0.05;
                    estimator.add(o);
                    ++observations;
                }
            }
            timeS += kUpdateIntervalS;
            std::vector<SwarmPose> poses = estimator.solve(timeS);
            benchmark::DoNotOptimize(poses);
        }
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(observations));
    state.counters["core_share"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

} // namespace

BENCHMARK(swarmSecond)->Arg(3)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
