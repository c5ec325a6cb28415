// mvtrack annotate: click the rig's landmarks in every camera, solve, save.
// The server saves every change at once (PUT /api/point, /api/camera); this page keeps the
// undo history and draws. window.annotator exposes a few hooks for the end-to-end test.

import { fetchJson, loadImage } from '../common/api.js';
import { ImageView } from './view.js';
import { SHORTCUTS, cameraLabel, drawOverlay, renderCameraList, renderPointList, renderShortcuts, renderSolveSummary } from './panels.js';

const DRAG_PICK_RADIUS_CSS = 10;  // a press this close to a marker drags it
const CLICK_SLOP_CSS = 3;         // moves below this are a click, not a drag
const NUDGE_PX = 1;
const FINE_NUDGE_PX = 0.1;

const state = {
  session: null,        // GET /api/session
  cameraIndex: 0,
  pointIndex: 0,        // selected point of the current camera
  images: new Map(),    // camera name → HTMLImageElement
  solve: null,          // POST /api/solve result, or null
  solveStale: false,
  history: [],          // [{camera, group, point, before: {state, pixel, review}}] or {camera, skippedBefore}
  pending: 0,
  message: '',
};

const view = new ImageView(document.getElementById('image'), document.getElementById('magnifier'));
view.drawOverlay = (ctx, v) => drawOverlay(ctx, v, currentCamera(), state.pointIndex, solveFor(currentCamera()));

function currentCamera() { return state.session ? state.session.cameras[state.cameraIndex] : null; }
function currentPoint() { const c = currentCamera(); return c ? c.points[state.pointIndex] : null; }
function solveFor(camera) {
  if (!state.solve || !camera) return null;
  return state.solve.cameras.find((c) => c.camera === camera.name) || null;
}

function setMessage(text, kind = '') {
  const el = document.getElementById('message');
  el.textContent = text;
  el.className = kind;
}

async function track(promise) {
  state.pending += 1;
  try { return await promise; } finally { state.pending -= 1; }
}

function render() {
  const camera = currentCamera();
  if (!camera) return;
  document.getElementById('trial').textContent = state.session.trial;
  renderCameraList(document.getElementById('cameras'), state.session.cameras, state.cameraIndex, state.solve,
                   (i) => selectCamera(i));
  renderPointList(document.getElementById('points'), camera, state.pointIndex, solveFor(camera),
                  (i) => selectPoint(i));
  renderSolveSummary(document.getElementById('solve'), state.solve, state.solveStale);
  const skip = document.getElementById('skip');
  skip.textContent = camera.skipped ? 'Unskip camera' : 'Skip camera';
  document.getElementById('camera-title').textContent =
    `${cameraLabel(camera)}${camera.skipped ? ' (skipped)' : ''} · ${camera.width}×${camera.height}`;
  document.getElementById('image-source').textContent = camera.image_source || '';
  const transfer = document.getElementById('transfer');
  transfer.textContent = camera.transfer ? `--from: ${camera.transfer.detail}` : '';
  transfer.className = camera.transfer && camera.transfer.outcome === 'carried' ? 'warn' : 'muted';
  view.redraw();
}

async function selectCamera(index) {
  const cameras = state.session.cameras;
  state.cameraIndex = (index + cameras.length) % cameras.length;
  const camera = currentCamera();
  const firstTodo = camera.points.findIndex((p) => p.state === 'todo');
  state.pointIndex = firstTodo >= 0 ? firstTodo : 0;
  render();
  let image = state.images.get(camera.name);
  if (!image) {
    image = await track(loadImage(`/api/image/${encodeURIComponent(camera.name)}.png`));
    state.images.set(camera.name, image);
    // The server records the image source once the image was made.
    const session = await fetchJson('/api/session');
    camera.image_source = session.cameras[state.cameraIndex].image_source;
  }
  if (currentCamera() === camera) { view.setImage(image); render(); }
}

function selectPoint(index) {
  const n = currentCamera().points.length;
  state.pointIndex = (index + n) % n;
  render();
}

// Moves the selection to the next point still to do (or the next one) after an edit.
function advance() {
  const points = currentCamera().points;
  for (let k = 1; k <= points.length; k++) {
    const i = (state.pointIndex + k) % points.length;
    if (points[i].state === 'todo') { state.pointIndex = i; return; }
  }
}

async function putPoint(pointIndex, update, { record = true } = {}) {
  const camera = currentCamera();
  const point = camera.points[pointIndex];
  if (record) state.history.push({ camera: camera.name, group: point.group, point: point.point,
                                    before: { state: point.state, pixel: point.pixel, review: point.review } });
  const body = { camera: camera.name, group: point.group, point: point.point, ...update };
  try {
    const result = await track(fetchJson('/api/point', { method: 'PUT', body }));
    applyCamera(result.camera);
    markSaved(result.saved);
  } catch (error) {
    if (record) state.history.pop();
    setMessage(error.message, 'bad');
  }
}

function applyCamera(cameraJson) {
  const i = state.session.cameras.findIndex((c) => c.name === cameraJson.name);
  const old = state.session.cameras[i];
  state.session.cameras[i] = { ...cameraJson, image_source: old.image_source };
  state.solveStale = state.solve !== null;
  render();
}

function markSaved(saved) {
  const time = new Date().toLocaleTimeString();
  document.getElementById('saved').textContent = `saved ${time}: ${saved.points_written} points, ${saved.cameras_written} cameras`;
  document.getElementById('saved').title = saved.annotations_path;
}

async function placeAt(pointIndex, pixel) {
  const camera = currentCamera();
  const u = Math.min(camera.width, Math.max(0, pixel.x));
  const v = Math.min(camera.height, Math.max(0, pixel.y));
  state.pointIndex = pointIndex;
  await putPoint(pointIndex, { state: 'placed', pixel: [u, v] });
}

const actions = {
  nextCamera: () => selectCamera(state.cameraIndex + 1),
  previousCamera: () => selectCamera(state.cameraIndex - 1),
  nextPoint: () => selectPoint(state.pointIndex + 1),
  previousPoint: () => selectPoint(state.pointIndex - 1),
  invisible: async () => { await putPoint(state.pointIndex, { state: 'invisible' }); advance(); render(); },
  clear: () => putPoint(state.pointIndex, { state: 'todo' }),
  confirm: async () => {
    const p = currentPoint();
    if (p && p.state === 'placed' && p.review) await putPoint(state.pointIndex, { state: 'placed', pixel: p.pixel });
  },
  skip: async () => {
    const camera = currentCamera();
    state.history.push({ camera: camera.name, skippedBefore: camera.skipped });
    try {
      const result = await track(fetchJson('/api/camera', { method: 'PUT', body: { camera: camera.name, skipped: !camera.skipped } }));
      applyCamera(result.camera);
      markSaved(result.saved);
      if (result.camera.skipped) await selectCamera(state.cameraIndex + 1);
    } catch (error) { state.history.pop(); setMessage(error.message, 'bad'); }
  },
  undo: async () => {
    const entry = state.history.pop();
    if (!entry) { setMessage('nothing to undo'); return; }
    const index = state.session.cameras.findIndex((c) => c.name === entry.camera);
    if (index !== state.cameraIndex) await selectCamera(index);
    if ('skippedBefore' in entry) {
      const result = await track(fetchJson('/api/camera', { method: 'PUT', body: { camera: entry.camera, skipped: entry.skippedBefore } }));
      applyCamera(result.camera);
      markSaved(result.saved);
      return;
    }
    const pointIndex = currentCamera().points.findIndex((p) => p.group === entry.group && p.point === entry.point);
    state.pointIndex = pointIndex;
    const b = entry.before;
    await putPoint(pointIndex, b.state === 'placed' ? { state: 'placed', pixel: b.pixel, review: b.review } : { state: b.state },
                   { record: false });
    setMessage(`undone: ${entry.camera} ${entry.group} ${entry.point}`);
  },
  solve: async () => {
    setMessage('solving…');
    try {
      state.solve = await track(fetchJson('/api/solve', { method: 'POST', body: {} }));
      state.solveStale = false;
      setMessage(`solved: RMS ${state.solve.rms_px.toFixed(2)} px over ${state.solve.num_points} points`,
                 state.solve.accepted ? 'good' : 'warn');
    } catch (error) { setMessage(`solve failed: ${error.message}`, 'bad'); }
    render();
  },
  save: async () => {
    try { markSaved(await track(fetchJson('/api/save', { method: 'POST', body: {} }))); setMessage('saved', 'good'); }
    catch (error) { setMessage(`save failed: ${error.message}`, 'bad'); }
  },
  zoomIn: () => { const s = view.cssSize(); view.zoomAt(1.5, s.width / 2, s.height / 2); },
  zoomOut: () => { const s = view.cssSize(); view.zoomAt(1 / 1.5, s.width / 2, s.height / 2); },
  fit: () => view.fit(),
  magnifier: () => { view.magnifierOn = !view.magnifierOn; view.redraw(); },
  nudge: (dx, dy) => {
    const p = currentPoint();
    if (p && p.state === 'placed') placeAt(state.pointIndex, { x: p.pixel[0] + dx, y: p.pixel[1] + dy });
  },
  help: () => document.getElementById('help').classList.toggle('hidden'),
};

// --- mouse: click to place, drag a marker to correct it, wheel to zoom, right/middle drag to pan
let press = null;
const canvas = view.canvas;
canvas.addEventListener('contextmenu', (e) => e.preventDefault());
canvas.addEventListener('mousedown', (event) => {
  const at = view.eventCss(event);
  if (event.button !== 0) { press = { pan: true, last: at }; return; }
  const camera = currentCamera();
  let picked = -1;
  let best = DRAG_PICK_RADIUS_CSS;
  camera.points.forEach((p, i) => {
    if (p.state !== 'placed') return;
    const c = view.toCss(p.pixel[0], p.pixel[1]);
    const d = Math.hypot(c.x - at.x, c.y - at.y);
    if (d < best) { best = d; picked = i; }
  });
  press = { start: at, picked, moved: false, grab: picked >= 0 ? (() => {
    const c = view.toCss(camera.points[picked].pixel[0], camera.points[picked].pixel[1]);
    return { x: c.x - at.x, y: c.y - at.y };
  })() : null };
});
window.addEventListener('mousemove', (event) => {
  const at = view.eventCss(event);
  const inside = event.target === canvas;
  view.cursor = inside ? view.toImage(at.x, at.y) : null;
  if (press && press.pan) { view.pan(at.x - press.last.x, at.y - press.last.y); press.last = at; return; }
  if (press && press.picked >= 0 && Math.hypot(at.x - press.start.x, at.y - press.start.y) > CLICK_SLOP_CSS) {
    press.moved = true;
    const p = currentCamera().points[press.picked];
    const u = view.toImage(at.x + press.grab.x, at.y + press.grab.y);
    p.pixel = [u.x, u.y];  // drawn while dragging, saved on release
    view.cursor = u;
  }
  view.redraw();
});
window.addEventListener('mouseup', async (event) => {
  if (!press) return;
  const p = press;
  press = null;
  if (p.pan) return;
  const at = view.eventCss(event);
  if (p.picked >= 0) {
    const original = currentCamera().points[p.picked];
    if (p.moved) {
      const u = view.toImage(at.x + p.grab.x, at.y + p.grab.y);
      await placeAt(p.picked, u);
    } else {
      selectPoint(p.picked);
    }
    return void original;
  }
  if (event.target !== canvas || Math.hypot(at.x - p.start.x, at.y - p.start.y) > CLICK_SLOP_CSS) return;
  const u = view.toImage(at.x, at.y);
  const camera = currentCamera();
  if (u.x < 0 || u.y < 0 || u.x > camera.width || u.y > camera.height) return;
  await placeAt(state.pointIndex, u);
  advance();
  render();
});
canvas.addEventListener('mouseleave', () => { view.cursor = null; view.redraw(); });
canvas.addEventListener('wheel', (event) => {
  event.preventDefault();
  const at = view.eventCss(event);
  view.zoomAt(Math.exp(-event.deltaY * 0.0015), at.x, at.y);
}, { passive: false });

// --- keyboard: one table (panels.js SHORTCUTS) drives both the handler and the help list
window.addEventListener('keydown', (event) => {
  if (event.target instanceof HTMLInputElement) return;
  const shortcut = SHORTCUTS.find((s) => s.match(event));
  if (!shortcut) return;
  event.preventDefault();
  const [name, ...args] = shortcut.action;
  if (name === 'nudge') {
    const step = event.shiftKey ? FINE_NUDGE_PX : NUDGE_PX;
    actions.nudge(args[0] * step, args[1] * step);
  } else {
    actions[name]();
  }
});

for (const button of document.querySelectorAll('[data-action]'))
  button.addEventListener('click', () => actions[button.dataset.action]());

async function start() {
  renderShortcuts(document.getElementById('shortcuts'));
  try {
    state.session = await fetchJson('/api/session');
  } catch (error) { setMessage(`cannot load the session: ${error.message}`, 'bad'); return; }
  document.title = `annotate ${state.session.trial}`;
  document.getElementById('path').textContent = state.session.annotations_path;
  await selectCamera(0);
}

// Hooks for the end-to-end test (and the console).
window.annotator = {
  ready: start(),
  state: () => state,
  view,
  imageToClient: (u, v) => view.toClient(u, v),
  centerOn: (u, v, scale) => { view.centerOn(u, v, scale); view.drawNow(); },
  selectCamera: (i) => selectCamera(i),
  selectPoint: (i) => selectPoint(i),
  idle: async () => { while (state.pending > 0) await new Promise((r) => setTimeout(r, 20)); },
};
