// The station's pipeline from bytes to tracked positions (budget: at least
// 500k RPP/s on one core): the reads of a simulated paper-scenario session
// (three boards, --session-minutes, default 10) handed to a fresh Pipeline
// per iteration, as `reloki bench` measures it.
#include "SimulatedSession.h"

#include <QCoreApplication>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace reloki;

namespace {

double g_sessionMinutes = 10.0;

const sim::SimulatedSession &session()
{
    static const sim::SimulatedSession simulated =
        sim::simulateSession(sim::ScenarioConfig{}, g_sessionMinutes * 60.0, 1'750'000'000'000'000);
    return simulated;
}

void BM_PipelineSession(benchmark::State &state)
{
    const sim::SimulatedSession &input = session();
    std::uint64_t samples = 0;
    for (auto _ : state) {
        sim::SimulatedSessionPipeline run(input);
        run.feed(input);
        samples += run.samples;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(samples));
    state.counters["rpp_per_iteration"] = static_cast<double>(input.rppReports);
}

} // namespace

BENCHMARK(BM_PipelineSession)->Unit(benchmark::kMillisecond);

int main(int argc, char **argv)
{
    // --session-minutes=N is this suite's own; the rest are Google Benchmark's.
    std::vector<char *> arguments;
    for (int i = 0; i < argc; ++i) {
        constexpr const char *kMinutes = "--session-minutes=";
        if (std::strncmp(argv[i], kMinutes, std::strlen(kMinutes)) == 0)
            g_sessionMinutes = std::max(0.1, std::atof(argv[i] + std::strlen(kMinutes)));
        else
            arguments.push_back(argv[i]);
    }
    int count = static_cast<int>(arguments.size());
    QCoreApplication app(count, arguments.data());
    benchmark::Initialize(&count, arguments.data());
    if (benchmark::ReportUnrecognizedArguments(count, arguments.data()))
        return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
