#!/usr/bin/env node
// Independent MAVLink peer for morphnav's interop test (node-mavlink 2.3.0; tests only).
//   node mavlink_peer.js receive COUNT PASSPHRASE
//       binds 127.0.0.1:0, prints {"port":N}, then one JSON line per packet it decodes;
//       exits 0 after COUNT packets (2 on a 20 s safety timeout).
//   node mavlink_peer.js send PORT PASSPHRASE IDS
//       sends one frame per message id in IDS (comma list) to 127.0.0.1:PORT: v2, then v2
//       signed, then v1 (for ids < 256); prints one JSON line per frame describing what it sent.
'use strict';
const dgram = require('dgram');
const { PassThrough } = require('stream');
const {
  MavLinkPacketSplitter, MavLinkPacketParser, MavLinkPacketSignature,
  MavLinkProtocolV1, MavLinkProtocolV2, minimal, common, ardupilotmega,
} = require('node-mavlink');

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY, ...ardupilotmega.REGISTRY };

function jsonValue(v) {
  if (typeof v === 'bigint') return v.toString();
  if (typeof v === 'number' && !Number.isFinite(v)) return null;
  if (Array.isArray(v)) return v.map(jsonValue);
  if (typeof v === 'string') return v.replace(/\0+$/, '');
  return v;
}

function fieldsOf(clazz, data) {
  const out = {};
  for (const f of clazz.FIELDS) out[f.source] = jsonValue(data[f.name]);
  return out;
}

// Deterministic values per field type, distinct per field index.
function patternValue(field, index, k) {
  const t = field.type.replace('[]', '');
  const n = index * 37 + k * 11 + 5;
  switch (t) {
    case 'char': return 'node says hi ' + index;
    case 'float': return (n % 1000) * 0.25 - 17.5;
    case 'double': return (n % 1000) * 0.125 - 3.0;
    case 'int8_t': return (n % 200) - 100;
    case 'int16_t': return (n * 131) % 60000 - 30000;
    case 'int32_t': return ((n * 104729) % 2000000000) - 1000000000;
    case 'uint64_t': return BigInt(n) * 1000000007n;
    case 'int64_t': return -BigInt(n) * 1000000007n;
    case 'uint32_t': return (n * 2654435761) % 4294967296;
    case 'uint16_t': return (n * 40503) % 65536;
    default: return n % 256;  // uint8_t, uint8_t_mavlink_version
  }
}

function makeMessage(clazz, k) {
  const m = new clazz();
  clazz.FIELDS.forEach((f, i) => {
    if (f.type.endsWith('[]') && !f.type.startsWith('char')) {
      m[f.name] = Array.from({ length: f.length }, (_, j) => patternValue(f, i * 50 + j, k));
    } else {
      m[f.name] = patternValue(f, i, k);
    }
  });
  return m;
}

function receive(count, passphrase) {
  const key = MavLinkPacketSignature.key(passphrase);
  const input = new PassThrough();
  const parser = input.pipe(new MavLinkPacketSplitter()).pipe(new MavLinkPacketParser());
  const sock = dgram.createSocket('udp4');
  let seen = 0;
  const timer = setTimeout(() => process.exit(2), 20000);
  parser.on('data', (packet) => {
    const clazz = REGISTRY[packet.header.msgid];
    const rec = {
      msgid: packet.header.msgid, seq: packet.header.seq, sysid: packet.header.sysid,
      compid: packet.header.compid, len: packet.header.payloadLength,
      magic: packet.header.magic, signed: !!packet.signature,
    };
    if (packet.signature) {
      rec.sig_ok = packet.signature.matches(key);
      rec.link_id = packet.signature.linkId;
      rec.timestamp = jsonValue(packet.signature.timestamp);
    }
    if (clazz) {
      rec.name = clazz.MSG_NAME;
      rec.fields = fieldsOf(clazz, packet.protocol.data(packet.payload, clazz));
    }
    process.stdout.write(JSON.stringify(rec) + '\n');
    if (++seen >= count) {
      clearTimeout(timer);
      sock.close();
    }
  });
  sock.on('message', (msg) => input.write(msg));
  sock.bind(0, '127.0.0.1', () => {
    process.stdout.write(JSON.stringify({ port: sock.address().port }) + '\n');
  });
}

async function send(port, passphrase, ids) {
  const key = MavLinkPacketSignature.key(passphrase);
  const sock = dgram.createSocket('udp4');
  const v2 = new MavLinkProtocolV2(7, 42);
  const v2signed = new MavLinkProtocolV2(7, 42, MavLinkProtocolV2.IFLAG_SIGNED);  // as sendSigned()
  const v1 = new MavLinkProtocolV1(7, 43);
  const frames = [];
  let seq = 0;
  ids.forEach((id, k) => {
    const clazz = REGISTRY[id];
    const msg = makeMessage(clazz, k);
    const fields = fieldsOf(clazz, msg);
    frames.push({ buf: v2.serialize(msg, seq), rec: { msgid: id, version: 2, signed: false, seq, fields } });
    seq = (seq + 1) % 256;
    // Signing timestamp: 2025-01-01 + k ms (node-mavlink takes unix ms).
    const signed = v2signed.sign(v2signed.serialize(msg, seq), 5, key, Date.UTC(2025, 0, 1) + k);
    frames.push({ buf: signed, rec: { msgid: id, version: 2, signed: true, seq, fields } });
    seq = (seq + 1) % 256;
    if (id < 256) {
      // MAVLink 1 carries base fields only.
      const base = {};
      clazz.FIELDS.forEach((f) => { if (!f.extension) base[f.source] = fields[f.source]; });
      frames.push({ buf: v1.serialize(msg, seq), rec: { msgid: id, version: 1, signed: false, seq, fields: base } });
      seq = (seq + 1) % 256;
    }
  });
  for (const f of frames) {
    await new Promise((resolve, reject) =>
      sock.send(f.buf, port, '127.0.0.1', (err) => (err ? reject(err) : resolve())));
    process.stdout.write(JSON.stringify(f.rec) + '\n');
  }
  sock.close();
}

const [mode, a, b, c] = process.argv.slice(2);
if (mode === 'receive') receive(Number(a), b);
else if (mode === 'send') send(Number(a), b, c.split(',').map(Number)).catch((e) => {
  console.error(e);
  process.exit(1);
});
else {
  console.error('usage: mavlink_peer.js receive COUNT PASSPHRASE | send PORT PASSPHRASE IDS');
  process.exit(2);
}
