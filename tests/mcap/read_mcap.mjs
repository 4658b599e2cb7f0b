// Reads an MCAP file with the reference reader (@mcap/core) twice: indexed
// (summary, chunk indexes, message indexes: what Foxglove Studio does) and
// streamed from the first byte with every CRC checked. Prints one JSON
// object: per topic its schema, encodings, message count and first message.
// A topic of one of Foxglove's well-known schemas has every message checked
// against the schema @foxglove/schemas publishes and the one the file holds
// (foxglove_schemas.mjs): how many failed and the first error.
// Usage: node read_mcap.mjs FILE.mcap
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { isWellKnown, validateAgainstAdvertised, validateMessage } from "./foxglove_schemas.mjs";

const path = process.argv[2];
if (!path) {
  console.error("usage: node read_mcap.mjs FILE.mcap");
  process.exit(2);
}

const handle = await open(path, "r");
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, length) => {
    const buffer = new Uint8Array(Number(length));
    await handle.read(buffer, 0, Number(length), Number(offset));
    return buffer;
  },
};
const reader = await McapIndexedReader.Initialize({ readable });
const decoder = new TextDecoder();
const topics = {};
for (const channel of reader.channelsById.values()) {
  const schema = reader.schemasById.get(channel.schemaId);
  topics[channel.topic] = {
    schema_name: schema?.name ?? null,
    schema_encoding: schema?.encoding ?? null,
    schema_parses: schema ? JSON.parse(decoder.decode(schema.data)) !== null : false,
    message_encoding: channel.messageEncoding,
    count: 0,
    first: null,
  };
  if (schema && isWellKnown(schema.name)) {
    topics[channel.topic].schema_text = decoder.decode(schema.data);
    topics[channel.topic].invalid = 0;
    topics[channel.topic].first_error = null;
  }
}
let indexed = 0;
let lastLogTime = -1n;
let inOrder = true;
for await (const message of reader.readMessages()) {
  const topic = topics[reader.channelsById.get(message.channelId).topic];
  const parsed = JSON.parse(decoder.decode(message.data));
  if (topic.count === 0) {
    topic.first = parsed;
    topic.first_log_time_ns = message.logTime.toString();
  }
  if (topic.schema_text !== undefined) {
    const error = validateMessage(topic.schema_name, parsed) ?? validateAgainstAdvertised(topic.schema_text, parsed);
    if (error) {
      topic.invalid += 1;
      topic.first_error ??= error;
    }
  }
  topic.count += 1;
  if (message.logTime < lastLogTime) inOrder = false;
  lastLogTime = message.logTime;
  indexed += 1;
}
await handle.close();
for (const topic of Object.values(topics)) delete topic.schema_text;

// Streamed: every record from the start, CRCs validated.
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(await readFile(path));
let streamed = 0;
let sawFooter = false;
for (let record; (record = stream.nextRecord()); ) {
  if (record.type === "Message") streamed += 1;
  if (record.type === "Footer") sawFooter = true;
}

const statistics = reader.statistics;
console.log(
  JSON.stringify({
    messages: indexed,
    streamed_messages: streamed,
    stream_done: stream.done() && sawFooter,
    indexed_in_log_time_order: inOrder,
    statistics_messages: statistics ? Number(statistics.messageCount) : null,
    chunks: reader.chunkIndexes.length,
    topics,
  }),
);
