// Frame decoding throughput (budget: at least 1M frames/s on one core).
#include "Frame.h"
#include "FrameDecoder.h"

#include <benchmark/benchmark.h>

#include <random>

using namespace reloki::proto;

namespace {

// A stream of realistic shape: mostly RPP reports, a health frame a second
// (one per 20 RPPs) and the occasional log line.
std::vector<std::uint8_t> makeStream(std::size_t frames)
{
    std::mt19937 rng(1);
    std::vector<std::uint8_t> bytes;
    std::uint64_t time = 0;
    for (std::size_t i = 0; i < frames; ++i) {
        time += 46'000;
        const auto seq = static_cast<std::uint16_t>(i);
        if (i % 20 == 19) {
            encodeFrame(Health{static_cast<std::uint32_t>(i / 20), 1000, 1, 2, 3, 4, 50, 0}, seq, time, bytes);
        } else if (i % 97 == 0) {
            encodeFrame(LogLine{Severity::Info, "TWR retry from 2"}, seq, time, bytes);
        } else {
            RppReport r;
            r.sourceId = static_cast<std::uint16_t>(1 + rng() % 2);
            r.rppSeq = seq;
            r.twrOk = true;
            r.rangeM = 2.5f;
            for (auto &a : r.antennas) {
                a.i = static_cast<std::int16_t>(rng() % 8000);
                a.q = static_cast<std::int16_t>(rng() % 8000);
                a.sfdAngleRad = 0.1f;
            }
            encodeFrame(r, seq, time, bytes);
        }
    }
    return bytes;
}

void decode(benchmark::State &state, std::size_t chunk)
{
    const std::size_t frames = 20'000;
    const std::vector<std::uint8_t> stream = makeStream(frames);
    std::size_t decoded = 0;
    for (auto _ : state) {
        FrameDecoder decoder;
        for (std::size_t pos = 0; pos < stream.size(); pos += chunk)
            decoder.feed(std::span(stream).subspan(pos, std::min(chunk, stream.size() - pos)),
                         [&](DecodedFrame &&frame) {
                             benchmark::DoNotOptimize(frame);
                             ++decoded;
                         });
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(decoded));
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
}

// 4 KiB is what a serial read returns under load; 64 bytes is a slow trickle.
void BM_DecodeFrames4KiBReads(benchmark::State &state) { decode(state, 4096); }
void BM_DecodeFrames64ByteReads(benchmark::State &state) { decode(state, 64); }

} // namespace

BENCHMARK(BM_DecodeFrames4KiBReads);
BENCHMARK(BM_DecodeFrames64ByteReads);

BENCHMARK_MAIN();
