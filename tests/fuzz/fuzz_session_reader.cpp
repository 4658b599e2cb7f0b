// The session recording reader (device/SessionReader): the fuzzer's bytes
// written to a file and opened as `reloki info`, `export` and `replay` open
// one, then read the way they read it: the summary, frames in chunks (each
// frame's bytes through the decoder, as a replay does), the rows of every
// table and the integrity check. Visitors stop early so that a large input
// stays fast; an error must name the file.
#include "FrameDecoder.h"
#include "FuzzSessionFile.h"
#include "SessionReader.h"

#include <QString>

#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <cstdlib>
#include <limits>
#include <memory>
#include <optional>
#include <span>

namespace {

constexpr int kRowsRead = 200;
constexpr int kFrameChunk = 64;

void require(bool condition)
{
    if (!condition)
        std::abort();
}

QString g_path;

void requireNamesFile(const std::string &error) { require(error.find(g_path.toStdString()) != std::string::npos); }

void readAll(reloki::SessionReader &reader)
{
    if (const auto summary = reader.summary(); !summary)
        requireNamesFile(summary.error());
    (void)reader.frameTimeRange();

    reloki::FramePosition after = reloki::FramePosition::before(std::numeric_limits<qint64>::min());
    reloki::proto::FrameDecoder decoder;
    for (int chunk = 0; chunk < 3; ++chunk) {
        const auto frames = reader.readFrames(after, kFrameChunk, chunk == 1 ? std::optional<int>(0) : std::nullopt);
        if (!frames) {
            requireNamesFile(frames.error());
            break;
        }
        for (const reloki::SessionFrame &frame : *frames) {
            decoder.feed(std::span(reinterpret_cast<const std::uint8_t *>(frame.bytes.constData()),
                                   static_cast<std::size_t>(frame.bytes.size())),
                         [](reloki::proto::DecodedFrame &&) {});
            after = std::max(after, frame.position());
        }
        if (frames->empty())
            break;
    }
    (void)reader.framesOfTypes({1, 0x13});

    int rows = 0;
    auto some = [&rows](const auto &) { return ++rows < kRowsRead; };
    if (const auto error = reader.forEachEstimate(some))
        requireNamesFile(error->message);
    rows = 0;
    if (const auto error = reader.forEachMeasurement(some))
        requireNamesFile(error->message);
    rows = 0;
    if (const auto error = reader.forEachMarker(some))
        requireNamesFile(error->message);
    (void)reader.checkIntegrity();
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    reloki::fuzz::initializeSessionFile(argc, argv);
    g_path = reloki::fuzz::sessionFilePath();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    reloki::fuzz::writeSessionFile(data, size);
    reloki::Result<std::unique_ptr<reloki::SessionReader>> reader = reloki::SessionReader::open(g_path);
    if (!reader) {
        requireNamesFile(reader.error());
        return 0;
    }
    readAll(**reader);
    return 0;
}
