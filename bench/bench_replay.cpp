// Replay of a recorded session (budgets: a one-hour paper-scenario session
// as fast as possible at 500x real time or more; a seek anywhere under
// 100 ms), and the pipeline alone from bytes to tracked positions (budget:
// at least 500k RPP/s): the same session's reads simulated in memory and
// handed to a fresh Pipeline per iteration, as `reloki bench` measures it. The recording is the paper scenario's three
// boards simulated for
// --session-minutes (default 60) and written in the recorder's layout by
// tests/support/SessionFixture.h, once per run.
#include "Pipeline.h"
#include "ReplayLink.h"
#include "SessionFixture.h"
#include "SimulatedSession.h"
#include "StationState.h"

#include <QCoreApplication>
#include <QEventLoop>
#include <QTemporaryDir>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

using namespace reloki;

namespace {

double g_sessionMinutes = 60.0;

const QString &sessionPath()
{
    static QTemporaryDir dir;
    static const QString path = [] {
        const QString file = dir.filePath(QStringLiteral("paper-session.db"));
        test::SessionFixtureOptions options;
        options.durationS = g_sessionMinutes * 60.0;
        std::fprintf(stderr, "writing a %g-minute paper-scenario session...\n", g_sessionMinutes);
        const std::string error = test::writeSessionFixture(file, options);
        if (!error.empty())
            std::fprintf(stderr, "cannot write the session: %s\n", error.c_str());
        return file;
    }();
    return path;
}

// A replay of every recorded board through the live pipeline.
struct PipelineReplay {
    PipelineReplay()
    {
        Result<std::unique_ptr<ReplayClock>> opened = ReplayClock::open(sessionPath());
        if (!opened) {
            std::fprintf(stderr, "%s\n", opened.error().c_str());
            return;
        }
        clock = std::move(opened).value();
        for (const SessionBoard &board : clock->boards()) {
            std::unique_ptr<ReplayLink> link = clock->createLink(board.slot);
            links.push_back(link.get());
            pipeline.addBoard(std::move(link));
        }
        QObject::connect(&pipeline, &Pipeline::sampleAdded, [this](const NeighbourSample &) { ++samples; });
        while (!std::all_of(links.begin(), links.end(), [](const ReplayLink *link) { return link->isOpen(); }))
            QCoreApplication::processEvents();
    }
    ~PipelineReplay() { pipeline.closeAll(); }

    std::unique_ptr<ReplayClock> clock;
    std::vector<ReplayLink *> links;
    StationState state;
    Pipeline pipeline{state};
    std::int64_t samples = 0;
};

void BM_ReplaySessionAsFastAsPossible(benchmark::State &state)
{
    sessionPath();
    double recordedS = 0.0;
    double wallS = 0.0;
    std::int64_t frames = 0;
    for (auto _ : state) {
        const auto started = std::chrono::steady_clock::now();
        PipelineReplay replay;
        if (!replay.clock) {
            state.SkipWithError("cannot open the session");
            return;
        }
        QEventLoop loop;
        QObject::connect(replay.clock.get(), &ReplayClock::finished, &loop, &QEventLoop::quit);
        replay.clock->setAsFastAsPossible(true);
        replay.clock->play();
        loop.exec();
        wallS += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        recordedS += static_cast<double>(replay.clock->durationUs()) / 1e6;
        frames += static_cast<std::int64_t>(replay.clock->framesDelivered());
        benchmark::DoNotOptimize(replay.samples);
    }
    state.SetItemsProcessed(frames);
    state.counters["x_real_time"] = wallS > 0 ? recordedS / wallS : 0.0;
    state.counters["session_s"] = recordedS / static_cast<double>(state.iterations());
}

// The reading alone: every frame in chunks, as the clock reads them.
void BM_ReadSessionFrames(benchmark::State &state)
{
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(sessionPath());
    if (!reader) {
        state.SkipWithError(reader.error().c_str());
        return;
    }
    std::int64_t frames = 0;
    for (auto _ : state) {
        FramePosition after = FramePosition::before(0);
        while (true) {
            Result<std::vector<SessionFrame>> chunk = (*reader)->readFrames(after, ReplayClock::kReadChunk);
            if (!chunk || chunk->empty())
                break;
            frames += static_cast<std::int64_t>(chunk->size());
            after = chunk->back().position();
        }
    }
    state.SetItemsProcessed(frames);
}

// A seek to a random time, then a step to the next RPP report: the frames
// read from the new position, each board's state restored, the first
// report estimated.
void BM_SeekAnywhereAndStep(benchmark::State &state)
{
    PipelineReplay replay;
    if (!replay.clock) {
        state.SkipWithError("cannot open the session");
        return;
    }
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<qint64> when(replay.clock->startUs(), replay.clock->endUs());
    for (auto _ : state) {
        replay.clock->seek(when(rng));
        replay.clock->stepRpp();
        benchmark::DoNotOptimize(replay.samples);
    }
    state.counters["session_s"] = static_cast<double>(replay.clock->durationUs()) / 1e6;
}

// The indexed look-up alone: the first frame at or after a random time.
void BM_SeekReader(benchmark::State &state)
{
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(sessionPath());
    if (!reader) {
        state.SkipWithError(reader.error().c_str());
        return;
    }
    const auto range = (*reader)->frameTimeRange();
    if (!range || !*range) {
        state.SkipWithError("no frames");
        return;
    }
    std::mt19937_64 rng(11);
    std::uniform_int_distribution<qint64> when((*range)->first, (*range)->second);
    for (auto _ : state)
        benchmark::DoNotOptimize((*reader)->readFrames(FramePosition::before(when(rng)), 1));
}

const sim::SimulatedSession &simulatedSession()
{
    static const sim::SimulatedSession simulated =
        sim::simulateSession(sim::ScenarioConfig{}, g_sessionMinutes * 60.0, 1'750'000'000'000'000);
    return simulated;
}

void BM_PipelineSession(benchmark::State &state)
{
    const sim::SimulatedSession &input = simulatedSession();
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
BENCHMARK(BM_ReplaySessionAsFastAsPossible)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadSessionFrames)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SeekAnywhereAndStep)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SeekReader)->Unit(benchmark::kMicrosecond);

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
