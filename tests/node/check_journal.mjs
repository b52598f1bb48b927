#!/usr/bin/env node
// Checks a run journal (DIR/run.mcap, docs/trace.md) with the reference MCAP implementation,
// @mcap/core, never with mitl-coord's own reader, and compares it with a trace:
//
//   node check_journal.mjs JOURNAL.mcap TRACE.json [--truncated]
//
// A complete journal is read twice, by McapIndexedReader (footer, summary, chunk and message
// indexes, summary CRC) and by McapStreamReader over the whole file, and the two must agree with
// each other and with the summary's statistics and offsets. A truncated journal (a prefix of the
// file: the writer was killed) is read by McapStreamReader alone; every complete record must
// parse (chunk CRCs checked), and the reader must stop for want of bytes, never reach the end.
// TRACE.json is the run's trace.json for a complete journal, `mitl trace CUT` for a cut one.
// Every message must validate: on a foxglove.* channel against @foxglove/schemas' JSON schema
// and the schema embedded in the file, on a mitl.* channel against the embedded schema.
// Exit 0 with a one-line summary, 1 with the first problem found, 2 on bad usage.
import fs from "node:fs";
import { createRequire } from "node:module";
import path from "node:path";
import { isDeepStrictEqual, inspect } from "node:util";

import { McapIndexedReader, McapRecordBuilder, McapStreamReader } from "@mcap/core";
import Ajv from "ajv";

const require = createRequire(import.meta.url);
const foxgloveSchemas = require("@foxglove/schemas/jsonschema");

class CheckError extends Error {}
function fail(message) {
  throw new CheckError(message);
}
function show(v, max = 400) {
  const s = typeof v === "string" ? v : JSON.stringify(v, (_k, x) => (typeof x === "bigint" ? `${x}n` : x));
  return s === undefined ? String(v) : s.length > max ? `${s.slice(0, max)}...` : s;
}
/// Where two JSON values first differ, as a path, for the messages.
function firstDifference(a, b, at = "") {
  if (isDeepStrictEqual(a, b)) return undefined;
  if (Array.isArray(a) && Array.isArray(b)) {
    for (let i = 0; i < Math.min(a.length, b.length); ++i) {
      const d = firstDifference(a[i], b[i], `${at}[${i}]`);
      if (d) return d;
    }
    return `${at}: length ${a.length} vs ${b.length}`;
  }
  if (a && b && typeof a === "object" && typeof b === "object" && !Array.isArray(a) && !Array.isArray(b)) {
    for (const k of new Set([...Object.keys(a), ...Object.keys(b)])) {
      const d = firstDifference(a[k], b[k], `${at}.${k}`);
      if (d) return d;
    }
  }
  return `${at}: ${show(a, 200)} vs ${show(b, 200)}`;
}

// The journal's channels: topic -> schema name (docs/trace.md, core/src/journal/journal_schemas.cpp).
const kChannels = new Map([
  ["/mitl/run", "mitl.JournalRun"],
  ["/mitl/ticks", "mitl.TickBatch"],
  ["/mitl/round", "mitl.Round"],
  ["/mitl/end", "mitl.RunEnd"],
  ["/scene", "foxglove.SceneUpdate"],
  ["/log", "foxglove.Log"],
]);
const kFormat = "mitl-journal/1";
const kOpcodeNames = new Map([
  [0x01, "Header"], [0x02, "Footer"], [0x03, "Schema"], [0x04, "Channel"], [0x05, "Message"], [0x06, "Chunk"],
  [0x07, "MessageIndex"], [0x08, "ChunkIndex"], [0x09, "Attachment"], [0x0a, "AttachmentIndex"], [0x0b, "Statistics"],
  [0x0c, "Metadata"], [0x0d, "MetadataIndex"], [0x0e, "SummaryOffset"], [0x0f, "DataEnd"],
]);

/// Parses `bytes` (a run of records from inside the file, no magic) with @mcap/core's stream
/// reader. The reader wants a Channel record before a message: `channels` are written ahead of
/// the bytes (with @mcap/core's McapRecordBuilder) and left out of the result.
function parseRecords(bytes, what, channels = new Map()) {
  const reader = new McapStreamReader({ noMagicPrefix: true, includeChunks: true, validateCrcs: true });
  const out = [];
  try {
    if (channels.size > 0) {
      const b = new McapRecordBuilder();
      for (const c of channels.values()) b.writeChannel(c);
      reader.append(b.buffer.slice());
      for (let i = 0; i < channels.size; ++i) reader.nextRecord();
    }
    reader.append(bytes);
    for (let r; (r = reader.nextRecord()); ) out.push(r);
  } catch (e) {
    fail(`@mcap/core McapStreamReader rejected ${what}: ${e.message}`);
  }
  if (reader.bytesRemaining() !== 0) fail(`${what}: ${reader.bytesRemaining()} bytes do not form a whole record`);
  return out;
}

/// Everything McapStreamReader gives for the whole of `bytes`, with the sections told apart.
function streamRead(bytes) {
  const reader = new McapStreamReader({ includeChunks: true, validateCrcs: true });
  const s = {
    records: 0, header: undefined, schemas: new Map(), channels: new Map(), messages: [], chunks: [],
    messageIndexes: [], dataEnd: undefined, summary: { schemas: new Map(), channels: new Map(), statistics: [],
      chunkIndexes: [], summaryOffsets: [], other: [] }, footer: undefined, done: false, pending: 0,
  };
  let last = "the start";
  try {
    reader.append(bytes);
    for (let r; (r = reader.nextRecord()); ) {
      ++s.records;
      last = r.type;
      if (s.records === 1 && r.type !== "Header") fail(`the first record is a ${r.type}, not the Header`);
      if (s.footer) fail(`a ${r.type} record after the Footer`);
      if (s.dataEnd) {
        // The summary section.
        switch (r.type) {
          case "Schema": s.summary.schemas.set(r.id, r); break;
          case "Channel": s.summary.channels.set(r.id, r); break;
          case "Statistics": s.summary.statistics.push(r); break;
          case "ChunkIndex": s.summary.chunkIndexes.push(r); break;
          case "SummaryOffset": s.summary.summaryOffsets.push(r); break;
          case "Footer": s.footer = r; break;
          case "Header": case "Message": case "Chunk": case "MessageIndex": case "DataEnd":
            fail(`a ${r.type} record in the summary section (after DataEnd)`);
            break;
          default: s.summary.other.push(r);
        }
        continue;
      }
      switch (r.type) {
        case "Header": s.header = r; break;
        case "Schema": {
          const prev = s.schemas.get(r.id);
          if (prev && !isDeepStrictEqual(prev, r)) fail(`two different Schema records with id ${r.id}`);
          if (r.id === 0) fail(`a Schema record with id 0 (reserved: no schema)`);
          s.schemas.set(r.id, r);
          break;
        }
        case "Channel":
          if (r.schemaId !== 0 && !s.schemas.has(r.schemaId))
            fail(`Channel ${r.id} (${r.topic}) refers to schema ${r.schemaId} before any Schema record with that id`);
          s.channels.set(r.id, r);
          break;
        case "Message": s.messages.push(r); break;
        case "Chunk": s.chunks.push(r); break;
        case "MessageIndex": s.messageIndexes.push(r); break;
        case "DataEnd": s.dataEnd = r; break;
        case "Footer": s.footer = r; break;  // a file without a summary
        default: break;  // attachments, metadata, unknown opcodes: allowed, unused
      }
    }
  } catch (e) {
    if (e instanceof CheckError) throw e;
    fail(`@mcap/core McapStreamReader rejected the journal after ${s.records} records (last: ${last}): ${e.message}`);
  }
  s.done = reader.done();
  s.pending = reader.bytesRemaining();
  return s;
}

/// IReadable (@mcap/core) over a file.
async function fileReadable(file) {
  const fh = await fs.promises.open(file, "r");
  const size = BigInt((await fh.stat()).size);
  return {
    fh,
    size: async () => size,
    read: async (offset, length) => {
      if (offset < 0n || length < 0n || offset + length > size)
        throw new Error(`read of ${length} bytes at ${offset} outside the file (${size} bytes)`);
      const buf = Buffer.alloc(Number(length));
      let done = 0;
      while (done < buf.length) {
        const { bytesRead } = await fh.read(buf, done, buf.length - done, Number(offset) + done);
        if (bytesRead === 0) throw new Error(`short read at ${Number(offset) + done}`);
        done += bytesRead;
      }
      return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
    },
  };
}

/// A canonical order for comparing the messages of two readers.
function messageOrder(a, b) {
  return a.channelId - b.channelId || (a.sequence - b.sequence) ||
    (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 : 0) ||
    (a.publishTime < b.publishTime ? -1 : a.publishTime > b.publishTime ? 1 : 0);
}
function sameMessage(a, b) {
  return a.channelId === b.channelId && a.sequence === b.sequence && a.logTime === b.logTime &&
    a.publishTime === b.publishTime && Buffer.from(a.data).equals(Buffer.from(b.data));
}

/// The complete journal through McapIndexedReader, against what the stream reader saw.
async function indexedCheck(file, bytes, s) {
  const readable = await fileReadable(file);
  try {
    let ir;
    try {
      ir = await McapIndexedReader.Initialize({ readable });
    } catch (e) {
      fail(`@mcap/core McapIndexedReader.Initialize rejected the journal: ${e.message}`);
    }
    if (!isDeepStrictEqual(ir.header, s.header)) fail(`the indexed reader's Header ${show(ir.header)} differs from the stream's`);
    if (!isDeepStrictEqual(ir.footer, s.footer)) fail(`the indexed reader's Footer differs from the stream's`);
    // The summary repeats the data section's schemas and channels, unchanged.
    for (const [what, summary, data] of [["Schema", ir.schemasById, s.schemas], ["Channel", ir.channelsById, s.channels]]) {
      if (summary.size !== data.size)
        fail(`the summary has ${summary.size} ${what} records, the data section ${data.size}`);
      for (const [id, r] of data)
        if (!isDeepStrictEqual(summary.get(id), r)) fail(`the summary's ${what} ${id} differs from the data section's`);
    }
    // Statistics.
    const st = ir.statistics;
    if (!st) fail("no Statistics record in the summary");
    const counts = new Map();
    let minT, maxT;
    for (const m of s.messages) {
      counts.set(m.channelId, (counts.get(m.channelId) ?? 0n) + 1n);
      if (minT === undefined || m.logTime < minT) minT = m.logTime;
      if (maxT === undefined || m.logTime > maxT) maxT = m.logTime;
    }
    const expect = {
      messageCount: BigInt(s.messages.length), schemaCount: s.schemas.size, channelCount: s.channels.size,
      attachmentCount: 0, metadataCount: 0, chunkCount: s.chunks.length, messageStartTime: minT ?? 0n, messageEndTime: maxT ?? 0n,
    };
    for (const [k, v] of Object.entries(expect))
      if (st[k] !== v) fail(`Statistics.${k} is ${show(st[k])}, the file holds ${show(v)}`);
    for (const [ch, n] of counts)
      if (st.channelMessageCounts.get(ch) !== n)
        fail(`Statistics.channel_message_counts[${ch}] is ${show(st.channelMessageCounts.get(ch))}, the file holds ${n}`);
    for (const [ch, n] of st.channelMessageCounts)
      if ((counts.get(ch) ?? 0n) !== n) fail(`Statistics.channel_message_counts[${ch}] is ${n}, the file holds ${counts.get(ch) ?? 0n}`);
    // Chunk indexes: one per chunk, in file order, pointing at the chunk and its message indexes.
    if (ir.chunkIndexes.length !== s.chunks.length)
      fail(`${ir.chunkIndexes.length} ChunkIndex records for ${s.chunks.length} chunks`);
    ir.chunkIndexes.forEach((ci, i) => {
      const c = s.chunks[i];
      const where = `ChunkIndex ${i} (chunk at ${ci.chunkStartOffset})`;
      if (ci.messageStartTime !== c.messageStartTime || ci.messageEndTime !== c.messageEndTime)
        fail(`${where}: times ${ci.messageStartTime}..${ci.messageEndTime}, the chunk says ${c.messageStartTime}..${c.messageEndTime}`);
      if (ci.compression !== c.compression || ci.uncompressedSize !== c.uncompressedSize ||
          ci.compressedSize !== BigInt(c.records.byteLength))
        fail(`${where}: compression/sizes ${show([ci.compression, ci.compressedSize, ci.uncompressedSize])} differ from the chunk's ` +
             show([c.compression, c.records.byteLength, c.uncompressedSize]));
      const start = Number(ci.chunkStartOffset), len = Number(ci.chunkLength);
      const recs = parseRecords(bytes.subarray(start, start + len), `${where}: the bytes chunk_start_offset..+chunk_length`,
                                ir.channelsById);
      if (recs.length === 0 || recs[0].type !== "Chunk" || recs.filter((r) => r.type === "Chunk").length !== 1)
        fail(`${where}: chunk_start_offset..+chunk_length is not exactly one Chunk record`);
      if (!isDeepStrictEqual(recs[0], c)) fail(`${where}: points at a chunk other than chunk ${i} of the file`);
      const offsets = [...ci.messageIndexOffsets.values()];
      if (offsets.length > 0) {
        const first = offsets.reduce((a, b) => (a < b ? a : b));
        if (first !== ci.chunkStartOffset + ci.chunkLength)
          fail(`${where}: the message indexes start at ${first}, not right after the chunk (${ci.chunkStartOffset + ci.chunkLength})`);
        const end = Number(first + ci.messageIndexLength);
        const idx = parseRecords(bytes.subarray(Number(first), end), `${where}: its message index records (message_index_length)`);
        if (idx.some((r) => r.type !== "MessageIndex")) fail(`${where}: message_index_length covers records other than MessageIndex`);
        if (idx.length !== ci.messageIndexOffsets.size)
          fail(`${where}: ${ci.messageIndexOffsets.size} message index offsets for ${idx.length} MessageIndex records`);
        for (const [ch, off] of ci.messageIndexOffsets) {
          const one = parseRecords(bytes.subarray(Number(off), end), `${where}: the message index of channel ${ch}`);
          if (one[0]?.type !== "MessageIndex" || one[0].channelId !== ch)
            fail(`${where}: message_index_offsets[${ch}] = ${off} does not point at channel ${ch}'s MessageIndex`);
        }
      }
    });
    // Summary offsets: each names a group of records of its opcode.
    const footerOffset = bytes.length - 8 - (1 + 8 + 8 + 8 + 4);
    const offsetRecs = parseRecords(bytes.subarray(Number(ir.footer.summaryOffsetStart), footerOffset), "the summary offset section");
    if (offsetRecs.some((r) => r.type !== "SummaryOffset")) fail("the summary offset section holds records other than SummaryOffset");
    for (const so of offsetRecs) {
      const name = kOpcodeNames.get(so.groupOpcode) ?? `opcode ${so.groupOpcode}`;
      const start = Number(so.groupStart);
      if (start < Number(ir.footer.summaryStart) || start + Number(so.groupLength) > Number(ir.footer.summaryOffsetStart))
        fail(`SummaryOffset for ${name}: ${so.groupStart}..+${so.groupLength} is outside the summary section`);
      const recs = parseRecords(bytes.subarray(start, start + Number(so.groupLength)), `the SummaryOffset group of ${name}`);
      if (recs.length === 0 || recs.some((r) => r.type !== name)) fail(`the SummaryOffset group of ${name} holds other records`);
      const expected = { Schema: ir.schemasById.size, Channel: ir.channelsById.size, Statistics: 1, ChunkIndex: ir.chunkIndexes.length }[name];
      if (expected !== undefined && recs.length !== expected)
        fail(`the SummaryOffset group of ${name} holds ${recs.length} records, the summary ${expected}`);
    }
    // The messages through the indexes: the same as the stream's, each once.
    const indexed = [];
    try {
      for await (const m of ir.readMessages()) indexed.push(m);
    } catch (e) {
      fail(`@mcap/core McapIndexedReader.readMessages failed after ${indexed.length} messages: ${e.message}`);
    }
    for (let i = 1; i < indexed.length; ++i)
      if (indexed[i].logTime < indexed[i - 1].logTime) fail(`readMessages() went back in log time at message ${i}`);
    if (indexed.length !== s.messages.length)
      fail(`the indexed reader finds ${indexed.length} messages, the stream reader ${s.messages.length}`);
    const a = [...indexed].sort(messageOrder), b = [...s.messages].sort(messageOrder);
    for (let i = 0; i < a.length; ++i)
      if (!sameMessage(a[i], b[i]))
        fail(`the indexed and stream readers disagree: channel ${a[i].channelId} seq ${a[i].sequence} at ${a[i].logTime} ` +
             `vs channel ${b[i].channelId} seq ${b[i].sequence} at ${b[i].logTime}`);
    return { chunks: ir.chunkIndexes.length, indexed: indexed.length };
  } finally {
    await readable.fh.close();
  }
}

/// A path of the trace as its changes ([tick,row,col] from tick 0), from either form.
function pathChanges(p, robot) {
  if (Array.isArray(p)) {  // the dense form: one [row, col] per tick
    const out = [];
    p.forEach((c, t) => {
      if (t === 0 || c[0] !== p[t - 1][0] || c[1] !== p[t - 1][1]) out.push([t, c[0], c[1]]);
    });
    return { ticks: p.length, changes: out };
  }
  if (!p || !Number.isInteger(p.ticks) || !Array.isArray(p.changes)) fail(`trace: robots.${robot}.path is not a path`);
  return p;
}

function timeOf(tick, k) {
  const t = BigInt(tick), kk = BigInt(k);
  const sec = t / kk, nsec = ((t % kk) * 1000000000n) / kk;
  return { sec, nsec, ns: sec * 1000000000n + nsec };
}

async function main() {
  const args = process.argv.slice(2);
  const truncated = args.includes("--truncated");
  const files = args.filter((a) => a !== "--truncated");
  if (files.length !== 2 || args.some((a) => a.startsWith("--") && a !== "--truncated")) {
    console.error("usage: node check_journal.mjs JOURNAL.mcap TRACE.json [--truncated]");
    process.exit(2);
  }
  const [journalFile, traceFile] = files;
  let bytes, trace;
  try {
    bytes = new Uint8Array(fs.readFileSync(journalFile));
  } catch (e) {
    fail(`cannot read the journal: ${e.message}`);
  }
  try {
    trace = JSON.parse(fs.readFileSync(traceFile, "utf8"));
  } catch (e) {
    fail(`${traceFile}: ${e.message}`);
  }
  if (!trace || typeof trace !== "object" || !trace.robots || !Array.isArray(trace.events))
    fail(`${traceFile}: not a trace (no robots or events)`);

  // ---- MCAP structure ----
  const s = streamRead(bytes);
  let readerNote;
  if (truncated) {
    if (s.done) fail("--truncated, but McapStreamReader read the journal to its footer and trailing magic: it is complete");
    readerNote = `stream reader stopped for want of bytes after ${s.records} records` +
      (s.pending ? `, ${s.pending} bytes of an unfinished record left` : ", at a record boundary");
  } else {
    if (!s.done)
      fail(`McapStreamReader did not reach the end of the file: incomplete after ${s.records} records, ` +
           `${s.pending} bytes left unparsed (truncated? pass --truncated)`);
    if (!s.dataEnd) fail("no DataEnd record");
    if (!s.footer) fail("no Footer record");
  }
  if (!s.header) fail("no Header record");
  if (!s.header.library.startsWith("mitl-coord")) fail(`Header.library is ${show(s.header.library)}, not mitl-coord's`);

  // Schemas and channels.
  const schemaByName = new Map();
  for (const sc of s.schemas.values()) {
    if (schemaByName.has(sc.name)) fail(`two schemas named ${sc.name}`);
    schemaByName.set(sc.name, sc);
    if (![...kChannels.values()].includes(sc.name)) fail(`unexpected schema ${sc.name}`);
    if (sc.encoding !== "jsonschema") fail(`schema ${sc.name}: encoding ${show(sc.encoding)}, not jsonschema`);
  }
  const topicOf = new Map();
  const channelByTopic = new Map();
  for (const c of s.channels.values()) {
    if (channelByTopic.has(c.topic)) fail(`two channels on ${c.topic}`);
    const want = kChannels.get(c.topic);
    if (!want) fail(`unexpected channel ${c.topic}`);
    const sc = s.schemas.get(c.schemaId);
    if (!sc || sc.name !== want) fail(`channel ${c.topic}: schema ${sc ? sc.name : c.schemaId}, not ${want}`);
    if (c.messageEncoding !== "json") fail(`channel ${c.topic}: message encoding ${show(c.messageEncoding)}, not json`);
    channelByTopic.set(c.topic, c);
    topicOf.set(c.id, c.topic);
  }
  for (const [topic, name] of kChannels) {
    if (!schemaByName.has(name)) fail(`no schema ${name}`);
    if (!channelByTopic.has(topic)) fail(`no channel ${topic}`);
  }

  // Validators: the schema texts in the file (strict: they are ours) and Foxglove's published ones.
  const ajvOwn = new Ajv({ strict: true, allErrors: true });
  const ajvFoxglove = new Ajv({ allErrors: true });
  const validators = new Map();  // schema id -> [[what, validate], ...]
  for (const sc of s.schemas.values()) {
    let text, own;
    try {
      text = new TextDecoder("utf-8", { fatal: true }).decode(sc.data);
      own = ajvOwn.compile(JSON.parse(text));
    } catch (e) {
      fail(`schema ${sc.name}: the embedded JSON schema does not compile: ${e.message}`);
    }
    const list = [[`the embedded schema ${sc.name}`, own]];
    if (sc.name.startsWith("foxglove.")) {
      const ref = foxgloveSchemas[sc.name.slice("foxglove.".length)];
      if (!ref) fail(`@foxglove/schemas/jsonschema has no schema ${sc.name.slice("foxglove.".length)}`);
      list.push([`@foxglove/schemas ${sc.name}`, ajvFoxglove.compile(ref)]);
    }
    validators.set(sc.id, list);
  }

  // ---- the messages, in file order ----
  const utf8 = new TextDecoder("utf-8", { fatal: true });
  const byTopic = new Map([...kChannels.keys()].map((t) => [t, []]));
  const order = [];  // topics in file order
  for (const m of s.messages) {
    const c = s.channels.get(m.channelId);
    const where = `message ${m.sequence} on ${c.topic} (log time ${m.logTime})`;
    let value;
    try {
      value = JSON.parse(utf8.decode(m.data));
    } catch (e) {
      fail(`${where}: not JSON: ${e.message}`);
    }
    for (const [what, validate] of validators.get(c.schemaId)) {
      if (!validate(value)) fail(`${where} does not validate against ${what}: ${ajvOwn.errorsText(validate.errors)}`);
    }
    byTopic.get(c.topic).push({ m, value });
    order.push(c.topic);
  }

  // /mitl/run
  const runs = byTopic.get("/mitl/run");
  if (runs.length !== 1) fail(`${runs.length} messages on /mitl/run, not one`);
  const run = runs[0].value;
  if (order[0] !== "/mitl/run") fail(`the first message is on ${order[0]}, not /mitl/run`);
  if (run.format !== kFormat) fail(`/mitl/run: format ${show(run.format)}, not ${kFormat}`);
  const roster = run.roster;
  if (!isDeepStrictEqual(roster, Object.keys(trace.robots)))
    fail(`/mitl/run roster ${show(roster)} is not the trace's robots in order ${show(Object.keys(trace.robots))}`);
  if (run.ticks_per_unit !== trace.ticks_per_unit)
    fail(`/mitl/run ticks_per_unit ${run.ticks_per_unit}, the trace's ${trace.ticks_per_unit}`);
  if (run.exchange !== trace.exchange) fail(`/mitl/run exchange ${run.exchange}, the trace's ${trace.exchange}`);
  if (run.agile_strategy !== (trace.agile_strategy ?? "partition"))
    fail(`/mitl/run agile_strategy ${run.agile_strategy}, the trace's ${trace.agile_strategy ?? "(absent: partition)"}`);
  const K = run.ticks_per_unit;

  // /mitl/ticks: consecutive batches.
  const batches = byTopic.get("/mitl/ticks");
  let lastTo = 0;
  const events = [];
  const moves = roster.map(() => []);
  batches.forEach(({ m, value: b }, i) => {
    const where = `/mitl/ticks batch ${i} (${b.from}..${b.to})`;
    if (b.from !== lastTo + 1) fail(`${where}: from ${b.from}, expected ${lastTo + 1} (batches must be consecutive from 1)`);
    if (b.to < b.from) fail(`${where}: to < from`);
    if (m.logTime !== timeOf(b.to, K).ns) fail(`${where}: log time ${m.logTime}, expected that of tick ${b.to} (${timeOf(b.to, K).ns})`);
    let prev = b.from;
    for (const mv of b.moves) {
      const [t, r, row, col] = mv;
      if (t < prev || t > b.to) fail(`${where}: move ${show(mv)} out of order or outside the batch`);
      if (!(r >= 0 && r < roster.length)) fail(`${where}: move ${show(mv)}: no robot ${r} in the roster`);
      prev = t;
      moves[r].push([t, row, col]);
    }
    // The events an advance to tick t records are of ticks t-1 (the reports of the decisions
    // taken at t-1, the plans of tick 0 with the advance to 1) and t: a batch's start at from-1.
    for (const e of b.events) {
      const prevEvent = Math.max(b.from - 1, events.length ? events[events.length - 1].tick : 0);
      if (e.tick < prevEvent || e.tick > b.to)
        fail(`${where}: event ${show(e)} out of order or outside the batch (ticks ${prevEvent}..${b.to})`);
      events.push(e);
    }
    lastTo = b.to;
  });
  if (lastTo > run.end_tick) fail(`the batches reach tick ${lastTo}, past /mitl/run end_tick ${run.end_tick}`);

  // /mitl/end
  const ends = byTopic.get("/mitl/end");
  if (ends.length > 1) fail(`${ends.length} messages on /mitl/end`);
  if (!truncated && ends.length !== 1) fail("no /mitl/end message in a complete journal");
  const end = ends[0]?.value;
  if (end) {
    if (order[order.length - 1] !== "/mitl/end") fail("/mitl/end is not the last message");
    if (!isDeepStrictEqual(end.verdict, trace.verdict))
      fail(`/mitl/end verdict differs from the trace's: ${firstDifference(end.verdict, trace.verdict, "verdict")}`);
    if (end.ticks !== lastTo + 1) fail(`/mitl/end ticks ${end.ticks}, but the batches end at tick ${lastTo}`);
    if (ends[0].m.logTime !== timeOf(lastTo, K).ns) fail(`/mitl/end log time ${ends[0].m.logTime}, expected that of tick ${lastTo}`);
  }
  // docs/trace.md: /mitl/end's run is trace.json's (a rebuilt trace adds what it knows of the cut).
  if (!truncated && !isDeepStrictEqual(end.run, trace.run))
    fail(`/mitl/end run differs from the trace's: ${firstDifference(end.run, trace.run, "run")}`);
  if (truncated && !end && trace.truncated !== true) fail("the journal has no /mitl/end but the trace does not say truncated: true");
  if (!truncated && trace.truncated === true) fail("a complete journal but the trace says truncated: true");

  // (a) events: the batches' events are the trace's up to the last batch.
  const covered = batches.length === 0 ? [] : trace.events.filter((e) => e.tick <= lastTo);
  if (!isDeepStrictEqual(events, covered))
    fail(`the /mitl/ticks events differ from the trace's events up to tick ${lastTo}: ${firstDifference(events, covered, "events")}`);
  // A complete journal holds every event; a cut one is what `mitl trace` rebuilt from: nothing beyond.
  if (covered.length !== trace.events.length)
    fail(`the trace has ${trace.events.length - covered.length} events after tick ${lastTo}, the last the journal holds`);

  // (b) paths: the start cells plus the moves are the trace's paths up to the last batch.
  roster.forEach((name, i) => {
    const robot = trace.robots[name];
    const p = pathChanges(robot.path, name);
    if (p.ticks !== lastTo + 1) fail(`robots.${name}.path.ticks is ${p.ticks}, but the journal ends at tick ${lastTo}`);
    const rebuilt = [[0, robot.start[0], robot.start[1]], ...moves[i]];
    const want = p.changes.filter((c) => c[0] <= lastTo);
    if (!isDeepStrictEqual(rebuilt, want))
      fail(`robot ${name}: start + moves differ from the trace's path: ${firstDifference(rebuilt, want, `robots.${name}.path.changes`)}`);
  });

  // (c) one /log per event, in order, at the event's time.
  const logs = byTopic.get("/log");
  if (logs.length !== events.length) fail(`${logs.length} /log messages for ${events.length} events`);
  logs.forEach(({ m, value }, i) => {
    const t = timeOf(events[i].tick, K);
    if (BigInt(value.timestamp.sec) !== t.sec || BigInt(value.timestamp.nsec) !== t.nsec)
      fail(`/log ${i}: timestamp ${show(value.timestamp)}, expected {sec: ${t.sec}, nsec: ${t.nsec}} (tick ${events[i].tick}, ${K} ticks per unit)`);
    if (m.logTime !== t.ns) fail(`/log ${i}: log time ${m.logTime}, expected ${t.ns} (tick ${events[i].tick})`);
  });

  // ---- the indexes of a complete journal ----
  let indexNote = "";
  if (!truncated) {
    const r = await indexedCheck(journalFile, bytes, s);
    indexNote = `; indexed reader: ${r.chunks} chunks, ${r.indexed} messages, same as the stream reader`;
  }
  console.log(`check_journal: OK ${path.basename(journalFile)} (${truncated ? "truncated" : "complete"}, ${bytes.length} bytes): ` +
    `${s.messages.length} messages, ${batches.length} tick batches to tick ${lastTo}, ${events.length} events, ` +
    `${roster.length} paths, ${byTopic.get("/scene").length} scenes, ${byTopic.get("/mitl/round").length} rounds, ` +
    `${end ? "/mitl/end verdict matches" : "no /mitl/end"}; ${truncated ? readerNote : "stream reader reached the end"}${indexNote}`);
}

main().catch((e) => {
  if (e instanceof CheckError) {
    console.error(`check_journal: ${process.argv[2]}: ${e.message}`);
  } else {
    console.error(`check_journal: ${process.argv[2]}: unexpected error: ${e && e.stack ? e.stack : inspect(e)}`);
  }
  process.exit(1);
});
