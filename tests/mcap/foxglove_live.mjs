// A Foxglove WebSocket client (@foxglove/ws-protocol's FoxgloveClient over
// `ws`) of the station's live server: subscribes to every channel it is
// told of, checks every message of a well-known schema against
// @foxglove/schemas and against the schema its channel advertised, and
// when the server closes the connection prints one JSON object: per topic
// its schema, message count and invalid messages, and the statuses heard.
// Usage: node foxglove_live.mjs ws://127.0.0.1:PORT [--leave-after N]
//   --leave-after N: drop the connection without a word after N messages.
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
import { isWellKnown, validateMessage, validateAgainstAdvertised } from "./foxglove_schemas.mjs";

const { FoxgloveClient } = wsProtocol;
const url = process.argv[2];
const leaveIndex = process.argv.indexOf("--leave-after");
const leaveAfter = leaveIndex > 0 ? Number(process.argv[leaveIndex + 1]) : 0;
if (!url) {
  console.error("usage: node foxglove_live.mjs ws://HOST:PORT [--leave-after N]");
  process.exit(2);
}

const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
const decoder = new TextDecoder();
const channelsBySubscription = new Map();
const topics = {};
const statuses = [];
let serverInfo = null;
let messages = 0;
let lastTimestamp = null;

function report(extra) {
  console.log(JSON.stringify({ server_info: serverInfo, topics, statuses, messages, ...extra }));
}

client.on("serverInfo", (info) => {
  serverInfo = info;
});
client.on("status", (status) => statuses.push(status));
client.on("advertise", (channels) => {
  for (const channel of channels) {
    topics[channel.topic] = {
      schema_name: channel.schemaName,
      encoding: channel.encoding,
      schema_encoding: channel.schemaEncoding ?? null,
      well_known: isWellKnown(channel.schemaName),
      count: 0,
      invalid: 0,
      first_error: null,
    };
    channelsBySubscription.set(client.subscribe(channel.id), channel);
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const channel = channelsBySubscription.get(subscriptionId);
  if (!channel) return;
  const topic = topics[channel.topic];
  topic.count += 1;
  messages += 1;
  lastTimestamp = timestamp.toString();
  let error = null;
  try {
    const message = JSON.parse(decoder.decode(data));
    if (topic.well_known) error = validateMessage(channel.schemaName, message);
    error ??= validateAgainstAdvertised(channel.schema, message);
  } catch (parseError) {
    error = `not JSON: ${parseError.message}`;
  }
  if (error) {
    topic.invalid += 1;
    topic.first_error ??= error;
  }
  if (leaveAfter > 0 && messages >= leaveAfter) {
    report({ left: true, last_timestamp_ns: lastTimestamp });
    ws.terminate();
    process.exit(0);
  }
});
client.on("error", (error) => {
  report({ error: String(error?.message ?? error) });
  process.exit(1);
});
client.on("close", (event) => {
  report({ close_code: event?.code ?? null, last_timestamp_ns: lastTimestamp });
  process.exit(0);
});
