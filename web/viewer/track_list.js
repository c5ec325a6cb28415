// The list of tracks (id, class, time range, cameras) and the panel of the selected one.

export class TrackList {
  constructor(container, panel, app) {
    this.container = container;
    this.panel = panel;
    this.app = app;
    this.rows = new Map();  // id → <tr>
    const table = document.createElement('table');
    table.innerHTML = '<thead><tr><th>track</th><th>class</th><th>time</th><th>cams</th></tr></thead>';
    const body = document.createElement('tbody');
    for (const t of app.summary.tracks) {
      const row = document.createElement('tr');
      row.className = 'track';
      row.dataset.id = t.id;
      const swatch = `<span class="swatch" style="background:${app.classColour(t.class)}"></span>`;
      row.innerHTML = `<td>${swatch}${t.id}</td><td>${app.className(t.class)}</td>` +
        `<td class="mono">${app.formatTime(t.first)}–${app.formatTime(t.last)}</td><td>${t.cameras.length}</td>`;
      row.addEventListener('click', () => app.select(t.id));
      row.addEventListener('dblclick', () => app.setFrame(t.first));
      body.append(row);
      this.rows.set(t.id, row);
    }
    table.append(body);
    container.append(table);
  }

  // Marks the selected row and the tracks absent at `frame`.
  update(frame) {
    for (const t of this.app.summary.tracks) {
      const row = this.rows.get(t.id);
      row.classList.toggle('selected', t.id === this.app.selected);
      row.classList.toggle('inactive', frame < t.first || frame > t.last);
    }
  }

  showSelected() {
    const t = this.app.track(this.app.selected);
    this.panel.classList.toggle('muted', !t);
    if (!t) {
      this.panel.textContent = 'Click a track (list, map or view) to highlight it.';
      return;
    }
    const { app } = this;
    const seconds = (t.last - t.first + 1) / app.summary.fps;
    const cameras = t.cameras.length
      ? t.cameras.map(([name, frames]) => `${name} (${frames})`).join(', ')
      : 'none near a detection of its class';
    this.panel.innerHTML =
      `<b><span class="swatch" style="background:${app.classColour(t.class)}"></span>track ${t.id} · ` +
      `${app.className(t.class)}</b><br>frames ${t.first}–${t.last} ` +
      `(<span class="mono">${app.formatTime(t.first)}–${app.formatTime(t.last)}</span>, ${seconds.toFixed(1)} s) ` +
      `<button id="goto-start">go to start</button><br><span class="muted">seen by (frames):</span> ${cameras}`;
    this.panel.querySelector('#goto-start').addEventListener('click', () => app.setFrame(t.first));
    this.rows.get(t.id)?.scrollIntoView({ block: 'nearest' });
  }
}
