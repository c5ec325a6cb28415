// mvtrack view: the page's state (frame, selection, toggles), playback and keyboard.
// Exposes window.mvtrackViewer for end-to-end tests: the frame drawn and, per camera, the
// image pixels where tracks and truth were drawn.

import { fetchJson } from '../common/api.js';
import { CameraView } from './camera_view.js';
import { FrameStore } from './frame_store.js';
import { MapView } from './map_view.js';
import { TrackList } from './track_list.js';

const TOGGLES = { detections: 'd', tracks: 't', ellipses: 'e', truth: 'g', landmarks: 'l' };

class Viewer {
  constructor(summary) {
    this.summary = summary;
    this.frame = 0;
    this.selected = null;
    this.playing = false;
    this.tracksById = new Map(summary.tracks.map((t) => [t.id, t]));
    this.options = {};
    for (const name of Object.keys(TOGGLES)) {
      const box = document.getElementById(`show-${name}`);
      if (name === 'truth') box.checked = summary.has_truth;
      box.disabled = name === 'truth' && !summary.has_truth;
      this.options[name] = box.checked;
      box.addEventListener('change', () => ((this.options[name] = box.checked), this.redraw()));
    }
    this.store = new FrameStore(summary.num_frames, (from, to) => {
      if (this.frame >= from && this.frame <= to) this.redraw();
    });
    const views = document.getElementById('views');
    this.views = summary.cameras.map((c, i) => new CameraView(views, c, i, this));
    this.layout();
    window.addEventListener('resize', () => this.layout());
    this.map = new MapView(document.getElementById('map'), summary, this);
    this.list = new TrackList(document.getElementById('tracks'), document.getElementById('selected'), this);
    this.timeline = document.getElementById('timeline');
    this.timeline.max = Math.max(0, summary.num_frames - 1);
    this.timeline.addEventListener('input', () => this.setFrame(Number(this.timeline.value)));
    document.getElementById('play').addEventListener('click', () => this.togglePlay());
    document.addEventListener('keydown', (e) => this.key(e));
    document.getElementById('trial-name').textContent = summary.name;
    document.getElementById('sources').textContent =
      `${summary.num_frames} frames · poses: ${summary.poses_source} · tracks: ` +
      `${summary.trajectories_source || 'none yet'} · ellipses ${summary.ellipse_sigma}σ` +
      (summary.warnings?.length ? ` · ⚠ ${summary.warnings.join('; ')}` : '');
    this.drawn = { frame: -1, cameras: {} };
    window.mvtrackViewer = this;
    const hash = new URLSearchParams(location.hash.slice(1));
    this.setFrame(Number(hash.get('frame') ?? 0));
  }

  // Columns of the camera grid that make the pictures largest in the space there is.
  layout() {
    const container = document.getElementById('views');
    const gap = 4;
    const width = container.clientWidth - 2 * gap;
    const height = container.clientHeight - 2 * gap;
    const n = this.views.length;
    const aspect = n ? this.views[0].canvas.width / this.views[0].canvas.height : 16 / 9;
    let best = { tile: 0, columns: 1 };
    for (let columns = 1; columns <= n; ++columns) {
      const rows = Math.ceil(n / columns);
      const tile = Math.min((width - (columns - 1) * gap) / columns, ((height - (rows - 1) * gap) / rows) * aspect);
      if (tile > best.tile) best = { tile, columns };
    }
    container.style.gridTemplateColumns = `repeat(${best.columns}, ${Math.floor(best.tile)}px)`;
  }

  classColour(index) { return this.summary.classes[index]?.colour ?? '#cccccc'; }
  className(index) { return this.summary.classes[index]?.name ?? '?'; }
  track(id) { return id === null ? undefined : this.tracksById.get(id); }
  formatTime(frame) {
    const tenths = Math.round((frame / this.summary.fps) * 10);  // rounded first: no "0:60.0"
    return `${Math.floor(tenths / 600)}:${((tenths % 600) / 10).toFixed(1).padStart(4, '0')}`;
  }

  setFrame(frame) {
    const f = Math.max(0, Math.min(this.summary.num_frames - 1, Math.round(frame) || 0));
    this.frame = f;
    this.timeline.value = f;
    for (const v of this.views) v.load(f);
    this.redraw();
  }

  select(id) {
    this.selected = id === null || id === undefined ? null : id;
    this.list.showSelected();
    this.redraw();
  }

  // Draws the current frame's data (scheduled once per animation frame).
  redraw() {
    if (this.pending) return;
    this.pending = requestAnimationFrame(() => {
      this.pending = 0;
      const data = this.store.get(this.frame);
      for (const v of this.views) v.draw(data, this.options);
      this.map.draw(data, this.options);
      this.list.update(this.frame);
      const total = this.summary.num_frames;
      document.getElementById('time').textContent =
        `${this.formatTime(this.frame)} / ${this.formatTime(total)} · frame ${this.frame}`;
      if (data) {
        const cameras = {};
        for (const v of this.views) cameras[v.camera.name] = v.drawn;
        this.drawn = { frame: this.frame, cameras };
      }
      if (!this.playing) history.replaceState(null, '', `#frame=${this.frame}`);
    });
  }

  togglePlay() {
    this.playing = !this.playing;
    document.getElementById('play').textContent = this.playing ? '❚❚' : '▶';
    if (!this.playing) return;
    let last = performance.now();
    const tick = (now) => {
      if (!this.playing) return;
      // Advance in real time, but never past pictures that have not arrived yet.
      const due = Math.floor(((now - last) * this.summary.fps) / 1000);
      if (due >= 1 && this.views.every((v) => v.ready(this.frame))) {
        last = now;
        if (this.frame + 1 >= this.summary.num_frames) return this.togglePlay();
        this.setFrame(this.frame + Math.min(due, 3));
      }
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  // The tracks in the list's order; `step` ±1 from the selected one.
  selectNeighbour(step) {
    const ids = this.summary.tracks.map((t) => t.id);
    if (!ids.length) return;
    const i = ids.indexOf(this.selected);
    const next = ids[(i < 0 ? (step > 0 ? 0 : ids.length - 1) : (i + step + ids.length) % ids.length)];
    this.select(next);
    const t = this.track(next);
    if (this.frame < t.first || this.frame > t.last) this.setFrame(t.first);
  }

  key(event) {
    if (event.target instanceof HTMLInputElement && event.target.type !== 'range' && event.target.type !== 'checkbox')
      return;
    const second = Math.round(this.summary.fps);
    const actions = {
      ' ': () => this.togglePlay(),
      ArrowRight: () => this.setFrame(this.frame + (event.shiftKey ? second : 1)),
      ArrowLeft: () => this.setFrame(this.frame - (event.shiftKey ? second : 1)),
      Home: () => this.setFrame(0),
      End: () => this.setFrame(this.summary.num_frames - 1),
      ']': () => this.selectNeighbour(1),
      '[': () => this.selectNeighbour(-1),
      Escape: () => this.select(null),
    };
    for (const [name, letter] of Object.entries(TOGGLES))
      actions[letter] = () => {
        const box = document.getElementById(`show-${name}`);
        if (box.disabled) return;
        box.checked = !box.checked;
        box.dispatchEvent(new Event('change'));
      };
    const action = actions[event.key.length === 1 ? event.key.toLowerCase() : event.key];
    if (!action || event.ctrlKey || event.metaKey || event.altKey) return;
    event.preventDefault();
    action();
  }
}

// A 403 names its reason, e.g. that the page was not opened through the URL (with its
// ?token=) that `mvtrack view` printed.
fetchJson('/api/trial')
  .then((summary) => new Viewer(summary))
  .catch((error) => {
    document.getElementById('views').textContent = `Cannot load the trial: ${error.message}`;
  });
