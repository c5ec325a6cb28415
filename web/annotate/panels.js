// Drawing of the markers and the side panels of the annotation page.

const GROUP_COLOURS = ['#4aa3ff', '#ff9f43', '#c56cf0', '#2ed573', '#ff6b81', '#eccc68'];
const REPROJECTED_COLOUR = '#5fd38d';
const RESIDUAL_COLOUR = '#ff5555';
const REVIEW_COLOUR = '#ffb020';

const key = (k, opts = {}) => (e) => e.key === k && !!e.ctrlKey === !!opts.ctrl && (opts.shift === undefined || !!e.shiftKey === opts.shift);

// Every keyboard action, in the order the help lists them.
export const SHORTCUTS = [
  { keys: ['click'], text: 'place the selected point (then the next one to do is selected)', match: () => false, action: [] },
  { keys: ['drag'], text: 'move a placed point', match: () => false, action: [] },
  { keys: ['wheel', '+', '−'], text: 'zoom at the cursor / in / out', match: (e) => !e.ctrlKey && (e.key === '+' || e.key === '='), action: ['zoomIn'] },
  { keys: [], text: '', match: (e) => !e.ctrlKey && e.key === '-', action: ['zoomOut'], hidden: true },
  { keys: ['right-drag'], text: 'pan', match: () => false, action: [] },
  { keys: ['F'], text: 'fit the image to the window', match: key('f'), action: ['fit'] },
  { keys: ['M'], text: 'magnifier on/off (×8 lens, sub-pixel placement)', match: key('m'), action: ['magnifier'] },
  { keys: ['←', '↑', '→', '↓'], text: 'nudge the selected point 1 px (with Shift 0.1 px)', match: (e) => e.key === 'ArrowLeft', action: ['nudge', -1, 0] },
  { keys: [], text: '', match: (e) => e.key === 'ArrowRight', action: ['nudge', 1, 0], hidden: true },
  { keys: [], text: '', match: (e) => e.key === 'ArrowUp', action: ['nudge', 0, -1], hidden: true },
  { keys: [], text: '', match: (e) => e.key === 'ArrowDown', action: ['nudge', 0, 1], hidden: true },
  { keys: ['Tab', '⇧Tab'], text: 'next / previous point', match: key('Tab', { shift: false }), action: ['nextPoint'] },
  { keys: [], text: '', match: key('Tab', { shift: true }), action: ['previousPoint'], hidden: true },
  { keys: ['I'], text: 'mark the selected point invisible in this camera', match: key('i'), action: ['invisible'] },
  { keys: ['Del'], text: 'clear the selected point (to do again)', match: (e) => e.key === 'Delete' || e.key === 'Backspace', action: ['clear'] },
  { keys: ['R'], text: 'confirm a point carried from another trial (review)', match: key('r'), action: ['confirm'] },
  { keys: [']', '['], text: 'next / previous camera', match: key(']'), action: ['nextCamera'] },
  { keys: [], text: '', match: key('['), action: ['previousCamera'], hidden: true },
  { keys: ['K'], text: 'skip this camera (left out of the file and the solve)', match: key('k'), action: ['skip'] },
  { keys: ['Ctrl Z', 'U'], text: 'undo (go back one change)', match: (e) => (e.ctrlKey && e.key === 'z') || key('u')(e), action: ['undo'] },
  { keys: ['Enter'], text: 'solve: calibrate and draw the reprojected landmarks', match: key('Enter'), action: ['solve'] },
  { keys: ['Ctrl S'], text: 'save (every change is also saved at once)', match: key('s', { ctrl: true }), action: ['save'] },
  { keys: ['?'], text: 'show / hide this help', match: (e) => e.key === '?', action: ['help'] },
];

export function groupColour(group, camera) {
  const groups = [...new Set(camera.points.map((p) => p.group))];
  return GROUP_COLOURS[groups.indexOf(group) % GROUP_COLOURS.length];
}

function cross(ctx, x, y, r) {
  ctx.beginPath();
  ctx.moveTo(x - r, y); ctx.lineTo(x + r, y);
  ctx.moveTo(x, y - r); ctx.lineTo(x, y + r);
  ctx.stroke();
}

// Markers of one camera in the coordinates of `view` (scale, toCss): placed points as a ring
// with a fine cross at the exact pixel, review points dashed orange, the selected one
// highlighted; after a solve the reprojected landmarks (green x) and residual lines (red).
export function drawOverlay(ctx, view, camera, selectedIndex, solve) {
  if (!camera) return;
  ctx.save();
  ctx.lineWidth = 1.5;
  if (solve && solve.landmarks) {
    ctx.strokeStyle = REPROJECTED_COLOUR;
    for (const l of solve.landmarks) {
      if (!l.pixel) continue;
      const c = view.toCss(l.pixel[0], l.pixel[1]);
      ctx.beginPath();
      ctx.moveTo(c.x - 4, c.y - 4); ctx.lineTo(c.x + 4, c.y + 4);
      ctx.moveTo(c.x - 4, c.y + 4); ctx.lineTo(c.x + 4, c.y - 4);
      ctx.stroke();
    }
    ctx.strokeStyle = RESIDUAL_COLOUR;
    for (const p of solve.points) {
      if (!p.reprojected) continue;
      const a = view.toCss(p.observed[0], p.observed[1]);
      const b = view.toCss(p.reprojected[0], p.reprojected[1]);
      ctx.beginPath(); ctx.moveTo(a.x, a.y); ctx.lineTo(b.x, b.y); ctx.stroke();
    }
  }
  ctx.font = '12px system-ui, sans-serif';
  camera.points.forEach((p, i) => {
    if (p.state !== 'placed') return;
    const c = view.toCss(p.pixel[0], p.pixel[1]);
    const colour = p.review ? REVIEW_COLOUR : groupColour(p.group, camera);
    const selected = i === selectedIndex;
    ctx.strokeStyle = colour;
    ctx.lineWidth = selected ? 2.5 : 1.5;
    ctx.setLineDash(p.review ? [4, 3] : []);
    ctx.beginPath(); ctx.arc(c.x, c.y, selected ? 9 : 7, 0, 2 * Math.PI); ctx.stroke();
    ctx.setLineDash([]);
    ctx.lineWidth = 1;
    cross(ctx, c.x, c.y, 4);
    const label = `${p.group} ${p.point}`;
    ctx.lineWidth = 3;
    ctx.strokeStyle = 'rgba(0,0,0,0.7)';
    ctx.strokeText(label, c.x + 11, c.y - 9);
    ctx.fillStyle = colour;
    ctx.fillText(label, c.x + 11, c.y - 9);
  });
  ctx.restore();
}

function element(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') el.className = v; else if (k.startsWith('on')) el.addEventListener(k.slice(2), v); else el.setAttribute(k, v);
  }
  for (const child of children) el.append(child);
  return el;
}

// A stationary camera by its name; a moving camera's picture by its camera and video frame.
export function cameraLabel(camera) {
  return camera.frame >= 0 ? `${camera.camera} · frame ${camera.frame}` : camera.name;
}

export function renderCameraList(container, cameras, currentIndex, solve, onSelect) {
  container.replaceChildren(...cameras.map((camera, i) => {
    const done = camera.points.filter((p) => p.state !== 'todo').length;
    const review = camera.points.filter((p) => p.review).length;
    const result = solve && solve.cameras.find((c) => c.camera === camera.name);
    const status = camera.skipped ? element('span', { class: 'muted' }, 'skipped')
      : element('span', { class: done === camera.points.length ? 'good' : 'muted' }, `${done}/${camera.points.length}`);
    const extra = [];
    if (review) extra.push(element('span', { class: 'warn' }, ` · ${review} review`));
    if (result) extra.push(result.solved ? element('span', { class: result.rms_px < 2 ? 'good' : 'warn' }, ` · ${result.rms_px.toFixed(2)} px`)
                                         : element('span', { class: 'bad' }, ' · not solved'));
    return element('li', { class: i === currentIndex ? 'current' : '', 'data-camera': camera.name, onclick: () => onSelect(i) },
                   element('span', { class: 'index' }, `${i + 1}`), ` ${cameraLabel(camera)} `, status, ...extra);
  }));
}

export function renderPointList(container, camera, selectedIndex, solve, onSelect) {
  container.replaceChildren(...camera.points.map((p, i) => {
    const residual = solve && solve.points.find((r) => r.group === p.group && r.point === p.point);
    const where = p.state === 'placed' ? `${p.pixel[0].toFixed(1)}, ${p.pixel[1].toFixed(1)}` : p.state;
    const swatch = element('span', { class: 'swatch' });
    swatch.style.background = groupColour(p.group, camera);
    const tail = [];
    if (p.review) tail.push(element('span', { class: 'warn' }, ' review'));
    if (residual && residual.residual_px !== null)
      tail.push(element('span', { class: residual.outlier ? 'bad' : 'muted' }, ` Δ ${residual.residual_px.toFixed(2)} px`));
    return element('li', { class: `${i === selectedIndex ? 'selected' : ''} ${p.state}`, 'data-point': `${p.group}/${p.point}`,
                           onclick: () => onSelect(i) },
                   swatch, ` ${p.group} ${p.point} `, element('span', { class: 'where' }, where), ...tail);
  }));
}

export function renderSolveSummary(container, solve, stale) {
  if (!solve) { container.textContent = 'Not solved yet (Enter).'; container.className = 'muted'; return; }
  const solved = solve.cameras.filter((c) => c.solved).length;
  container.className = solve.accepted ? 'good' : 'warn';
  container.textContent = `RMS ${solve.rms_px.toFixed(2)} px, max ${solve.max_px.toFixed(2)} px · ` +
    `${solved}/${solve.cameras.length} cameras · ${solve.num_points} points` +
    (solve.accepted ? '' : ` · rejected: ${solve.rejection}`) + (stale ? ' · changed since (Enter to solve again)' : '');
  container.title = solve.warnings.join('\n');
}

export function renderShortcuts(container) {
  container.replaceChildren(...SHORTCUTS.filter((s) => !s.hidden).map((s) =>
    element('tr', {}, element('td', {}, ...s.keys.flatMap((k, i) => (i ? [' ', element('kbd', {}, k)] : [element('kbd', {}, k)]))),
            element('td', {}, s.text))));
}
