// Reads an MCAP recording of autodrone-record with Foxglove's own libraries,
// as Foxglove Studio does: @mcap/core's stream reader (checks every CRC) and
// indexed reader (the summary and the chunk index), @foxglove/rosmsg to parse
// the ros2msg schemas and @foxglove/rosmsg2-serialization to decode the CDR
// messages. Prints {"topic": count, ...} of the messages it decoded.
// Usage: node mcap_test.mjs FILE [TOPIC...]  (the topics that must be there)
import { readFile } from 'node:fs/promises';
import { McapIndexedReader, McapStreamReader } from '@mcap/core';
import { parse } from '@foxglove/rosmsg';
import { MessageReader } from '@foxglove/rosmsg2-serialization';

const [file, ...required] = process.argv.slice(2);
const bytes = new Uint8Array(await readFile(file));
const fail = (why) => { console.error(`FAIL ${file}: ${why}`); process.exit(1); };

// 1. Every record in order, CRCs checked (the data section, each chunk, the summary).
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
let records = 0, sawFooter = false, sawDataEnd = false;
for (let r; (r = stream.nextRecord()) !== undefined;) {
  ++records;
  if (r.type === 'Footer') sawFooter = true;
  if (r.type === 'DataEnd') sawDataEnd = true;
}
if (!stream.done()) fail('the stream reader did not reach the end');
if (!sawFooter || !sawDataEnd) fail('no Footer or no Data End');

// 2. The summary and the index, as a seeking reader uses them.
const reader = await McapIndexedReader.Initialize({
  readable: { size: async () => BigInt(bytes.length), read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)) },
});
if (reader.header.profile !== 'ros2') fail(`profile "${reader.header.profile}", not ros2`);
if (!reader.statistics) fail('no Statistics record');
if (reader.chunkIndexes.length === 0) fail('no chunk index');
const decoders = new Map();
for (const [id, ch] of reader.channelsById) {
  const schema = reader.schemasById.get(ch.schemaId);
  if (!schema) fail(`channel ${ch.topic} has no schema`);
  const text = new TextDecoder().decode(schema.data);
  if (ch.messageEncoding === 'cdr') {
    if (schema.encoding !== 'ros2msg') fail(`${ch.topic}: CDR with a ${schema.encoding} schema`);
    decoders.set(id, { kind: 'cdr', topic: ch.topic, reader: new MessageReader(parse(text, { ros2: true })), type: schema.name });
  } else if (ch.messageEncoding === 'json') {
    if (schema.encoding !== 'jsonschema') fail(`${ch.topic}: JSON with a ${schema.encoding} schema`);
    decoders.set(id, { kind: 'json', topic: ch.topic, schema: JSON.parse(text) });
  } else {
    fail(`${ch.topic}: message encoding ${ch.messageEncoding}`);
  }
}
const counts = {};
let messages = 0;
for await (const m of reader.readMessages()) {
  ++messages;
  const d = decoders.get(m.channelId);
  let msg;
  if (d.kind === 'cdr') {
    msg = d.reader.readMessage(m.data);
    if (d.type === 'nav_msgs/msg/OccupancyGrid' && msg.data.length !== msg.info.width * msg.info.height) fail('/map: data does not fill width x height');
    if (d.type === 'geometry_msgs/msg/PoseArray' && !Array.isArray(msg.poses)) fail('/drones/poses: no poses');
    if (d.type === 'rosgraph_msgs/msg/Clock' && typeof msg.clock.sec !== 'number') fail('/clock: no clock.sec');
  } else {
    msg = JSON.parse(new TextDecoder().decode(m.data));
    for (const key of d.schema.required || []) if (!(key in msg)) fail(`${d.topic}: a message without "${key}", which its schema requires`);
  }
  counts[d.topic] = (counts[d.topic] || 0) + 1;
}
if (BigInt(messages) !== reader.statistics.messageCount) fail(`${messages} messages read, the statistics say ${reader.statistics.messageCount}`);
for (const t of required) if (!counts[t]) fail(`no message on ${t}`);
console.log(JSON.stringify(counts));
