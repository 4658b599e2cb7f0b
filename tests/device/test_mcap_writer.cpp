// McapWriter against the record layout of the MCAP specification: magic,
// opcodes, lengths, chunk and message index offsets, summary offsets,
// footer and CRCs, read back byte by byte from a real file.

#include "ByteIo.h"
#include "Crc32.h"
#include "McapWriter.h"

#include <QFileInfo>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

using namespace reloki;
using mcap::Opcode;

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes readAll(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct RawRecord {
    std::uint64_t offset = 0; ///< of the opcode
    Opcode opcode{};
    std::span<const std::uint8_t> content;
    std::uint64_t end() const { return offset + 9 + content.size(); }
};

/// The record at `offset`; fails the test when it runs past the end.
RawRecord recordAt(const Bytes &file, std::uint64_t offset)
{
    RawRecord record;
    record.offset = offset;
    EXPECT_LE(offset + 9, file.size());
    if (offset + 9 > file.size())
        return record;
    proto::ByteReader reader(std::span<const std::uint8_t>(file).subspan(offset, 9));
    record.opcode = static_cast<Opcode>(reader.u8());
    const std::uint64_t length = reader.u64();
    EXPECT_LE(offset + 9 + length, file.size()) << "record at " << offset;
    if (offset + 9 + length <= file.size())
        record.content = std::span<const std::uint8_t>(file).subspan(offset + 9, length);
    return record;
}

std::string readString(proto::ByteReader &reader)
{
    const std::uint32_t length = reader.u32();
    std::string text;
    for (std::uint32_t i = 0; i < length && !reader.failed(); ++i)
        text.push_back(static_cast<char>(reader.u8()));
    return text;
}

struct Written {
    std::string path;
    std::uint16_t schemaId = 0;
    std::uint16_t channelA = 0;
    std::uint16_t channelB = 0;
};

/// Writes `messages` messages alternating between two channels, with small
/// chunks so the file holds several.
Written writeSample(const QTemporaryDir &dir, int messages, std::size_t chunkBytes)
{
    Written written;
    written.path = dir.filePath(QStringLiteral("sample.mcap")).toStdString();
    mcap::McapWriter::Options options;
    options.profile = "";
    options.library = "reloki test";
    options.chunkBytes = chunkBytes;
    auto writer = mcap::McapWriter::create(written.path, options);
    EXPECT_TRUE(writer) << (writer ? std::string() : writer.error());
    if (!writer)
        return written;
    mcap::McapWriter &w = *writer.value();
    written.schemaId = w.addSchema("reloki.Sample", "jsonschema", R"({"type":"object"})");
    written.channelA = w.addChannel(written.schemaId, "/a", "json", {{"board", "1"}});
    written.channelB = w.addChannel(written.schemaId, "/b", "json");
    for (int i = 0; i < messages; ++i) {
        const std::string payload = "{\"i\":" + std::to_string(i) + "}";
        w.writeMessage(i % 2 == 0 ? written.channelA : written.channelB, static_cast<std::uint32_t>(i),
                       1000 + static_cast<std::uint64_t>(i) * 10, 999 + static_cast<std::uint64_t>(i) * 10, payload);
    }
    EXPECT_EQ(w.messageCount(), static_cast<std::uint64_t>(messages));
    const std::optional<Error> error = w.close();
    EXPECT_FALSE(error) << (error ? error->message : std::string());
    return written;
}

} // namespace

TEST(McapWriter, FileStartsAndEndsWithMagicAndHeaderComesFirst)
{
    QTemporaryDir dir;
    const Written written = writeSample(dir, 3, 1 << 20);
    const Bytes file = readAll(written.path);
    ASSERT_GE(file.size(), 16u);
    EXPECT_EQ(std::memcmp(file.data(), mcap::kMagic, 8), 0);
    EXPECT_EQ(std::memcmp(file.data() + file.size() - 8, mcap::kMagic, 8), 0);
    EXPECT_EQ(file[0], 0x89);
    EXPECT_EQ(file[5], '0'); // major version

    const RawRecord header = recordAt(file, 8);
    EXPECT_EQ(header.opcode, Opcode::Header);
    proto::ByteReader reader(header.content);
    EXPECT_EQ(readString(reader), "");
    EXPECT_EQ(readString(reader), "reloki test");
    EXPECT_FALSE(reader.failed());
}

TEST(McapWriter, DataSectionRecordsChainToDataEndWithItsCrc)
{
    QTemporaryDir dir;
    const Written written = writeSample(dir, 200, 512);
    const Bytes file = readAll(written.path);

    std::map<Opcode, int> counts;
    std::uint64_t offset = 8;
    RawRecord record;
    do {
        record = recordAt(file, offset);
        ASSERT_FALSE(record.content.empty() && record.opcode != Opcode::Header) << "at " << offset;
        ++counts[record.opcode];
        offset = record.end();
    } while (record.opcode != Opcode::DataEnd && offset < file.size());
    ASSERT_EQ(record.opcode, Opcode::DataEnd);
    EXPECT_EQ(counts[Opcode::Header], 1);
    EXPECT_EQ(counts[Opcode::Schema], 1);
    EXPECT_EQ(counts[Opcode::Channel], 2);
    EXPECT_GT(counts[Opcode::Chunk], 1) << "512-byte chunks: 200 messages need several";
    EXPECT_EQ(counts[Opcode::MessageIndex], 2 * counts[Opcode::Chunk]);
    EXPECT_EQ(counts[Opcode::Message], 0) << "every message sits inside a chunk";

    proto::ByteReader dataEnd(record.content);
    const std::uint32_t crc = dataEnd.u32();
    EXPECT_EQ(crc, proto::crc32(std::span<const std::uint8_t>(file).first(record.offset)));
}

TEST(McapWriter, ChunksHoldTheirMessagesAndMessageIndexesPointAtThem)
{
    QTemporaryDir dir;
    const Written written = writeSample(dir, 50, 300);
    const Bytes file = readAll(written.path);

    int messages = 0;
    std::uint64_t offset = 8;
    for (RawRecord record = recordAt(file, offset); record.opcode != Opcode::DataEnd; record = recordAt(file, offset)) {
        offset = record.end();
        if (record.opcode != Opcode::Chunk)
            continue;
        proto::ByteReader chunk(record.content);
        const std::uint64_t startNs = chunk.u64();
        const std::uint64_t endNs = chunk.u64();
        const std::uint64_t uncompressedSize = chunk.u64();
        const std::uint32_t uncompressedCrc = chunk.u32();
        EXPECT_EQ(readString(chunk), "");
        const std::uint64_t recordsSize = chunk.u64();
        ASSERT_FALSE(chunk.failed());
        ASSERT_EQ(recordsSize, uncompressedSize);
        const std::size_t recordsStart = record.content.size() - recordsSize;
        ASSERT_EQ(recordsStart, 8u + 8 + 8 + 4 + 4 + 8);
        const auto records = record.content.subspan(recordsStart);
        EXPECT_EQ(uncompressedCrc, proto::crc32(records));

        // The message indexes right after the chunk, one per channel.
        std::map<std::uint64_t, std::uint64_t> indexedTimeByOffset;
        for (int i = 0; i < 2; ++i) {
            const RawRecord index = recordAt(file, offset);
            ASSERT_EQ(index.opcode, Opcode::MessageIndex);
            offset = index.end();
            proto::ByteReader reader(index.content);
            reader.u16();
            const std::uint32_t bytes = reader.u32();
            ASSERT_EQ(bytes % 16, 0u);
            ASSERT_EQ(bytes + 6u, index.content.size());
            for (std::uint32_t n = 0; n < bytes / 16; ++n) {
                const std::uint64_t timeNs = reader.u64();
                indexedTimeByOffset[reader.u64()] = timeNs;
            }
        }

        std::size_t at = 0;
        while (at < records.size()) {
            proto::ByteReader message(records.subspan(at));
            ASSERT_EQ(static_cast<Opcode>(message.u8()), Opcode::Message);
            const std::uint64_t length = message.u64();
            const std::uint16_t channel = message.u16();
            const std::uint32_t sequence = message.u32();
            const std::uint64_t logNs = message.u64();
            const std::uint64_t publishNs = message.u64();
            ASSERT_FALSE(message.failed());
            EXPECT_EQ(channel, sequence % 2 == 0 ? written.channelA : written.channelB);
            EXPECT_EQ(logNs, 1000 + sequence * 10u);
            EXPECT_EQ(publishNs, logNs - 1);
            EXPECT_GE(logNs, startNs);
            EXPECT_LE(logNs, endNs);
            const std::string payload = "{\"i\":" + std::to_string(sequence) + "}";
            EXPECT_EQ(length, 2 + 4 + 8 + 8 + payload.size());
            EXPECT_EQ(std::string(records.begin() + static_cast<std::ptrdiff_t>(at + 31),
                                  records.begin() + static_cast<std::ptrdiff_t>(at + 9 + length)),
                      payload);
            ASSERT_TRUE(indexedTimeByOffset.contains(at)) << "message at " << at << " has no index entry";
            EXPECT_EQ(indexedTimeByOffset[at], logNs);
            indexedTimeByOffset.erase(at);
            at += 9 + length;
            ++messages;
        }
        EXPECT_TRUE(indexedTimeByOffset.empty()) << "index entries that point at no message";
    }
    EXPECT_EQ(messages, 50);
}

TEST(McapWriter, FooterSummaryOffsetsAndChunkIndexesAreConsistent)
{
    QTemporaryDir dir;
    const Written written = writeSample(dir, 120, 400);
    const Bytes file = readAll(written.path);

    // Footer: the last record, 20 bytes of content, just before the magic.
    const std::uint64_t footerOffset = file.size() - 8 - 9 - 20;
    const RawRecord footer = recordAt(file, footerOffset);
    ASSERT_EQ(footer.opcode, Opcode::Footer);
    proto::ByteReader footerReader(footer.content);
    const std::uint64_t summaryStart = footerReader.u64();
    const std::uint64_t summaryOffsetStart = footerReader.u64();
    const std::uint32_t summaryCrc = footerReader.u32();
    ASSERT_GT(summaryStart, 0u);
    ASSERT_GT(summaryOffsetStart, summaryStart);
    EXPECT_EQ(summaryCrc, proto::crc32(std::span<const std::uint8_t>(file).subspan(summaryStart, footerOffset + 9 + 16 -
                                                                                                     summaryStart)));

    // The record just before the summary is DataEnd.
    EXPECT_EQ(recordAt(file, summaryStart - 13).opcode, Opcode::DataEnd);

    // Every Summary Offset names a group of records of its opcode.
    std::map<Opcode, int> groups;
    std::uint64_t offset = summaryOffsetStart;
    while (offset < footerOffset) {
        const RawRecord summaryOffset = recordAt(file, offset);
        ASSERT_EQ(summaryOffset.opcode, Opcode::SummaryOffset);
        offset = summaryOffset.end();
        proto::ByteReader reader(summaryOffset.content);
        const auto groupOpcode = static_cast<Opcode>(reader.u8());
        const std::uint64_t groupStart = reader.u64();
        const std::uint64_t groupLength = reader.u64();
        ASSERT_GE(groupStart, summaryStart);
        ASSERT_LE(groupStart + groupLength, summaryOffsetStart);
        for (std::uint64_t at = groupStart; at < groupStart + groupLength;) {
            const RawRecord member = recordAt(file, at);
            EXPECT_EQ(member.opcode, groupOpcode);
            ++groups[groupOpcode];
            at = member.end();
        }
    }
    EXPECT_EQ(offset, footerOffset);
    EXPECT_EQ(groups[Opcode::Schema], 1);
    EXPECT_EQ(groups[Opcode::Channel], 2);
    EXPECT_EQ(groups[Opcode::Statistics], 1);
    ASSERT_GT(groups[Opcode::ChunkIndex], 1);

    // Statistics and chunk indexes agree with the data section.
    std::uint64_t messagesInChunks = 0;
    for (std::uint64_t at = summaryStart; at < summaryOffsetStart;) {
        const RawRecord member = recordAt(file, at);
        at = member.end();
        proto::ByteReader reader(member.content);
        if (member.opcode == Opcode::Statistics) {
            EXPECT_EQ(reader.u64(), 120u);
            EXPECT_EQ(reader.u16(), 1u);
            EXPECT_EQ(reader.u32(), 2u);
            EXPECT_EQ(reader.u32(), 0u);
            EXPECT_EQ(reader.u32(), 0u);
            EXPECT_EQ(reader.u32(), static_cast<std::uint32_t>(groups[Opcode::ChunkIndex]));
            EXPECT_EQ(reader.u64(), 1000u);
            EXPECT_EQ(reader.u64(), 1000u + 119 * 10);
            EXPECT_EQ(reader.u32(), 2u * 10);
            EXPECT_EQ(reader.u16(), written.channelA);
            EXPECT_EQ(reader.u64(), 60u);
            EXPECT_EQ(reader.u16(), written.channelB);
            EXPECT_EQ(reader.u64(), 60u);
            EXPECT_FALSE(reader.failed());
        }
        if (member.opcode != Opcode::ChunkIndex)
            continue;
        const std::uint64_t startNs = reader.u64();
        const std::uint64_t endNs = reader.u64();
        const std::uint64_t chunkOffset = reader.u64();
        const std::uint64_t chunkLength = reader.u64();
        const RawRecord chunk = recordAt(file, chunkOffset);
        ASSERT_EQ(chunk.opcode, Opcode::Chunk);
        EXPECT_EQ(chunk.end() - chunk.offset, chunkLength);
        proto::ByteReader chunkReader(chunk.content);
        EXPECT_EQ(chunkReader.u64(), startNs);
        EXPECT_EQ(chunkReader.u64(), endNs);
        const std::uint32_t mapBytes = reader.u32();
        ASSERT_EQ(mapBytes, 2u * 10);
        std::uint64_t firstIndex = 0;
        for (int i = 0; i < 2; ++i) {
            reader.u16();
            const std::uint64_t indexOffset = reader.u64();
            if (i == 0)
                firstIndex = indexOffset;
            const RawRecord index = recordAt(file, indexOffset);
            EXPECT_EQ(index.opcode, Opcode::MessageIndex);
            messagesInChunks += (index.content.size() - 6) / 16;
        }
        EXPECT_EQ(firstIndex, chunk.end());
        const std::uint64_t indexLength = reader.u64();
        EXPECT_EQ(recordAt(file, chunk.end() + indexLength).opcode == Opcode::Chunk ||
                      recordAt(file, chunk.end() + indexLength).opcode == Opcode::DataEnd,
                  true);
        EXPECT_EQ(readString(reader), "");
        const std::uint64_t compressedSize = reader.u64();
        const std::uint64_t uncompressedSize = reader.u64();
        EXPECT_EQ(compressedSize, uncompressedSize);
        EXPECT_EQ(uncompressedSize, chunk.content.size() - 40);
        EXPECT_FALSE(reader.failed());
    }
    EXPECT_EQ(messagesInChunks, 120u);
}

TEST(McapWriter, AFileWithNoMessagesStillHasSummaryAndFooter)
{
    QTemporaryDir dir;
    const Written written = writeSample(dir, 0, 1024);
    const Bytes file = readAll(written.path);
    const RawRecord footer = recordAt(file, file.size() - 8 - 29);
    ASSERT_EQ(footer.opcode, Opcode::Footer);
    EXPECT_EQ(std::memcmp(file.data() + file.size() - 8, mcap::kMagic, 8), 0);
}

TEST(McapWriter, AnUnwritablePathIsAnErrorNamingIt)
{
    auto writer = mcap::McapWriter::create("/nonexistent-folder/out.mcap", {});
    ASSERT_FALSE(writer);
    EXPECT_NE(writer.error().find("/nonexistent-folder/out.mcap"), std::string::npos) << writer.error();
}

TEST(McapWriter, AFullDiskIsReportedByClose)
{
    if (!QFileInfo::exists(QStringLiteral("/dev/full")))
        GTEST_SKIP() << "no /dev/full on this system";
    auto writer = mcap::McapWriter::create("/dev/full", {});
    ASSERT_TRUE(writer) << writer.error();
    const std::uint16_t channel = writer.value()->addChannel(0, "/x", "json");
    const std::string payload(4096, 'x');
    for (int i = 0; i < 1000; ++i)
        writer.value()->writeMessage(channel, 0, static_cast<std::uint64_t>(i), 0, payload);
    const std::optional<Error> error = writer.value()->close();
    ASSERT_TRUE(error);
    EXPECT_NE(error->message.find("/dev/full"), std::string::npos) << error->message;
}
