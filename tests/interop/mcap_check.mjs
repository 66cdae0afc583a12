// Reads a morphnav log.mcap with independent readers (tests only): @mcap/core (the MCAP
// project's TypeScript reader; zstd through fzstd), and checks every message against the
// official Foxglove JSON schemas (@foxglove/schemas) with ajv.
//
//   node mcap_check.mjs indexed LOG.mcap [SUMMARY.json]   whole file through the summary/index
//   node mcap_check.mjs stream LOG.mcap                   record by record (a truncated file)
//
// Prints one JSON object: {ok, errors: [...], schemas, channels, messages, topics: {t: n},
// chunks, complete}. Exit 0 when ok, 1 otherwise.
import fs from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import * as foxgloveSchemas from "@foxglove/schemas/jsonschema.js";
import { decompress } from "fzstd";
import Ajv from "ajv";

const [mode, file, summaryFile] = process.argv.slice(2);
if (!["indexed", "stream"].includes(mode) || !file) {
  console.error("usage: node mcap_check.mjs indexed|stream LOG.mcap [SUMMARY.json]");
  process.exit(2);
}
const bytes = fs.readFileSync(file);
const zstd = (data, size) => decompress(data, new Uint8Array(Number(size)));
const ajv = new Ajv({ strict: false, allErrors: false });
const validators = new Map(); // schema name -> compiled validator
const result = { ok: false, errors: [], schemas: 0, channels: 0, messages: 0, topics: {}, chunks: 0, complete: false };
const err = (m) => { if (result.errors.length < 20) result.errors.push(m); };

function validatorFor(schema) {
  if (!validators.has(schema.name)) {
    // Foxglove types against the official schema; our own types against the schema in the file.
    const short = schema.name.replace(/^foxglove\./, "");
    const official = schema.name.startsWith("foxglove.") ? foxgloveSchemas[short] : undefined;
    if (schema.name.startsWith("foxglove.") && !official) err(`no official schema ${schema.name}`);
    const text = new TextDecoder().decode(schema.data);
    validators.set(schema.name, ajv.compile(official ?? JSON.parse(text)));
  }
  return validators.get(schema.name);
}

function checkMessage(channel, schema, data) {
  result.messages++;
  result.topics[channel.topic] = (result.topics[channel.topic] ?? 0) + 1;
  if (channel.messageEncoding !== "json") return err(`${channel.topic}: encoding ${channel.messageEncoding}`);
  let msg;
  try { msg = JSON.parse(new TextDecoder().decode(data)); } catch (e) { return err(`${channel.topic}: not JSON: ${e.message}`); }
  const v = validatorFor(schema);
  if (!v(msg)) err(`${channel.topic} (${schema.name}): ${ajv.errorsText(v.errors)}`);
}

try {
  if (mode === "indexed") {
    const readable = { size: async () => BigInt(bytes.length), read: async (o, l) => bytes.subarray(Number(o), Number(o + l)) };
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers: { zstd } });
    result.schemas = reader.schemasById.size;
    result.channels = reader.channelsById.size;
    result.chunks = reader.chunkIndexes.length;
    for await (const m of reader.readMessages()) {
      const ch = reader.channelsById.get(m.channelId);
      checkMessage(ch, reader.schemasById.get(ch.schemaId), m.data);
    }
    result.complete = true;
    if (reader.statistics && Number(reader.statistics.messageCount) !== result.messages)
      err(`statistics say ${reader.statistics.messageCount} messages, read ${result.messages}`);
    if (summaryFile) {
      // What morphnav says it wrote (summary.json "log") against what the reader found.
      const log = JSON.parse(fs.readFileSync(summaryFile, "utf8")).log;
      if (!log) err("summary.json has no log block");
      else {
        for (const k of ["schemas", "channels", "messages", "chunks"])
          if (log[k] !== result[k]) err(`${k}: summary.json says ${log[k]}, the file has ${result[k]}`);
        for (const [t, n] of Object.entries(log.topics))
          if (result.topics[t] !== n) err(`${t}: summary.json says ${n} messages, the file has ${result.topics[t] ?? 0}`);
      }
    }
  } else {
    const reader = new McapStreamReader({ decompressHandlers: { zstd }, includeChunks: true });
    reader.append(bytes);
    const schemas = new Map(), channels = new Map();
    for (let r; (r = reader.nextRecord()); ) {
      if (r.type === "Schema") schemas.set(r.id, r);
      else if (r.type === "Channel") channels.set(r.id, r);
      else if (r.type === "Chunk") result.chunks++;
      else if (r.type === "Message") {
        const ch = channels.get(r.channelId);
        if (!ch) { err(`message on unknown channel ${r.channelId}`); continue; }
        checkMessage(ch, schemas.get(ch.schemaId), r.data);
      }
    }
    result.schemas = schemas.size;
    result.channels = channels.size;
    result.complete = reader.done();
  }
} catch (e) {
  err(`reader: ${e.message}`);
}
result.ok = result.errors.length === 0;
console.log(JSON.stringify(result));
process.exit(result.ok ? 0 : 1);
