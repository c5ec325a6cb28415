// End-to-end: look at a simulated, calibrated and tracked trial in headless Chromium.
//   node viewer.test.mjs --mvtrack <binary> --source <repo root> --work <scratch dir>
//                        [--screenshot <png>] [--trial <existing tracked trial> --frame <n> --select <track>]
//                        [--config <rig config or preset>]
// Simulates a short trial with rendered videos and a head-worn camera (preset tsd-pov),
// calibrates it from the simulated clicks (the head camera's mount too) and tracks it
// (the real commands), loads the viewer, scrubs to a frame with the timeline and
// the arrow keys, and checks what the page drew: every object the truth puts in a camera's
// image has a track drawn within a few pixels of it, the canvas shows the track's class colour
// there, the pictures are the video's, the head camera is drawn where its poses put it, and
// selecting a track shows its time range and cameras.

import assert from 'node:assert/strict';
import { mkdirSync, rmSync } from 'node:fs';
import { join } from 'node:path';

import { args, launchBrowser, runMvtrack, startApp, waitUntil } from './harness.mjs';

// Track-to-truth distance allowed in the image (px of the 1280x720 image): the tracker's
// error of a few centimetres at 2-4 m is 10-20 px; association is by class.
const MAX_TRACK_TO_TRUTH_PX = 30;
const MIN_MATCHED_FRACTION = 0.9;
const MAX_COLOUR_DISTANCE = 60;  // sum of |ΔR|+|ΔG|+|ΔB| at a drawn track's centre dot

const { mvtrack, source, work, screenshot, trial: givenTrial, frame: givenFrame, select, config: givenConfig } = args();
assert.ok(mvtrack && source && work, 'usage: --mvtrack <binary> --source <repo> --work <dir>');
let trial = givenTrial;
const config = givenConfig ?? (givenTrial ? undefined : 'tsd-pov');
const withConfig = (argv) => (config ? [...argv, '--config', config] : argv);
if (!trial) {
  rmSync(work, { recursive: true, force: true });
  mkdirSync(work, { recursive: true });
  trial = join(work, 'trial');
  runMvtrack(mvtrack, withConfig(['simulate', trial, '--duration', '12', '--objects', '10', '--seed', '5',
                                  '--render-videos']));
  runMvtrack(mvtrack, withConfig(['calibrate', trial]));  // the stationary poses, then the head camera's mount
  runMvtrack(mvtrack, withConfig(['track', trial]));
}

const server = await startApp(mvtrack, withConfig(['view', trial]));
const browser = await launchBrowser();
try {
  const summary = await server.getJson('/api/trial');
  assert.ok(summary.has_truth, 'a simulated trial has ground truth');
  assert.ok(summary.cameras.every((c) => c.video), 'every camera has its rendered video');
  assert.ok(summary.tracks.length >= 5, `tracks: ${summary.tracks.length}`);
  const target = givenFrame !== undefined ? Number(givenFrame) : Math.floor(summary.num_frames * 0.6);

  const page = await browser.newPage({ viewport: { width: 1720, height: 900 } });
  const errors = [];
  page.on('pageerror', (error) => errors.push(error.message));
  await page.goto(server.url);
  await waitUntil(page, () => window.mvtrackViewer?.drawn.frame === 0);

  // Scrub: the timeline to target - 3, then three steps with the arrow key.
  await page.evaluate((f) => {
    const timeline = document.getElementById('timeline');
    timeline.value = String(f);
    timeline.dispatchEvent(new Event('input'));
  }, target - 3);
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  for (let i = 0; i < 3; ++i) await page.keyboard.press('ArrowRight');
  await waitUntil(page,
    (f) => window.mvtrackViewer.drawn.frame === f && window.mvtrackViewer.views.every((v) => v.ready(f)), target);
  // One more animation frame so the pictures that just arrived are drawn too.
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));

  const drawn = await page.evaluate(() => window.mvtrackViewer.drawn);
  let truthPoints = 0;
  let matched = 0;
  for (const camera of summary.cameras) {
    const { tracks, truth } = drawn.cameras[camera.name];
    for (const t of truth) {
      if (t.u < 0 || t.v < 0 || t.u > camera.width || t.v > camera.height) continue;
      ++truthPoints;
      const nearest = Math.min(...tracks.map((k) => Math.hypot(k.u - t.u, k.v - t.v)));
      if (nearest <= MAX_TRACK_TO_TRUTH_PX) ++matched;
    }
  }
  console.log(`frame ${target}: ${matched}/${truthPoints} true positions in the images have a track within ` +
              `${MAX_TRACK_TO_TRUTH_PX} px`);
  assert.ok(truthPoints >= 20, `truth points in the images: ${truthPoints}`);
  assert.ok(matched >= MIN_MATCHED_FRACTION * truthPoints, `matched ${matched} of ${truthPoints}`);

  // A head camera is drawn at each frame's pose: it walks with the person over the trial, the
  // frames carry its pose, and the loop above already compared the truth and the tracks in its
  // picture at that frame's pose.
  const moving = summary.cameras.map((c, i) => [c, i]).filter(([c]) => c.moving);
  if (!givenTrial) assert.equal(moving.length, 1, 'the head camera is shown as moving');
  if (moving.length) {
    const [camera, index] = moving[0];
    const xs = camera.path.map((p) => p[1]);
    const ys = camera.path.map((p) => p[2]);
    const extent = Math.hypot(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys));
    console.log(`${camera.name}: its path spans ${extent.toFixed(2)} m`);
    assert.ok(extent > 0.3, `${camera.name}'s path spans ${extent} m`);
    const [frame] = await server.getJson(`/api/frames?from=${target}&to=${target}`);
    const pose = frame.mov.find((m) => m.c === index);
    assert.ok(pose && pose.corners.length === 4, `${camera.name} is posed at frame ${target}`);
    assert.ok(drawn.cameras[camera.name].truth.length > 0, `${camera.name} shows the objects it looks at`);
  }

  // The canvases really show the tracks: the centre dot's pixel has the track's class colour.
  const colours = await page.evaluate(() => {
    const viewer = window.mvtrackViewer;
    const out = [];
    for (const view of viewer.views) {
      const ctx = view.canvas.getContext('2d');
      for (const t of view.drawn.tracks) {
        const [x, y] = [Math.round(t.u * view.scale), Math.round(t.v * view.scale)];
        if (x < 0 || y < 0 || x >= view.canvas.width || y >= view.canvas.height) continue;
        const [r, g, b] = ctx.getImageData(x, y, 1, 1).data;
        const hex = viewer.classColour(viewer.track(t.id).class);
        const want = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
        out.push(Math.abs(r - want[0]) + Math.abs(g - want[1]) + Math.abs(b - want[2]));
      }
    }
    return out;
  });
  const coloured = colours.filter((d) => d <= MAX_COLOUR_DISTANCE).length;
  console.log(`${coloured}/${colours.length} drawn track centres show their class colour`);
  assert.ok(colours.length > 0 && coloured >= 0.8 * colours.length, `coloured ${coloured} of ${colours.length}`);

  // The pictures come from the videos: the picture shown is the target frame's.
  const imageFrames = await page.evaluate(() => window.mvtrackViewer.views.map((v) => v.imageFrame));
  assert.deepEqual(imageFrames, summary.cameras.map(() => target));

  // Selecting a track (the one seen by most cameras) shows its range and cameras.
  const chosen = [...summary.tracks].sort((a, b) => b.cameras.length - a.cameras.length)[0];
  await page.locator(`#tracks tr[data-id="${chosen.id}"]`).click();
  const panel = await page.locator('#selected').innerText();
  assert.match(panel, new RegExp(`track ${chosen.id} `));
  assert.match(panel, new RegExp(`frames ${chosen.first}–${chosen.last}`));
  for (const [name] of chosen.cameras) assert.ok(panel.includes(name), `panel names camera ${name}: ${panel}`);
  assert.equal(await page.evaluate(() => window.mvtrackViewer.selected), chosen.id);
  await page.keyboard.press('Escape');
  assert.equal(await page.evaluate(() => window.mvtrackViewer.selected), null);

  // Play for a moment: frames advance, and the page keeps up.
  await page.keyboard.press(' ');
  await waitUntil(page, (f) => window.mvtrackViewer.frame >= f + 10, target, { timeout: 20000 });
  await page.keyboard.press(' ');

  if (screenshot) {
    await page.evaluate((f) => window.mvtrackViewer.setFrame(f), target);
    await page.locator(`#tracks tr[data-id="${select ?? chosen.id}"]`).click();
    await waitUntil(page,
      (f) => window.mvtrackViewer.drawn.frame === f && window.mvtrackViewer.views.every((v) => v.ready(f)), target);
    await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
    await page.screenshot({ path: screenshot });
    console.log(`screenshot: ${screenshot}`);
  }
  assert.deepEqual(errors, [], 'no errors on the page');
} finally {
  await browser.close();
  await server.stop();
}
console.log('viewer e2e: ok');
