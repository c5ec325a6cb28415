// A zoomable, pannable view of one camera image on a canvas, with a magnifier. Image pixel
// coordinates follow the mvtrack convention: (0, 0) is the top-left corner of the top-left
// pixel, so pixel centres sit at (i + 0.5, j + 0.5).

const MIN_SCALE = 0.1;
const MAX_SCALE = 40;
const MAGNIFIER_SIZE = 180;   // css px
const MAGNIFIER_ZOOM = 8;     // × the image's native size

export class ImageView {
  constructor(canvas, magnifier) {
    this.canvas = canvas;
    this.magnifier = magnifier;
    this.context = canvas.getContext('2d');
    this.image = null;
    this.scale = 1;       // css px per image px
    this.offset = { x: 0, y: 0 };  // css position of image (0, 0)
    this.cursor = null;   // image coords under the mouse, or null
    this.magnifierOn = true;
    this.drawOverlay = () => {};   // (context, view) → draws markers in css coordinates
    new ResizeObserver(() => this.resize()).observe(canvas.parentElement);
    this.resize();
  }

  setImage(image) {
    const same = this.image && image && this.image.width === image.width && this.image.height === image.height;
    this.image = image;
    if (!same) this.fit();
    this.redraw();
  }

  resize() {
    const box = this.canvas.parentElement.getBoundingClientRect();
    const ratio = window.devicePixelRatio || 1;
    this.canvas.width = Math.max(1, Math.round(box.width * ratio));
    this.canvas.height = Math.max(1, Math.round(box.height * ratio));
    this.canvas.style.width = `${box.width}px`;
    this.canvas.style.height = `${box.height}px`;
    if (this.image && !this.userZoomed) this.fit();
    this.redraw();
  }

  cssSize() { return { width: this.canvas.width / (window.devicePixelRatio || 1), height: this.canvas.height / (window.devicePixelRatio || 1) }; }

  fit() {
    if (!this.image) return;
    const { width, height } = this.cssSize();
    this.scale = Math.min(width / this.image.width, height / this.image.height) * 0.98;
    this.offset = { x: (width - this.image.width * this.scale) / 2, y: (height - this.image.height * this.scale) / 2 };
    this.userZoomed = false;
    this.redraw();
  }

  // Zoom by `factor` keeping the image point under css position (x, y) fixed.
  zoomAt(factor, x, y) {
    const u = this.toImage(x, y);
    this.scale = Math.min(MAX_SCALE, Math.max(MIN_SCALE, this.scale * factor));
    this.offset = { x: x - u.x * this.scale, y: y - u.y * this.scale };
    this.userZoomed = true;
    this.redraw();
  }

  // Centre the view on image point (u, v) at `scale` css px per image px.
  centerOn(u, v, scale = this.scale) {
    const { width, height } = this.cssSize();
    this.scale = Math.min(MAX_SCALE, Math.max(MIN_SCALE, scale));
    this.offset = { x: width / 2 - u * this.scale, y: height / 2 - v * this.scale };
    this.userZoomed = true;
    this.redraw();
  }

  pan(dx, dy) { this.offset.x += dx; this.offset.y += dy; this.userZoomed = true; this.redraw(); }

  toImage(x, y) { return { x: (x - this.offset.x) / this.scale, y: (y - this.offset.y) / this.scale }; }
  toCss(u, v) { return { x: this.offset.x + u * this.scale, y: this.offset.y + v * this.scale }; }
  // css coordinates of a mouse event relative to the canvas.
  eventCss(event) {
    const box = this.canvas.getBoundingClientRect();
    return { x: event.clientX - box.left, y: event.clientY - box.top };
  }
  // Page (client) coordinates of image point (u, v): for tests and tooltips.
  toClient(u, v) {
    const box = this.canvas.getBoundingClientRect();
    const p = this.toCss(u, v);
    return { x: box.left + p.x, y: box.top + p.y };
  }

  redraw() {
    if (this.pendingFrame) return;
    this.pendingFrame = requestAnimationFrame(() => { this.pendingFrame = 0; this.drawNow(); });
  }

  drawNow() {
    const ratio = window.devicePixelRatio || 1;
    const ctx = this.context;
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    const { width, height } = this.cssSize();
    ctx.fillStyle = '#141517';
    ctx.fillRect(0, 0, width, height);
    if (!this.image) return;
    ctx.imageSmoothingEnabled = this.scale < 2;
    ctx.drawImage(this.image, this.offset.x, this.offset.y, this.image.width * this.scale, this.image.height * this.scale);
    this.drawOverlay(ctx, this);
    this.drawMagnifier();
  }

  drawMagnifier() {
    const m = this.magnifier;
    const show = this.magnifierOn && this.cursor && this.image && this.scale < MAGNIFIER_ZOOM;
    m.style.display = show ? 'block' : 'none';
    if (!show) return;
    const ratio = window.devicePixelRatio || 1;
    m.width = MAGNIFIER_SIZE * ratio;
    m.height = MAGNIFIER_SIZE * ratio;
    const ctx = m.getContext('2d');
    const zoom = MAGNIFIER_ZOOM;
    const half = MAGNIFIER_SIZE / 2;
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    ctx.fillStyle = '#000';
    ctx.fillRect(0, 0, MAGNIFIER_SIZE, MAGNIFIER_SIZE);
    ctx.imageSmoothingEnabled = false;
    const { x: u, y: v } = this.cursor;
    ctx.drawImage(this.image, half - u * zoom, half - v * zoom, this.image.width * zoom, this.image.height * zoom);
    // The same overlay, drawn by a view whose scale is the magnifier's.
    const lens = { scale: zoom, offset: { x: half - u * zoom, y: half - v * zoom } };
    lens.toCss = (a, b) => ({ x: lens.offset.x + a * zoom, y: lens.offset.y + b * zoom });
    this.drawOverlay(ctx, lens);
    ctx.strokeStyle = 'rgba(255,255,255,0.8)';
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(half, 0); ctx.lineTo(half, half - 6); ctx.moveTo(half, half + 6); ctx.lineTo(half, MAGNIFIER_SIZE);
    ctx.moveTo(0, half); ctx.lineTo(half - 6, half); ctx.moveTo(half + 6, half); ctx.lineTo(MAGNIFIER_SIZE, half);
    ctx.stroke();
    ctx.fillStyle = 'rgba(0,0,0,0.6)';
    ctx.fillRect(0, MAGNIFIER_SIZE - 18, MAGNIFIER_SIZE, 18);
    ctx.fillStyle = '#fff';
    ctx.font = '11px ui-monospace, monospace';
    ctx.fillText(`${u.toFixed(1)}, ${v.toFixed(1)} px  ×${zoom}`, 6, MAGNIFIER_SIZE - 5);
    // Keep the lens away from the cursor, in the corner farthest from it.
    const c = this.toCss(u, v);
    const { width } = this.cssSize();
    m.style.left = `${c.x < width / 2 ? width - MAGNIFIER_SIZE - 12 : 12}px`;
    m.style.top = '12px';
  }
}
