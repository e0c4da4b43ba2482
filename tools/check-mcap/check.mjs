// Checks a padsim run log with the readers Foxglove itself uses: @mcap/core (indexed and
// streaming readers, zstd through @foxglove/wasm-zstd), CDR decoded by the decoder Foxglove
// builds from a ros2msg schema (@foxglove/rosmsg + @foxglove/rosmsg2-serialization), JSON
// validated against its own JSON Schema (ajv), and each foxglove.* schema compared with the same
// schema in @foxglove/schemas. With --values FILE (padsim run --log-values), every CDR message
// must decode to exactly the values padsim logged.
//
// usage: node check.mjs RUN.mcap [--values RUN.values.jsonl]
// Exit 0 and one line "ok" per file, or the problems found and exit 1.

import { readFileSync } from "node:fs";
import { open } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import zstd from "@foxglove/wasm-zstd";
import { parse as parseMessageDefinition } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import foxgloveSchemas from "@foxglove/schemas/jsonschema.js";
import Ajv from "ajv";

const problems = [];
const fail = (msg) => {
  if (problems.length < 50) problems.push(msg);
};

/// Every property path of a JSON Schema (objects' properties, arrays' items), e.g.
/// "translation.x", "entities[].cubes[].pose.position.x".
function propertyPaths(schema, prefix = "") {
  const out = [];
  if (schema.type === "array" && schema.items) {
    out.push(...propertyPaths(schema.items, `${prefix}[]`));
  }
  if (schema.properties) {
    for (const [k, v] of Object.entries(schema.properties)) {
      const p = prefix ? `${prefix}.${k}` : k;
      out.push(p);
      out.push(...propertyPaths(v, p));
    }
  }
  return out;
}

function stampNs(t) {
  const nsec = t.nsec ?? t.nanosec;
  return BigInt(t.sec) * 1000000000n + BigInt(nsec);
}

async function main() {
  const args = process.argv.slice(2);
  const file = args[0];
  const vi = args.indexOf("--values");
  const valuesFile = vi >= 0 ? args[vi + 1] : undefined;
  if (!file) {
    console.error("usage: node check.mjs RUN.mcap [--values RUN.values.jsonl]");
    process.exit(2);
  }
  await zstd.isLoaded;
  const decompressHandlers = {
    zstd: (buf, size) => zstd.decompress(buf, Number(size)),
  };
  const handle = await open(file, "r");
  const reader = await McapIndexedReader.Initialize({
    readable: new FileHandleReadable(handle),
    decompressHandlers,
  });
  if (!reader.statistics) fail("no Statistics record in the summary");
  if (reader.chunkIndexes.length === 0) fail("no chunk index");
  for (const ci of reader.chunkIndexes) {
    if (ci.compression !== "zstd") fail(`chunk at ${ci.chunkStartOffset}: compression ${ci.compression}`);
  }

  // Schemas and encodings.
  const ajv = new Ajv({ strict: false, allErrors: false });
  const decoders = new Map(); // channel id -> {kind, read, fields}
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    if (!schema) {
      fail(`${ch.topic}: no schema`);
      continue;
    }
    const text = new TextDecoder().decode(schema.data);
    if (ch.messageEncoding === "cdr") {
      if (schema.encoding !== "ros2msg") fail(`${ch.topic}: cdr with a ${schema.encoding} schema`);
      const defs = parseMessageDefinition(text, { ros2: true });
      const reader2 = new MessageReader(defs);
      const fields = defs[0].definitions.filter((d) => !d.isConstant).map((d) => d.name);
      if (fields[0] !== "timestamp") fail(`${ch.topic}: first field is ${fields[0]}, not timestamp`);
      for (const f of fields.slice(1)) {
        if (!/_[a-z0-9]+$/.test(f)) fail(`${ch.topic}.${f}: no unit in the field name`);
      }
      decoders.set(id, { kind: "cdr", topic: ch.topic, reader: reader2, fields: fields.slice(1) });
    } else if (ch.messageEncoding === "json") {
      if (schema.encoding !== "jsonschema") fail(`${ch.topic}: json with a ${schema.encoding} schema`);
      let js;
      try {
        js = JSON.parse(text);
      } catch (e) {
        fail(`${ch.topic}: schema is not JSON: ${e}`);
        continue;
      }
      if (text.includes("$ref")) fail(`${ch.topic}: schema ${schema.name} has a $ref (must be inline)`);
      if (schema.name.startsWith("foxglove.")) {
        const short = schema.name.slice("foxglove.".length);
        const ref = foxgloveSchemas[short];
        if (!ref) {
          fail(`${ch.topic}: ${schema.name} is not a schema of @foxglove/schemas`);
        } else {
          if (js.title !== ref.title) fail(`${ch.topic}: title ${js.title}, @foxglove/schemas has ${ref.title}`);
          const ours = new Set(propertyPaths(js));
          for (const p of propertyPaths(ref)) {
            if (!ours.has(p)) fail(`${ch.topic}: ${schema.name} lacks field ${p} of @foxglove/schemas`);
          }
        }
      }
      decoders.set(id, { kind: "json", topic: ch.topic, validate: ajv.compile(js), name: schema.name });
    } else {
      fail(`${ch.topic}: message encoding ${ch.messageEncoding}`);
    }
  }

  // The values padsim logged.
  const logged = new Map();
  if (valuesFile) {
    for (const line of readFileSync(valuesFile, "utf8").split("\n")) {
      if (!line) continue;
      const v = JSON.parse(line);
      logged.set(`${v.topic} ${v.log_time}`, v.values);
    }
  }

  // Every message, in log-time order.
  const counts = new Map();
  let total = 0n;
  let last = -1n;
  let matched = 0;
  for await (const m of reader.readMessages()) {
    total += 1n;
    counts.set(m.channelId, (counts.get(m.channelId) ?? 0n) + 1n);
    const d = decoders.get(m.channelId);
    if (!d) continue;
    if (m.logTime < last) fail(`${d.topic}: log time ${m.logTime} after ${last}`);
    last = m.logTime;
    if (m.logTime !== m.publishTime) fail(`${d.topic}: log time ${m.logTime} != publish time ${m.publishTime}`);
    if (d.kind === "cdr") {
      let msg;
      try {
        msg = d.reader.readMessage(m.data);
      } catch (e) {
        fail(`${d.topic} at ${m.logTime}: CDR does not decode: ${e}`);
        continue;
      }
      if (stampNs(msg.timestamp) !== m.logTime) fail(`${d.topic} at ${m.logTime}: stamp ${JSON.stringify(msg.timestamp)}`);
      const values = d.fields.map((f) => msg[f]);
      for (const [i, x] of values.entries()) {
        if (typeof x !== "number" || !Number.isFinite(x)) fail(`${d.topic}.${d.fields[i]} at ${m.logTime}: ${x}`);
      }
      if (valuesFile) {
        const key = `${d.topic} ${m.logTime}`;
        const want = logged.get(key);
        if (!want) {
          fail(`${key}: not among the logged values`);
        } else {
          logged.delete(key);
          matched += 1;
          for (const [i, x] of values.entries()) {
            if (!Object.is(x, want[i])) fail(`${d.topic}.${d.fields[i]} at ${m.logTime}: read ${x}, logged ${want[i]}`);
          }
        }
      }
    } else {
      let msg;
      try {
        msg = JSON.parse(new TextDecoder().decode(m.data));
      } catch (e) {
        fail(`${d.topic} at ${m.logTime}: not JSON: ${e}`);
        continue;
      }
      if (!d.validate(msg)) fail(`${d.topic} at ${m.logTime}: ${ajv.errorsText(d.validate.errors)}`);
      const stamps = d.name === "foxglove.SceneUpdate" ? msg.entities.map((e) => e.timestamp) : [msg.timestamp];
      for (const s of stamps) {
        if (stampNs(s) !== m.logTime) fail(`${d.topic} at ${m.logTime}: stamp ${JSON.stringify(s)}`);
      }
    }
  }
  await handle.close();
  if (valuesFile && logged.size > 0) fail(`${logged.size} logged values have no message, e.g. ${logged.keys().next().value}`);

  // Counts against the summary.
  const st = reader.statistics;
  if (st) {
    if (st.messageCount !== total) fail(`statistics: ${st.messageCount} messages, read ${total}`);
    if (st.channelCount !== reader.channelsById.size) fail(`statistics: ${st.channelCount} channels, summary has ${reader.channelsById.size}`);
    for (const [id, n] of st.channelMessageCounts) {
      if ((counts.get(id) ?? 0n) !== n) fail(`channel ${id}: statistics ${n}, read ${counts.get(id) ?? 0n}`);
    }
  }

  // The streaming reader (Foxglove's for files without a usable index) reads the same.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(readFileSync(file));
  let streamed = 0n;
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Message") streamed += 1n;
  }
  if (!stream.done()) fail("the streaming reader did not reach the end of the file");
  if (streamed !== total) fail(`streaming reader: ${streamed} messages, indexed reader ${total}`);

  if (problems.length > 0) {
    for (const p of problems) console.error(`check-mcap (node): ${file}: ${p}`);
    process.exit(1);
  }
  const what = valuesFile ? `, ${matched} CDR messages equal to the logged values` : "";
  console.log(`check-mcap (node): ${file}: ok: ${total} messages on ${reader.channelsById.size} channels, ${reader.chunkIndexes.length} chunks${what}`);
}

main().catch((e) => {
  console.error(`check-mcap (node): ${process.argv[2]}: ${e.stack ?? e}`);
  process.exit(1);
});
