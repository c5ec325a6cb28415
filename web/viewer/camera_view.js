// One camera's picture with that frame's overlays: detections (boxes), tracks (ellipse,
// centre, label) and, when shown, the ground truth (crosses). Coordinates from the server are
// pixels of the camera's full image; the canvas shows them scaled.

const CANVAS_WIDTH = 640;
const TRUTH_COLOUR = '#ffffff';

export class CameraView {
  constructor(parent, camera, index, app) {
    this.camera = camera;
    this.index = index;
    this.app = app;
    this.element = document.createElement('div');
    this.element.className = 'view';
    this.canvas = document.createElement('canvas');
    this.canvas.width = CANVAS_WIDTH;
    this.canvas.height = Math.round((CANVAS_WIDTH * camera.height) / camera.width);
    this.canvas.dataset.camera = camera.name;
    this.scale = this.canvas.width / camera.width;
    const label = document.createElement('span');
    label.className = 'label';
    label.textContent = camera.name + (camera.moving ? ' (moving)' : '') + (camera.video ? '' : ' (no video)');
    this.element.append(this.canvas, label);
    parent.append(this.element);
    this.ctx = this.canvas.getContext('2d');
    this.image = null;        // the last picture loaded
    this.imageFrame = -1;     // its frame
    this.loading = -1;        // frame being loaded
    this.wanted = -1;
    this.drawn = { tracks: [], truth: [] };
    this.canvas.addEventListener('click', (e) => this.click(e));
  }

  // Starts loading the picture of `frame` (one request at a time; the latest wins).
  load(frame) {
    const f = this.camera.video ? frame : 0;
    this.wanted = f;
    if (this.loading >= 0 || f === this.imageFrame) return;
    this.loading = f;
    const image = new Image();
    const done = () => {
      this.loading = -1;
      if (image.naturalWidth > 0) {
        this.image = image;
        this.imageFrame = f;
        this.app.redraw();
      }
      if (this.wanted !== this.imageFrame) this.load(this.wanted);
    };
    image.onload = done;
    image.onerror = done;
    image.src = `/api/image/${encodeURIComponent(this.camera.name)}/${f}.jpg`;
  }

  // Whether the picture shown is the one of `frame`.
  ready(frame) {
    return !this.camera.video || this.imageFrame === frame;
  }

  draw(frameData, options) {
    const { ctx, scale } = this;
    ctx.save();
    ctx.fillStyle = '#222';
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    if (this.image) ctx.drawImage(this.image, 0, 0, this.canvas.width, this.canvas.height);
    ctx.scale(scale, scale);
    const px = 1 / scale;  // one screen pixel in image pixels
    // A moving camera's outlines and pose come with each frame; without a pose nothing projects.
    const pose = this.camera.moving ? frameData?.mov?.find((m) => m.c === this.index) : null;
    if (options.landmarks) this.drawLandmarks(this.camera.moving ? pose?.landmarks ?? [] : this.camera.landmarks, px);
    if (this.camera.moving && frameData && !pose) {
      ctx.fillStyle = '#ffb347';
      ctx.font = `${14 * px}px system-ui, sans-serif`;
      ctx.fillText('no pose at this frame (motion-capture dropout)', 12 * px, 24 * px);
    }
    this.drawn = { tracks: [], truth: [] };
    if (frameData) {
      if (options.detections) this.drawDetections(frameData.det[this.index] ?? [], px);
      if (options.truth) this.drawTruth(frameData.gt, px);
      if (options.tracks) this.drawTracks(frameData.trk, options, px);
    }
    ctx.restore();
  }

  drawLandmarks(pieces, px) {
    const { ctx } = this;
    ctx.strokeStyle = 'rgba(255, 255, 255, 0.5)';
    ctx.lineWidth = 1.5 * px;
    for (const piece of pieces) {
      ctx.beginPath();
      piece.forEach(([u, v], i) => (i ? ctx.lineTo(u, v) : ctx.moveTo(u, v)));
      ctx.stroke();
    }
  }

  drawDetections(detections, px) {
    const { ctx } = this;
    ctx.lineWidth = 1.5 * px;
    for (const [cls, x, y, w, h, conf] of detections) {
      ctx.globalAlpha = 0.35 + 0.6 * conf;
      ctx.strokeStyle = this.app.classColour(cls);
      ctx.setLineDash([5 * px, 3 * px]);
      ctx.strokeRect(x - w / 2, y - h / 2, w, h);
    }
    ctx.setLineDash([]);
    ctx.globalAlpha = 1;
  }

  drawTruth(truth, px) {
    const { ctx } = this;
    const r = 7 * px;
    ctx.lineWidth = 2 * px;
    for (const [id, , , , pixels] of truth) {
      const p = pixels[this.index];
      if (!p) continue;
      const [u, v] = p;
      ctx.strokeStyle = 'rgba(0, 0, 0, 0.6)';
      ctx.lineWidth = 4 * px;
      this.cross(u, v, r);
      ctx.strokeStyle = TRUTH_COLOUR;
      ctx.lineWidth = 2 * px;
      this.cross(u, v, r);
      this.drawn.truth.push({ id, u, v });
    }
  }

  cross(u, v, r) {
    const { ctx } = this;
    ctx.beginPath();
    ctx.moveTo(u - r, v);
    ctx.lineTo(u + r, v);
    ctx.moveTo(u, v - r);
    ctx.lineTo(u, v + r);
    ctx.stroke();
  }

  drawTracks(tracks, options, px) {
    const { ctx } = this;
    const selected = this.app.selected;
    // The selected track last, so it lies on top.
    const ordered = [...tracks].sort((a, b) => (a[0] === selected) - (b[0] === selected));
    ctx.font = `${12 * px}px system-ui, sans-serif`;
    for (const [id, , , , numCameras, pixels] of ordered) {
      const p = pixels[this.index];
      if (!p) continue;
      const [u, v, a, b, angle] = p;
      const track = this.app.track(id);
      const colour = this.app.classColour(track ? track.class : 0);
      const isSelected = id === selected;
      const dim = selected !== null && !isSelected;
      ctx.globalAlpha = dim ? 0.35 : 1;
      if (options.ellipses && a > 0) {
        ctx.beginPath();
        ctx.ellipse(u, v, Math.max(a, px), Math.max(b, px), angle, 0, 2 * Math.PI);
        ctx.fillStyle = colour + '33';
        ctx.fill();
        ctx.strokeStyle = colour;
        ctx.lineWidth = (isSelected ? 2.5 : 1.5) * px;
        ctx.setLineDash(numCameras > 0 ? [] : [4 * px, 3 * px]);  // dashed: predicted only
        ctx.stroke();
        ctx.setLineDash([]);
      }
      ctx.beginPath();
      ctx.arc(u, v, (isSelected ? 4.5 : 3.5) * px, 0, 2 * Math.PI);
      ctx.fillStyle = colour;
      ctx.fill();
      ctx.lineWidth = (isSelected ? 2 : 1) * px;
      ctx.strokeStyle = isSelected ? '#fff' : '#000';
      ctx.stroke();
      const text = isSelected && track ? `${id} ${this.app.className(track.class)}` : `${id}`;
      ctx.lineWidth = 3 * px;
      ctx.strokeStyle = 'rgba(0, 0, 0, 0.75)';
      ctx.strokeText(text, u + 6 * px, v - 6 * px);
      ctx.fillStyle = isSelected ? '#fff' : colour;
      ctx.fillText(text, u + 6 * px, v - 6 * px);
      ctx.globalAlpha = 1;
      this.drawn.tracks.push({ id, u, v });
    }
  }

  // Selects the drawn track nearest the click (within 20 screen pixels), or deselects.
  click(event) {
    const rect = this.canvas.getBoundingClientRect();
    const u = ((event.clientX - rect.left) / rect.width) * this.camera.width;
    const v = ((event.clientY - rect.top) / rect.height) * this.camera.height;
    const limit = (20 / rect.width) * this.camera.width;
    let best = null;
    let bestDistance = limit;
    for (const t of this.drawn.tracks) {
      const d = Math.hypot(t.u - u, t.v - v);
      if (d < bestDistance) [best, bestDistance] = [t.id, d];
    }
    this.app.select(best);
  }
}
