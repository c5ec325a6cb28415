// Top-down map (x right, y up): landmark outlines, cameras with their field of view, every
// track's path (the selected one bold), the truth's paths when shown, and the current
// positions. A moving camera (a head camera) is drawn at its pose of the frame, with its path.

const MARGIN_PX = 18;
const GRID_M = 0.5;
const CAMERA_COLOUR = '#4aa3ff';
const MOVING_COLOUR = '#5ce1b5';

export class MapView {
  constructor(canvas, summary, app) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.summary = summary;
    this.app = app;
    this.fit();
    // The field of view is drawn out to the landmarks' centre (else 1.5 m): a camera looking
    // down to their mean height, one looking across to their centre's depth.
    const points = summary.landmarks.flatMap((g) => g.points);
    const mean = (k) => points.reduce((a, p) => a + p[k], 0) / points.length;
    this.centroid = points.length ? [mean(0), mean(1), mean(2)] : null;
    this.current = [];  // [{id, x, y}] of the frame drawn, screen pixels
    canvas.addEventListener('click', (e) => this.click(e));
  }

  // World bounds of the landmarks and the cameras, with the same scale on both axes.
  fit() {
    const xs = [];
    const ys = [];
    for (const g of this.summary.landmarks) for (const [x, y] of g.points) (xs.push(x), ys.push(y));
    for (const c of this.summary.cameras) (xs.push(c.centre[0]), ys.push(c.centre[1]));
    if (!xs.length) (xs.push(-1, 1), ys.push(-1, 1));
    const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
    const w = this.canvas.width - 2 * MARGIN_PX;
    const h = this.canvas.height - 2 * MARGIN_PX;
    this.scale = Math.min(w / Math.max(x1 - x0, 1e-3), h / Math.max(y1 - y0, 1e-3));
    this.cx = (x0 + x1) / 2;
    this.cy = (y0 + y1) / 2;
  }

  toScreen(x, y) {
    return [this.canvas.width / 2 + (x - this.cx) * this.scale, this.canvas.height / 2 - (y - this.cy) * this.scale];
  }

  draw(frameData, options) {
    const { ctx } = this;
    ctx.fillStyle = '#17181b';
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    this.drawGrid();
    for (const g of this.summary.landmarks) this.polyline(g.outline, true, '#6a6e7a', '#2b2d33');
    for (const c of this.summary.cameras) if (!c.moving) this.drawCamera(c, c.centre, c.corners);
    const selected = this.app.selected;
    if (options.truth)
      for (const t of this.summary.truth) this.path(t.path, 'rgba(255, 255, 255, 0.35)', 1, [3, 3]);
    // Motion-capture reference bodies (sSSStTT.mocap.motive.csv), dashed orange.
    for (const r of this.summary.reference || []) this.path(r.path, 'rgba(255, 170, 60, 0.8)', 1.2, [5, 3]);
    for (const t of this.summary.tracks)
      if (t.id !== selected) this.path(t.path, this.app.classColour(t.class) + (selected === null ? '80' : '30'), 1.2);
    const chosen = this.app.track(selected);
    if (chosen) this.path(chosen.path, this.app.classColour(chosen.class), 3);
    // Moving cameras over the paths: where the head went (dotted) and where it is now.
    this.summary.cameras.forEach((c, i) => {
      if (!c.moving) return;
      this.path(c.path, MOVING_COLOUR + '70', 1, [2, 3]);
      const pose = frameData?.mov?.find((m) => m.c === i);
      if (pose) this.drawCamera(c, pose.centre, pose.corners);
    });
    this.current = [];
    if (!frameData) return;
    if (options.truth)
      for (const [, x, y] of frameData.gt) {
        const [u, v] = this.toScreen(x, y);
        ctx.strokeStyle = '#fff';
        ctx.lineWidth = 1.5;
        ctx.beginPath();
        ctx.moveTo(u - 4, v - 4);
        ctx.lineTo(u + 4, v + 4);
        ctx.moveTo(u - 4, v + 4);
        ctx.lineTo(u + 4, v - 4);
        ctx.stroke();
      }
    for (const [id, x, y] of frameData.trk) {
      const [u, v] = this.toScreen(x, y);
      const track = this.app.track(id);
      ctx.beginPath();
      ctx.arc(u, v, id === selected ? 6 : 4, 0, 2 * Math.PI);
      ctx.fillStyle = this.app.classColour(track ? track.class : 0);
      ctx.fill();
      ctx.strokeStyle = id === selected ? '#fff' : '#000';
      ctx.lineWidth = id === selected ? 2 : 1;
      ctx.stroke();
      this.current.push({ id, u, v });
    }
  }

  drawGrid() {
    const { ctx } = this;
    const [xa, ya] = this.fromScreen(0, this.canvas.height);
    const [xb, yb] = this.fromScreen(this.canvas.width, 0);
    ctx.strokeStyle = '#222429';
    ctx.lineWidth = 1;
    ctx.beginPath();
    for (let x = Math.ceil(xa / GRID_M) * GRID_M; x <= xb; x += GRID_M) {
      const [u] = this.toScreen(x, 0);
      ctx.moveTo(u, 0);
      ctx.lineTo(u, this.canvas.height);
    }
    for (let y = Math.ceil(ya / GRID_M) * GRID_M; y <= yb; y += GRID_M) {
      const [, v] = this.toScreen(0, y);
      ctx.moveTo(0, v);
      ctx.lineTo(this.canvas.width, v);
    }
    ctx.stroke();
    // Scale bar: 1 m.
    ctx.fillStyle = '#9a9ca3';
    ctx.fillRect(10, this.canvas.height - 12, this.scale, 2);
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillText('1 m', 14 + this.scale, this.canvas.height - 8);
  }

  fromScreen(u, v) {
    return [this.cx + (u - this.canvas.width / 2) / this.scale, this.cy - (v - this.canvas.height / 2) / this.scale];
  }

  polyline(points, closed, stroke, fill) {
    if (points.length < 2) return;
    const { ctx } = this;
    ctx.beginPath();
    points.forEach(([x, y], i) => {
      const [u, v] = this.toScreen(x, y);
      i ? ctx.lineTo(u, v) : ctx.moveTo(u, v);
    });
    if (closed) ctx.closePath();
    if (fill) ((ctx.fillStyle = fill), ctx.fill());
    ctx.strokeStyle = stroke;
    ctx.lineWidth = 1.5;
    ctx.stroke();
  }

  path(points, colour, width, dash = []) {
    const { ctx } = this;
    ctx.beginPath();
    points.forEach(([, x, y], i) => {
      const [u, v] = this.toScreen(x, y);
      i ? ctx.lineTo(u, v) : ctx.moveTo(u, v);
    });
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.setLineDash(dash);
    ctx.stroke();
    ctx.setLineDash([]);
  }

  // A camera at `centre` with its field of view: the rays through its image corners
  // (`corners`, unit depth) out to the depth of the landmarks' centre, seen from above.
  drawCamera(camera, centre, corners) {
    const { ctx } = this;
    const [u, v] = this.toScreen(centre[0], centre[1]);
    const forward = corners.reduce((a, d) => [a[0] + d[0] / 4, a[1] + d[1] / 4, a[2] + d[2] / 4], [0, 0, 0]);
    let depth = 1.5;
    if (this.centroid) {
      const along = (this.centroid[0] - centre[0]) * forward[0] + (this.centroid[1] - centre[1]) * forward[1];
      const norm2 = forward[0] ** 2 + forward[1] ** 2;
      const below = centre[2] - this.centroid[2];
      if (forward[2] < -0.5 && below > 0) depth = below / -forward[2];
      else if (norm2 > 1e-6) depth = along / norm2;
      depth = Math.min(Math.max(depth, 0.3), 6);
    }
    const ends = corners.map((d) => this.toScreen(centre[0] + d[0] * depth, centre[1] + d[1] * depth));
    ctx.beginPath();
    ctx.moveTo(...ends[0]);
    for (const e of ends.slice(1)) ctx.lineTo(...e);
    ctx.closePath();
    const colour = camera.moving ? MOVING_COLOUR : CAMERA_COLOUR;
    ctx.fillStyle = colour + (camera.moving ? '30' : '0c');
    ctx.fill();
    ctx.beginPath();
    for (const e of ends) (ctx.moveTo(u, v), ctx.lineTo(...e));
    ctx.strokeStyle = colour + (camera.moving ? 'cc' : '40');
    ctx.lineWidth = 1;
    ctx.stroke();
    ctx.beginPath();
    ctx.arc(u, v, camera.moving ? 5 : 4, 0, 2 * Math.PI);
    ctx.fillStyle = colour;
    ctx.fill();
    ctx.fillStyle = '#9a9ca3';
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillText(camera.name, Math.min(u + 8, this.canvas.width - 70), Math.max(v - 6, 12));
  }

  click(event) {
    const rect = this.canvas.getBoundingClientRect();
    const u = ((event.clientX - rect.left) / rect.width) * this.canvas.width;
    const v = ((event.clientY - rect.top) / rect.height) * this.canvas.height;
    let best = null;
    let bestDistance = 12;
    for (const t of this.current) {
      const d = Math.hypot(t.u - u, t.v - v);
      if (d < bestDistance) [best, bestDistance] = [t.id, d];
    }
    this.app.select(best);
  }
}
