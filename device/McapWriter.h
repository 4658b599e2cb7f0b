#pragma once

// A writer of MCAP files (the MCAP format specification, major version 0):
// records stream to the file as they come, messages in uncompressed chunks
// each followed by its message indexes, and close() writes the summary
// (schemas, channels, statistics, chunk indexes), the summary offsets and
// the footer, so indexed readers (Foxglove Studio, PlotJuggler, the mcap
// libraries) seek without a scan. Memory stays bounded by one chunk plus
// one chunk index per chunk. Qt-free.

#include "OutputFile.h"
#include "Result.h"

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace reloki::mcap {

/// The record opcodes of the specification.
enum class Opcode : std::uint8_t {
    Header = 0x01,
    Footer = 0x02,
    Schema = 0x03,
    Channel = 0x04,
    Message = 0x05,
    Chunk = 0x06,
    MessageIndex = 0x07,
    ChunkIndex = 0x08,
    Statistics = 0x0B,
    SummaryOffset = 0x0E,
    DataEnd = 0x0F,
};

/// The eight bytes a file starts and ends with: 0x89 "MCAP0" CR LF.
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

class McapWriter {
public:
    struct Options {
        std::string profile;            ///< Header.profile ("" for none)
        std::string library = "reloki"; ///< Header.library: who wrote the file
        /// A chunk is written once its records reach this many bytes.
        std::size_t chunkBytes = 1u << 20;
    };

    /// Opens `path` as an OutputFile under `rules` and writes the magic and
    /// the Header. The file appears under its name only once close()
    /// succeeds (a device or FIFO named as the output is written into).
    static Result<std::unique_ptr<McapWriter>> create(const std::string &path, const Options &options,
                                                      const OutputRules &rules = {});
    /// Without a successful close(), nothing is put in place.
    ~McapWriter();
    McapWriter(const McapWriter &) = delete;
    McapWriter &operator=(const McapWriter &) = delete;

    /// Schema ids start at 1 (0 means "no schema" in a Channel).
    std::uint16_t addSchema(std::string_view name, std::string_view encoding, std::string_view data);
    /// Channel ids start at 0.
    std::uint16_t addChannel(std::uint16_t schemaId, std::string_view topic, std::string_view messageEncoding,
                             const std::map<std::string, std::string> &metadata = {});

    /// One Message on `channelId`; times in nanoseconds.
    void writeMessage(std::uint16_t channelId, std::uint32_t sequence, std::uint64_t logTimeNs,
                      std::uint64_t publishTimeNs, std::span<const std::uint8_t> data);
    void writeMessage(std::uint16_t channelId, std::uint32_t sequence, std::uint64_t logTimeNs,
                      std::uint64_t publishTimeNs, std::string_view data);

    /// Writes the last chunk, DataEnd, the summary, the footer and the
    /// closing magic. Nullopt on success, else what failed (the file is
    /// then incomplete).
    std::optional<Error> close();

    std::uint64_t messageCount() const { return m_messageCount; }
    /// Bytes written to the file so far.
    std::uint64_t fileOffset() const { return m_offset; }

private:
    struct ChunkIndexEntry {
        std::uint64_t startTimeNs = 0;
        std::uint64_t endTimeNs = 0;
        std::uint64_t chunkOffset = 0;
        std::uint64_t chunkLength = 0;
        std::vector<std::pair<std::uint16_t, std::uint64_t>> messageIndexOffsets;
        std::uint64_t messageIndexLength = 0;
        std::uint64_t recordsSize = 0;
    };

    McapWriter(OutputFile file, const Options &options);
    void writeToFile(std::span<const std::uint8_t> bytes);
    void flushChunk();

    std::optional<OutputFile> m_file; ///< empty once closed
    Options m_options;
    bool m_closed = false;
    bool m_dataSectionDone = false;
    std::uint64_t m_offset = 0;
    std::uint32_t m_dataCrc = 0;

    std::vector<std::vector<std::uint8_t>> m_schemaRecords;  ///< repeated in the summary
    std::vector<std::vector<std::uint8_t>> m_channelRecords; ///< likewise
    std::map<std::uint16_t, std::uint64_t> m_channelMessageCounts;
    std::uint64_t m_messageCount = 0;
    std::uint64_t m_startTimeNs = 0;
    std::uint64_t m_endTimeNs = 0;

    // The open chunk: its records, time range and per-channel message index.
    std::vector<std::uint8_t> m_chunkRecords;
    std::uint64_t m_chunkStartNs = 0;
    std::uint64_t m_chunkEndNs = 0;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> m_chunkMessageIndex;
    std::vector<ChunkIndexEntry> m_chunkIndexes;
};

} // namespace reloki::mcap
