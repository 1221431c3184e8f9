// Independent reader of Flydar MCAP files (test only): the MCAP project's TypeScript reader
// (@mcap/core) opens the file twice - through its summary and chunk indexes, and as a linear
// stream that checks every chunk CRC - and Foxglove's OMG IDL parser and CDR decoder decode each
// message with the IDL text embedded as its channel's schema. Nothing of Flydar's code is used.
//
//   node read_mcap.cjs FILE.mcap EXPECTED.json
//
// EXPECTED.json: {"message_count": N, "topics": {"flydar/imu": n, ...},
//                 "metadata": {"name": {"key": "value"}},
//                 "messages": [{"topic": T, "index": k, "log_time": "ns", "fields": {...}}]}
// Each listed message (the k-th on topic T) must decode to exactly `fields`: the same set of field
// names at every level, numbers equal, uint64 given as decimal strings. Exit 0: all matched.
"use strict";
const fs = require("node:fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");
const fzstd = require("fzstd");

const decompressHandlers = {
  zstd: (data, size) => fzstd.decompress(data, new Uint8Array(Number(size))),
};

function fileReadable(path) {
  const fd = fs.openSync(path, "r");
  const size = fs.fstatSync(fd).size;
  return {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buf = new Uint8Array(Number(length));
      fs.readSync(fd, buf, 0, Number(length), Number(offset));
      return buf;
    },
  };
}

const errors = [];
function fail(msg) {
  errors.push(msg);
}

function compare(expected, actual, path) {
  if (typeof actual === "bigint") {
    if (String(actual) !== String(expected)) fail(`${path}: expected ${expected}, got ${actual}`);
    return;
  }
  if (ArrayBuffer.isView(actual)) actual = Array.from(actual);
  if (Array.isArray(expected)) {
    if (!Array.isArray(actual)) return fail(`${path}: expected an array, got ${typeof actual}`);
    if (actual.length !== expected.length) return fail(`${path}: expected ${expected.length} elements, got ${actual.length}`);
    expected.forEach((e, i) => compare(e, actual[i], `${path}[${i}]`));
    return;
  }
  if (expected !== null && typeof expected === "object") {
    if (actual === null || typeof actual !== "object") return fail(`${path}: expected an object, got ${actual}`);
    const ek = Object.keys(expected).sort();
    const ak = Object.keys(actual).sort();
    if (ek.join(",") !== ak.join(",")) fail(`${path}: fields differ: expected [${ek}] got [${ak}]`);
    for (const k of ek) compare(expected[k], actual[k], `${path}.${k}`);
    return;
  }
  if (actual !== expected) fail(`${path}: expected ${JSON.stringify(expected)}, got ${actual}`);
}

async function main() {
  const [file, expectedPath] = process.argv.slice(2);
  const expected = JSON.parse(fs.readFileSync(expectedPath, "utf8"));

  // 1. Indexed: summary, chunk indexes, message indexes; messages in log-time order.
  const reader = await McapIndexedReader.Initialize({ readable: fileReadable(file), decompressHandlers });
  const decoders = new Map();
  const counts = {};
  const wanted = new Map(expected.messages.map((m) => [`${m.topic}#${m.index}`, m]));
  let total = 0;
  let lastTime = -1n;
  let checked = 0;
  for await (const msg of reader.readMessages()) {
    const channel = reader.channelsById.get(msg.channelId);
    const schema = reader.schemasById.get(channel.schemaId);
    if (channel.messageEncoding !== "cdr" || schema.encoding !== "omgidl") {
      fail(`${channel.topic}: encodings ${channel.messageEncoding}/${schema.encoding}`);
    }
    if (msg.logTime < lastTime) fail(`${channel.topic}: log times out of order`);
    lastTime = msg.logTime;
    const k = counts[channel.topic] ?? 0;
    counts[channel.topic] = k + 1;
    total++;
    let dec = decoders.get(schema.id);
    if (!dec) {
      dec = new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data)));
      decoders.set(schema.id, dec);
    }
    const decoded = dec.readMessage(msg.data);  // decode every message: each must be valid CDR
    const want = wanted.get(`${channel.topic}#${k}`);
    if (want) {
      if (String(msg.logTime) !== want.log_time) fail(`${channel.topic}#${k}: log_time ${msg.logTime} != ${want.log_time}`);
      compare(want.fields, decoded, `${channel.topic}#${k}`);
      checked++;
    }
  }
  if (total !== expected.message_count) fail(`indexed read: ${total} messages, expected ${expected.message_count}`);
  if (reader.statistics && Number(reader.statistics.messageCount) !== expected.message_count) {
    fail(`statistics: ${reader.statistics.messageCount} messages`);
  }
  for (const [topic, n] of Object.entries(expected.topics)) {
    if ((counts[topic] ?? 0) !== n) fail(`${topic}: ${counts[topic] ?? 0} messages, expected ${n}`);
  }
  if (checked !== expected.messages.length) fail(`checked ${checked} of ${expected.messages.length} listed messages`);

  // Metadata through the metadata index.
  for (const [name, kv] of Object.entries(expected.metadata ?? {})) {
    const found = [];
    for await (const m of reader.readMetadata({ name })) found.push(m);
    if (found.length !== 1) { fail(`metadata ${name}: found ${found.length}`); continue; }
    for (const [key, value] of Object.entries(kv)) {
      if (found[0].metadata.get(key) !== value) fail(`metadata ${name}.${key}: ${found[0].metadata.get(key)} != ${value}`);
    }
  }

  // 2. Stream: every record in file order, chunk CRCs validated, trailing magic required.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(fs.readFileSync(file));
  let streamed = 0;
  for (let rec; (rec = stream.nextRecord()); ) if (rec.type === "Message") streamed++;
  if (!stream.done()) fail("stream reader did not reach the footer");
  if (streamed !== expected.message_count) fail(`stream read: ${streamed} messages`);

  if (errors.length) {
    for (const e of errors.slice(0, 50)) console.error("MISMATCH " + e);
    console.error(`${errors.length} mismatches`);
    process.exit(1);
  }
  console.log(`ok: ${total} messages read (indexed and streamed), ${checked} checked field by field, library=${reader.header.library}`);
}

main().catch((e) => {
  console.error("ERROR " + (e && e.stack ? e.stack : e));
  process.exit(1);
});
