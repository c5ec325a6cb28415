// Per-frame data (detections, tracks, truth; see src/mvtrack/ui/viewer_data.h) fetched from
// /api/frames in chunks and kept in a small LRU, with the next chunk prefetched during play.

const CHUNK = 120;        // frames per request
const MAX_CHUNKS = 48;    // chunks kept (≈ 3 minutes at 30 fps)

export class FrameStore {
  constructor(numFrames, onChunk) {
    this.numFrames = numFrames;
    this.onChunk = onChunk;  // called with (from, to) when a chunk arrives
    this.chunks = new Map(); // chunk index → array of frames, or a pending Promise
  }

  // The frame's data, or null while its chunk is loading (the chunk is requested).
  get(frame) {
    const index = Math.floor(frame / CHUNK);
    const chunk = this.chunks.get(index);
    if (Array.isArray(chunk)) {
      this.chunks.delete(index);  // re-insert: most recently used last
      this.chunks.set(index, chunk);
      if (frame % CHUNK > CHUNK / 2) this.request(index + 1);
      return chunk[frame - index * CHUNK] ?? null;
    }
    this.request(index);
    return null;
  }

  request(index) {
    const from = index * CHUNK;
    if (from >= this.numFrames || from < 0 || this.chunks.has(index)) return;
    const to = Math.min(this.numFrames - 1, from + CHUNK - 1);
    const pending = fetch(`/api/frames?from=${from}&to=${to}`)
      .then((r) => (r.ok ? r.json() : Promise.reject(new Error(`frames ${from}-${to}: HTTP ${r.status}`))))
      .then((frames) => {
        this.chunks.set(index, frames);
        while (this.chunks.size > MAX_CHUNKS) this.chunks.delete(this.chunks.keys().next().value);
        this.onChunk(from, to);
      })
      .catch((error) => {
        this.chunks.delete(index);
        console.error(error);
      });
    this.chunks.set(index, pending);
  }
}
