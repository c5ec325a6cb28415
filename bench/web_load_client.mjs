// The clients of bench/web_load.sh: CLIENTS parallel clients, each with one kept-alive
// connection, send REQUESTS requests each, one after the other, to an mvtrack server on
// 127.0.0.1 with the run's access cookie, and print one JSON line: requests, errors, wall
// seconds, requests/s, latency p50/p90/p99/max [ms], bytes.
//   node bench/web_load_client.mjs --url <printed URL> --clients 20 --requests 2000
//        --endpoint image|frames --cameras a,b,... --frames N
// image:  GET /api/image/<camera>/<frame>.jpg, client i on camera i mod #cameras, frames in
//         order from a start of its own (playback; several clients share a camera's video)
// frames: GET /api/frames?from=A&to=A+29 (30 frames of per-frame JSON, as the page fetches)
import http from 'node:http';

const argv = process.argv.slice(2);
const opt = {};
for (let i = 0; i < argv.length; i += 2) opt[argv[i].replace(/^--/, '')] = argv[i + 1];
const url = new URL(opt.url);
if (url.hostname !== '127.0.0.1') throw new Error(`loopback only: ${url}`);
const token = url.searchParams.get('token');
const cookie = `mvtrack_token_${url.port}=${token}`;
const clients = Number(opt.clients ?? 20);
const perClient = Number(opt.requests ?? 2000);
const cameras = (opt.cameras ?? '').split(',').filter(Boolean);
const numFrames = Number(opt.frames);
const endpoint = opt.endpoint ?? 'image';
const CHUNK = 30;

function path(client, k) {
  if (endpoint === 'frames') {
    const from = ((client * 211 + k * CHUNK) % Math.max(1, numFrames - CHUNK));
    return `/api/frames?from=${from}&to=${from + CHUNK - 1}`;
  }
  const camera = cameras[client % cameras.length];
  const frame = (Math.floor((client * numFrames) / clients) + k) % numFrames;
  return `/api/image/${encodeURIComponent(camera)}/${frame}.jpg`;
}

function get(agent, p) {
  return new Promise((resolve) => {
    const start = process.hrtime.bigint();
    const request = http.get({ host: '127.0.0.1', port: url.port, path: p, agent, headers: { cookie } }, (response) => {
      let bytes = 0;
      response.on('data', (chunk) => { bytes += chunk.length; });
      response.on('end', () => resolve({ ok: response.statusCode === 200, ms: Number(process.hrtime.bigint() - start) / 1e6, bytes }));
    });
    request.on('error', () => resolve({ ok: false, ms: Number(process.hrtime.bigint() - start) / 1e6, bytes: 0 }));
  });
}

const latencies = [];
let errors = 0;
let bytes = 0;
const started = process.hrtime.bigint();
await Promise.all(Array.from({ length: clients }, async (_, client) => {
  const agent = new http.Agent({ keepAlive: true, maxSockets: 1 });
  for (let k = 0; k < perClient; ++k) {
    const r = await get(agent, path(client, k));
    latencies.push(r.ms);
    bytes += r.bytes;
    if (!r.ok) ++errors;
  }
  agent.destroy();
}));
const seconds = Number(process.hrtime.bigint() - started) / 1e9;
latencies.sort((a, b) => a - b);
const at = (q) => latencies[Math.min(latencies.length - 1, Math.floor(q * latencies.length))];
console.log(JSON.stringify({
  endpoint, clients, requests: latencies.length, errors, seconds: +seconds.toFixed(2),
  requests_per_s: +(latencies.length / seconds).toFixed(1), p50_ms: +at(0.5).toFixed(2), p90_ms: +at(0.9).toFixed(2),
  p99_ms: +at(0.99).toFixed(2), max_ms: +latencies[latencies.length - 1].toFixed(2), mib: +(bytes / 2 ** 20).toFixed(1),
}));
