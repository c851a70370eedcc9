// A second, independent reader of our MCAP files: Foxglove's own TypeScript libraries (the
// code Foxglove Studio uses), installed for tooling only, never a build dependency:
//   (deploy/setup.sh installs them: npm ci in deploy/npm, from deploy/npm/package-lock.json)
//   node bench/mcap_check.mjs FILE.mcap...
// For each file: the indexed reader (summary, chunk indexes, message indexes, statistics)
// and the streaming reader with CRC checks must both read it; every message of every
// channel is decoded from its schema (omgidl, the flattened IDL) with Foxglove's CDR
// deserializer, and the counts of both readers and of the statistics record must agree.
// Prints per channel: topic, partition, schema, messages, one decoded message; exit 1 on
// any disagreement or error.
import { createRequire } from "node:module";
import { open, readFile } from "node:fs/promises";
import path from "node:path";
import { existsSync } from "node:fs";

// deploy/setup.sh installs them in deploy/npm (npm ci); an older manual install in build/npm also works.
const npmDir = existsSync("deploy/npm/node_modules") ? "deploy/npm" : "build/npm";
const require = createRequire(path.resolve(npmDir, "package.json"));
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { FileHandleReadable } = require("@mcap/nodejs");
const { loadDecompressHandlers } = require("@mcap/support");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

const decompressHandlers = await loadDecompressHandlers();
let failures = 0;
const fail = (msg) => { console.log(`  FAIL: ${msg}`); failures++; };
const show = (v) => JSON.stringify(v, (_, x) => (typeof x === "bigint" ? x.toString() : ArrayBuffer.isView(x) ? Array.from(x) : x));

for (const file of process.argv.slice(2)) {
  console.log(`${file}:`);
  const handle = await open(file, "r");
  const indexed = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
  const readers = new Map();
  const counts = new Map();
  const sample = new Map();
  for (const [id, ch] of indexed.channelsById) {
    const schema = indexed.schemasById.get(ch.schemaId);
    if (!schema || schema.encoding !== "omgidl" || ch.messageEncoding !== "cdr") {
      fail(`channel ${id} ${ch.topic}: schema ${schema?.encoding} / message encoding ${ch.messageEncoding}`);
      continue;
    }
    const defs = parseIDL(new TextDecoder().decode(schema.data));
    readers.set(id, new MessageReader(schema.name, defs));
    counts.set(id, 0);
  }
  let total = 0, decodedOk = 0;
  for await (const m of indexed.readMessages()) {
    total++;
    counts.set(m.channelId, (counts.get(m.channelId) ?? 0) + 1);
    try {
      const msg = readers.get(m.channelId).readMessage(m.data);
      decodedOk++;
      if (!sample.has(m.channelId)) sample.set(m.channelId, msg);
    } catch (e) {
      if (failures < 20) fail(`channel ${m.channelId}: message ${m.sequence} does not decode: ${e.message}`);
    }
  }
  await handle.close();
  // The streaming reader: every record, with CRCs checked.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(await readFile(file));
  let streamed = 0, records = 0, rec;
  while ((rec = stream.nextRecord())) {
    records++;
    if (rec.type === "Message") streamed++;
  }
  if (!stream.done()) fail("the streaming reader did not reach the end magic");
  const stats = indexed.statistics;
  console.log(`  indexed reader: ${total} messages in ${indexed.chunkIndexes.length} chunks; streaming reader (CRCs checked): ` +
              `${records} records, ${streamed} messages; statistics record: ${stats?.messageCount} messages; ` +
              `decoded from the omgidl schemas: ${decodedOk}`);
  if (total !== streamed || BigInt(total) !== stats?.messageCount || decodedOk !== total) fail("the counts disagree");
  for (const [id, ch] of indexed.channelsById) {
    const n = counts.get(id) ?? 0;
    const want = stats?.channelMessageCounts.get(id) ?? 0n;
    if (BigInt(n) !== want) fail(`channel ${id}: ${n} messages read, statistics say ${want}`);
    if (n === 0) continue;
    const schema = indexed.schemasById.get(ch.schemaId);
    const partition = ch.metadata.get("partition") || "-";
    console.log(`  ${ch.topic} [${partition}] ${schema.name}: ${n}; first: ${show(sample.get(id)).slice(0, 160)}`);
  }
}
console.log(failures ? `${failures} failures` : "every file read, every message decoded, counts agree");
process.exit(failures ? 1 : 0);
