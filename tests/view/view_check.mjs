// A second, independent client of `swarm view`: Foxglove's own TypeScript libraries (the
// WebSocket client and the omgidl CDR reader that Foxglove uses), for tooling only:
//   (deploy/setup.sh installs them: npm ci in deploy/npm)
//   node tests/view/view_check.mjs ws://127.0.0.1:8765 [SECONDS [MIN]]
// Connects with FoxgloveClient, subscribes to every advertised channel, decodes each cdr
// message from its advertised omgidl schema and each json one as JSON, for SECONDS (default
// 10). Prints per channel: topic, encoding, schema, messages, one decoded message (short);
// exit 1 if a message did not decode, nothing came, the scene is missing, or an active
// channel (one averaging 2 messages a second or more) has fewer than MIN (default 1).
import { createRequire } from "node:module";
import path from "node:path";
import { existsSync } from "node:fs";

// deploy/setup.sh installs them in deploy/npm (npm ci); an older manual install in build/npm also works.
const npmDir = existsSync("deploy/npm/node_modules") ? "deploy/npm" : "build/npm";
const require = createRequire(path.resolve(npmDir, "package.json"));
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

const url = process.argv[2] ?? "ws://127.0.0.1:8765";
const seconds = Number(process.argv[3] ?? 10);
const min = Number(process.argv[4] ?? 1);
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const channels = new Map();  // subscription id -> {channel, reader, count, bad, sample}
const show = (v) => JSON.stringify(v, (_, x) => (typeof x === "bigint" ? x.toString() : ArrayBuffer.isView(x) ? `[${x.length} bytes]` : x));
let server = "";
client.on("serverInfo", (info) => { server = `${info.name}, capabilities ${info.capabilities.join(",")}`; });
client.on("advertise", (list) => {
  for (const ch of list) {
    let reader = null, error = "";
    if (ch.encoding === "cdr") {
      try { reader = new MessageReader(ch.schemaName, parseIDL(ch.schema)); } catch (e) { error = String(e); }
    }
    channels.set(client.subscribe(ch.id), { ch, reader, error, count: 0, bad: 0, sample: null });
  }
});
client.on("message", ({ subscriptionId, data }) => {
  const s = channels.get(subscriptionId);
  if (!s) return;
  s.count++;
  try {
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    const m = s.ch.encoding === "cdr" ? s.reader.readMessage(bytes) : JSON.parse(new TextDecoder().decode(bytes));
    if (!s.sample) s.sample = m;
  } catch (e) {
    if (!s.bad++) s.error = String(e);
  }
});
client.on("error", (e) => { console.log(`error: ${e?.message ?? e}`); process.exitCode = 1; });
setTimeout(() => {
  console.log(`${url}: ${server}`);
  let total = 0, bad = 0, short = 0, scene = 0;
  for (const s of channels.values()) {
    if (!s.count && !s.error) continue;
    total += s.count;
    bad += s.bad + (s.error && !s.reader && s.ch.encoding === "cdr" ? 1 : 0);
    const active = s.count >= 2 * seconds;
    if (active && s.count < min) short++;
    if (s.ch.topic === "swarm/view/scene") scene = s.count;
    console.log(`  ${s.ch.topic} (${s.ch.encoding}, ${s.ch.schemaName}): ${s.count} messages${s.bad ? `, ${s.bad} undecodable: ${s.error}` : ""}${active && s.count < min ? ` (active, fewer than ${min})` : ""}`);
    if (s.sample) console.log(`    ${show(s.sample).slice(0, 160)}`);
  }
  console.log(`${total} messages, ${bad} undecodable, ${channels.size} channels advertised, scene ${scene}`);
  if (!total || bad || short || scene < min) process.exitCode = 1;
  client.close();
  process.exit();
}, seconds * 1000);
