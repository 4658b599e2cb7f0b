#include "McapWriter.h"

#include "ByteIo.h"
#include "Crc32.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <tuple>

namespace reloki::mcap {

namespace {

using proto::ByteWriter;
using Bytes = std::vector<std::uint8_t>;

// The specification's compound types: String and Bytes carry a u32 length,
// Map and Array a u32 length in bytes of what follows.
void putString(ByteWriter &out, std::string_view text)
{
    out.u32(static_cast<std::uint32_t>(text.size()));
    out.bytes({reinterpret_cast<const std::uint8_t *>(text.data()), text.size()});
}

/// Appends `opcode`, the u64 content length, then the content.
void appendRecord(Bytes &out, Opcode opcode, const Bytes &content)
{
    ByteWriter writer(out);
    writer.u8(static_cast<std::uint8_t>(opcode));
    writer.u64(content.size());
    writer.bytes(content);
}

Bytes record(Opcode opcode, const Bytes &content)
{
    Bytes out;
    out.reserve(9 + content.size());
    appendRecord(out, opcode, content);
    return out;
}

constexpr std::size_t kRecordPrefixBytes = 9; // opcode + u64 length

} // namespace

Result<std::unique_ptr<McapWriter>> McapWriter::create(const std::string &path, const Options &options,
                                                       const OutputRules &rules)
{
    Result<OutputFile> file = OutputFile::open(path, rules);
    if (!file)
        return Error{file.error()};
    std::unique_ptr<McapWriter> writer(new McapWriter(std::move(file).value(), options));
    writer->writeToFile(kMagic);
    Bytes header;
    ByteWriter out(header);
    putString(out, options.profile);
    putString(out, options.library);
    writer->writeToFile(record(Opcode::Header, header));
    return writer;
}

McapWriter::McapWriter(OutputFile file, const Options &options) : m_file(std::move(file)), m_options(options)
{
    m_options.chunkBytes = std::max<std::size_t>(m_options.chunkBytes, 1);
}

McapWriter::~McapWriter() = default;

void McapWriter::writeToFile(std::span<const std::uint8_t> bytes)
{
    if (bytes.empty())
        return;
    if (m_file)
        m_file->write(std::string_view(reinterpret_cast<const char *>(bytes.data()), bytes.size()));
    // The data section's CRC covers everything from the leading magic up to DataEnd.
    if (!m_dataSectionDone)
        m_dataCrc = proto::crc32(bytes, m_dataCrc);
    m_offset += bytes.size();
}

std::uint16_t McapWriter::addSchema(std::string_view name, std::string_view encoding, std::string_view data)
{
    const auto id = static_cast<std::uint16_t>(m_schemaRecords.size() + 1);
    Bytes content;
    ByteWriter out(content);
    out.u16(id);
    putString(out, name);
    putString(out, encoding);
    putString(out, data); // Bytes: the same u32 length prefix
    Bytes bytes = record(Opcode::Schema, content);
    // Outside any chunk so that a stream reader meets it before a message.
    flushChunk();
    writeToFile(bytes);
    m_schemaRecords.push_back(std::move(bytes));
    return id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schemaId, std::string_view topic, std::string_view messageEncoding,
                                     const std::map<std::string, std::string> &metadata)
{
    const auto id = static_cast<std::uint16_t>(m_channelRecords.size());
    Bytes entries;
    ByteWriter entryOut(entries);
    for (const auto &[key, value] : metadata) {
        putString(entryOut, key);
        putString(entryOut, value);
    }
    Bytes content;
    ByteWriter out(content);
    out.u16(id);
    out.u16(schemaId);
    putString(out, topic);
    putString(out, messageEncoding);
    out.u32(static_cast<std::uint32_t>(entries.size()));
    out.bytes(entries);
    Bytes bytes = record(Opcode::Channel, content);
    flushChunk();
    writeToFile(bytes);
    m_channelRecords.push_back(std::move(bytes));
    m_channelMessageCounts[id] = 0;
    return id;
}

void McapWriter::writeMessage(std::uint16_t channelId, std::uint32_t sequence, std::uint64_t logTimeNs,
                              std::uint64_t publishTimeNs, std::string_view data)
{
    writeMessage(channelId, sequence, logTimeNs, publishTimeNs,
                 std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t *>(data.data()), data.size()));
}

void McapWriter::writeMessage(std::uint16_t channelId, std::uint32_t sequence, std::uint64_t logTimeNs,
                              std::uint64_t publishTimeNs, std::span<const std::uint8_t> data)
{
    if (m_chunkRecords.empty()) {
        m_chunkStartNs = logTimeNs;
        m_chunkEndNs = logTimeNs;
    }
    m_chunkStartNs = std::min(m_chunkStartNs, logTimeNs);
    m_chunkEndNs = std::max(m_chunkEndNs, logTimeNs);
    if (m_messageCount == 0) {
        m_startTimeNs = logTimeNs;
        m_endTimeNs = logTimeNs;
    }
    m_startTimeNs = std::min(m_startTimeNs, logTimeNs);
    m_endTimeNs = std::max(m_endTimeNs, logTimeNs);
    ++m_messageCount;
    ++m_channelMessageCounts[channelId];

    // Message index offsets count from the start of the chunk's records.
    m_chunkMessageIndex[channelId].emplace_back(logTimeNs, m_chunkRecords.size());
    ByteWriter out(m_chunkRecords);
    out.u8(static_cast<std::uint8_t>(Opcode::Message));
    out.u64(2 + 4 + 8 + 8 + data.size());
    out.u16(channelId);
    out.u32(sequence);
    out.u64(logTimeNs);
    out.u64(publishTimeNs);
    out.bytes(data);
    if (m_chunkRecords.size() >= m_options.chunkBytes)
        flushChunk();
}

void McapWriter::flushChunk()
{
    if (m_chunkRecords.empty())
        return;
    ChunkIndexEntry index;
    index.startTimeNs = m_chunkStartNs;
    index.endTimeNs = m_chunkEndNs;
    index.chunkOffset = m_offset;
    index.recordsSize = m_chunkRecords.size();

    Bytes head;
    ByteWriter out(head);
    constexpr std::string_view kNoCompression;
    const std::uint64_t contentLength = 8 + 8 + 8 + 4 + 4 + kNoCompression.size() + 8 + m_chunkRecords.size();
    out.u8(static_cast<std::uint8_t>(Opcode::Chunk));
    out.u64(contentLength);
    out.u64(m_chunkStartNs);
    out.u64(m_chunkEndNs);
    out.u64(m_chunkRecords.size());        // uncompressed_size
    out.u32(proto::crc32(m_chunkRecords)); // uncompressed_crc
    putString(out, kNoCompression);
    out.u64(m_chunkRecords.size()); // records, u64 length-prefixed
    writeToFile(head);
    writeToFile(m_chunkRecords);
    index.chunkLength = kRecordPrefixBytes + contentLength;

    const std::uint64_t indexesStart = m_offset;
    for (const auto &[channelId, entries] : m_chunkMessageIndex) {
        Bytes content;
        ByteWriter indexOut(content);
        indexOut.u16(channelId);
        indexOut.u32(static_cast<std::uint32_t>(entries.size() * 16));
        for (const auto &[timeNs, offset] : entries) {
            indexOut.u64(timeNs);
            indexOut.u64(offset);
        }
        index.messageIndexOffsets.emplace_back(channelId, m_offset);
        const Bytes bytes = record(Opcode::MessageIndex, content);
        writeToFile(bytes);
    }
    index.messageIndexLength = m_offset - indexesStart;
    m_chunkIndexes.push_back(std::move(index));

    m_chunkRecords.clear();
    m_chunkMessageIndex.clear();
}

std::optional<Error> McapWriter::close()
{
    if (m_closed)
        return std::nullopt;
    m_closed = true;
    flushChunk();
    m_dataSectionDone = true;

    Bytes dataEnd;
    ByteWriter(dataEnd).u32(m_dataCrc);
    writeToFile(record(Opcode::DataEnd, dataEnd));

    // The summary: one group per record type, each found through a
    // Summary Offset record.
    const std::uint64_t summaryStart = m_offset;
    Bytes summary;
    std::vector<std::tuple<Opcode, std::uint64_t, std::uint64_t>> groups;
    const auto beginGroup = [&] { return summaryStart + summary.size(); };
    const auto endGroup = [&](Opcode opcode, std::uint64_t start) {
        if (summaryStart + summary.size() > start)
            groups.emplace_back(opcode, start, summaryStart + summary.size() - start);
    };

    std::uint64_t start = beginGroup();
    for (const Bytes &schema : m_schemaRecords)
        summary.insert(summary.end(), schema.begin(), schema.end());
    endGroup(Opcode::Schema, start);

    start = beginGroup();
    for (const Bytes &channel : m_channelRecords)
        summary.insert(summary.end(), channel.begin(), channel.end());
    endGroup(Opcode::Channel, start);

    start = beginGroup();
    {
        Bytes counts;
        ByteWriter countOut(counts);
        for (const auto &[channelId, count] : m_channelMessageCounts) {
            countOut.u16(channelId);
            countOut.u64(count);
        }
        Bytes content;
        ByteWriter out(content);
        out.u64(m_messageCount);
        out.u16(static_cast<std::uint16_t>(m_schemaRecords.size()));
        out.u32(static_cast<std::uint32_t>(m_channelRecords.size()));
        out.u32(0); // attachments
        out.u32(0); // metadata
        out.u32(static_cast<std::uint32_t>(m_chunkIndexes.size()));
        out.u64(m_startTimeNs);
        out.u64(m_endTimeNs);
        out.u32(static_cast<std::uint32_t>(counts.size()));
        out.bytes(counts);
        appendRecord(summary, Opcode::Statistics, content);
    }
    endGroup(Opcode::Statistics, start);

    start = beginGroup();
    for (const ChunkIndexEntry &index : m_chunkIndexes) {
        Bytes content;
        ByteWriter out(content);
        out.u64(index.startTimeNs);
        out.u64(index.endTimeNs);
        out.u64(index.chunkOffset);
        out.u64(index.chunkLength);
        out.u32(static_cast<std::uint32_t>(index.messageIndexOffsets.size() * 10));
        for (const auto &[channelId, offset] : index.messageIndexOffsets) {
            out.u16(channelId);
            out.u64(offset);
        }
        out.u64(index.messageIndexLength);
        putString(out, "");
        out.u64(index.recordsSize); // compressed_size: stored as is
        out.u64(index.recordsSize); // uncompressed_size
        appendRecord(summary, Opcode::ChunkIndex, content);
    }
    endGroup(Opcode::ChunkIndex, start);

    const std::uint64_t summaryOffsetStart = summaryStart + summary.size();
    for (const auto &[opcode, groupStart, groupLength] : groups) {
        Bytes content;
        ByteWriter out(content);
        out.u8(static_cast<std::uint8_t>(opcode));
        out.u64(groupStart);
        out.u64(groupLength);
        appendRecord(summary, Opcode::SummaryOffset, content);
    }

    // The summary CRC runs from the summary's start through the footer's
    // summary_offset_start field.
    Bytes footer;
    ByteWriter footerOut(footer);
    footerOut.u8(static_cast<std::uint8_t>(Opcode::Footer));
    footerOut.u64(8 + 8 + 4);
    footerOut.u64(summaryStart);
    footerOut.u64(summaryOffsetStart);
    std::uint32_t summaryCrc = proto::crc32(summary);
    summaryCrc = proto::crc32(footer, summaryCrc);
    footerOut.u32(summaryCrc);

    writeToFile(summary);
    writeToFile(footer);
    writeToFile(kMagic);

    std::optional<Error> committed = m_file->commit();
    m_file.reset();
    return committed;
}

} // namespace reloki::mcap
