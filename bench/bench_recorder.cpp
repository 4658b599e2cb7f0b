// Recording throughput (budget: at least 100k frames/s): frames handed to
// the Recorder as the pipeline hands them, written to a real SQLite file in
// a temporary folder, timed from the first frame to the file closed.
#include "BoardEstimator.h"
#include "Frame.h"
#include "Recorder.h"

#include <QCoreApplication>
#include <QFile>
#include <QTemporaryDir>

#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <random>
#include <vector>

using namespace reloki;

namespace {

constexpr qint64 kStartUs = 1'750'000'000'000'000;

struct Input {
    BoardFrame frame;
    std::optional<NeighbourSample> sample;
};

proto::DecodedFrame decoded(proto::Message message, std::size_t index, std::uint64_t deviceUs)
{
    proto::DecodedFrame frame;
    frame.type = static_cast<std::uint8_t>(proto::messageType(message));
    frame.seq = static_cast<std::uint16_t>(index);
    frame.deviceTimeUs = deviceUs;
    frame.message = std::move(message);
    return frame;
}

// The shape of a live stream: RPP reports with the station's sample, a
// health frame per 20 RPPs and the occasional log line.
std::vector<Input> rppStream(std::size_t frames)
{
    std::mt19937 rng(1);
    const BoardEstimator estimator;
    std::vector<Input> inputs;
    inputs.reserve(frames);
    for (std::size_t i = 0; i < frames; ++i) {
        const std::uint64_t deviceUs = 46'000 * i;
        const qint64 hostUs = kStartUs + static_cast<qint64>(deviceUs);
        if (i % 20 == 19) {
            inputs.push_back(
                {{hostUs,
                  decoded(proto::Health{static_cast<std::uint32_t>(i / 20), 1000, 1, 2, 3, 4, 50, 0}, i, deviceUs)},
                 std::nullopt});
        } else if (i % 97 == 0) {
            inputs.push_back({{hostUs, decoded(proto::LogLine{proto::Severity::Info, "TWR retry from 2"}, i, deviceUs)},
                              std::nullopt});
        } else {
            proto::RppReport r;
            r.sourceId = static_cast<std::uint16_t>(1 + rng() % 2);
            r.rppSeq = static_cast<std::uint16_t>(i);
            r.twrOk = true;
            r.rangeM = 2.5f;
            for (auto &a : r.antennas) {
                a.i = static_cast<std::int16_t>(rng() % 8000);
                a.q = static_cast<std::int16_t>(rng() % 8000);
                a.sfdAngleRad = 0.1f;
                a.firstPathPowerDbm = -80.0f;
                a.rxPowerDbm = -78.0f;
            }
            r.boardStatus = proto::BoardBearingStatus::Ok;
            r.boardMask = 0x3F;
            NeighbourSample sample = estimator.estimate(r, hostUs, deviceUs);
            inputs.push_back({{hostUs, decoded(r, i, deviceUs)}, sample});
        }
    }
    return inputs;
}

// Frames alone (health and log lines): the frames table only.
std::vector<Input> rawStream(std::size_t frames)
{
    std::vector<Input> inputs;
    inputs.reserve(frames);
    for (std::size_t i = 0; i < frames; ++i) {
        const std::uint64_t deviceUs = 50'000 * i;
        inputs.push_back({{kStartUs + static_cast<qint64>(deviceUs),
                           decoded(proto::Health{static_cast<std::uint32_t>(i), 1000, 1, 2, 3, 4, 50, 0}, i, deviceUs)},
                          std::nullopt});
    }
    return inputs;
}

// CPU seconds of the whole process (the producer and the recorder thread):
// on a loaded machine wall time says more about the load than the code.
double processCpuS()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    auto seconds = [](const timeval &t) {
        return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) / 1e6;
    };
    return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

void record(benchmark::State &state, const std::vector<Input> &inputs)
{
    QTemporaryDir folder;
    std::size_t written = 0;
    qint64 bytes = 0;
    int run = 0;
    const double cpuStart = processCpuS();
    for (auto _ : state) {
        const QString path = folder.filePath(QStringLiteral("bench-%1.db").arg(run++));
        Recorder recorder;
        if (const std::optional<QString> problem = recorder.start(path)) {
            state.SkipWithError(problem->toStdString().c_str());
            return;
        }
        for (const Input &input : inputs)
            recorder.recordFrame(0, input.frame, input.sample ? &*input.sample : nullptr);
        if (!recorder.stop()) {
            state.SkipWithError("the recording did not close cleanly");
            return;
        }
        written += recorder.stats().framesWritten;
        bytes += recorder.stats().bytesOnDisk;
        QFile::remove(path);
    }
    const double cpuS = processCpuS() - cpuStart;
    state.SetItemsProcessed(static_cast<std::int64_t>(written));
    state.counters["frames_per_cpu_s"] = cpuS > 0.0 ? static_cast<double>(written) / cpuS : 0.0;
    state.counters["bytes_per_frame"] = written ? static_cast<double>(bytes) / static_cast<double>(written) : 0.0;
}

void BM_RecordRppStream(benchmark::State &state) { record(state, rppStream(static_cast<std::size_t>(state.range(0)))); }

void BM_RecordFramesOnly(benchmark::State &state)
{
    record(state, rawStream(static_cast<std::size_t>(state.range(0))));
}

} // namespace

// The writing happens on the recorder's thread: wall time is what counts.
// 50k frames for the figures; the smoke test runs the short stream.
BENCHMARK(BM_RecordRppStream)->Arg(2'000)->Arg(50'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RecordFramesOnly)->Arg(2'000)->Arg(50'000)->Unit(benchmark::kMillisecond)->UseRealTime();

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv); // Qt Sql finds its driver plugin through it
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
