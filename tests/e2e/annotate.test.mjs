// End-to-end: annotate a simulated trial in headless Chromium.
//   node annotate.test.mjs --mvtrack <binary> --source <repo root> --work <scratch dir> [--screenshot <png>]
// The trial is simulated with zero click noise, so its annotation file holds every landmark's
// true pixel (or null where the simulator found it not visible). The test reads those through
// a first annotate server, deletes the file, then in the browser clicks every point at its
// true pixel (one placed a few pixels off and dragged onto the truth, one placed and undone,
// invisible ones marked with the key), solves, saves, and checks the solve's RMS and the file
// read back by a fresh server.

import assert from 'node:assert/strict';
import { mkdirSync, readFileSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import { join } from 'node:path';

import { args, launchBrowser, runMvtrack, startApp, waitUntil } from './harness.mjs';

const ZOOM = 16;                // css px per image px while clicking: 1 css px = 1/16 image px
const MAX_CLICK_ERROR_PX = 0.1;
const MAX_RMS_PX = 1.0;

const { mvtrack, source, work, screenshot } = args();
assert.ok(mvtrack && source && work, 'usage: --mvtrack <binary> --source <repo> --work <dir>');
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });

// A TSD config whose simulated clicks are exact.
const config = join(work, 'rig.yaml');
const tsd = readFileSync(join(source, 'configs', 'tsd.yaml'), 'utf8');
assert.match(tsd, /^simulation: \{\}$/m);
writeFileSync(config, tsd.replace(/^simulation: \{\}$/m, 'simulation: {annotation_click_noise_px: 0}'));
const trial = join(work, 'trial');
runMvtrack(mvtrack, ['simulate', trial, '--config', config, '--duration', '2', '--seed', '11', '--render-videos']);

// The true pixels, through the app's own reader.
let server = await startApp(mvtrack, ['annotate', trial, '--config', config]);
const truth = await server.getJson('/api/session');
await server.stop();
const annotationsPath = truth.annotations_path;
rmSync(annotationsPath);
const truthOf = (camera, group, point) =>
  truth.cameras.find((c) => c.name === camera).points.find((p) => p.group === group && p.point === point);

server = await startApp(mvtrack, ['annotate', trial, '--config', config]);
const browser = await launchBrowser();
try {
  const page = await browser.newPage({ viewport: { width: 1500, height: 860 } });
  const errors = [];
  page.on('pageerror', (error) => errors.push(error.message));
  await page.goto(server.url);
  // The token in the printed URL became an HttpOnly, SameSite=Strict cookie, and the address
  // bar no longer shows it.
  assert.equal(new URL(page.url()).search, '', `redirected to the page without the token: ${page.url()}`);
  const [cookie] = (await page.context().cookies()).filter((c) => `${c.name}=${c.value}` === server.cookie);
  assert.ok(cookie && cookie.httpOnly && cookie.sameSite === 'Strict', `access cookie: ${JSON.stringify(cookie)}`);
  await page.evaluate(() => window.annotator.ready);
  const fresh = await page.evaluate(() => window.annotator.state().session);
  assert.ok(fresh.cameras.every((c) => c.points.every((p) => p.state === 'todo')), 'annotations were deleted');
  // The rendered videos are smaller than the cameras: the page must still show camera pixels.
  const shown = await page.evaluate(() => [window.annotator.view.image.width, window.annotator.view.image.height]);
  assert.deepEqual(shown, [fresh.cameras[0].width, fresh.cameras[0].height]);
  assert.match(await page.textContent('#image-source'), /video background/);

  const clientOf = (u, v) => page.evaluate(([a, b, s]) => {
    window.annotator.centerOn(a, b, s);
    return window.annotator.imageToClient(a, b);
  }, [u, v, ZOOM]);
  const idle = () => page.evaluate(() => window.annotator.idle());
  const pointState = (ci, pi) => page.evaluate(([c, p]) => window.annotator.state().session.cameras[c].points[p], [ci, pi]);

  let clicked = 0;
  let invisible = 0;
  for (let ci = 0; ci < fresh.cameras.length; ci++) {
    const camera = fresh.cameras[ci];
    await page.evaluate((i) => window.annotator.selectCamera(i), ci);
    await idle();
    for (let pi = 0; pi < camera.points.length; pi++) {
      const { group, point } = camera.points[pi];
      const target = truthOf(camera.name, group, point);
      await page.evaluate((i) => window.annotator.selectPoint(i), pi);
      if (!target.pixel) {
        await page.keyboard.press('i');
        await idle();
        assert.equal((await pointState(ci, pi)).state, 'invisible');
        invisible++;
        continue;
      }
      const [u, v] = target.pixel;
      if (ci === 0 && pi === 0) {
        // Place 3 px off, then drag the marker onto the true pixel.
        const off = await clientOf(u + 3, v - 2);
        await page.mouse.click(off.x, off.y);
        await idle();
        await page.evaluate((i) => window.annotator.selectPoint(i), pi);
        const placed = (await pointState(ci, pi)).pixel;
        const from = await clientOf(placed[0], placed[1]);
        const to = await page.evaluate(([a, b]) => window.annotator.imageToClient(a, b), [u, v]);
        await page.mouse.move(from.x, from.y);
        await page.mouse.down();
        await page.mouse.move((from.x + to.x) / 2, (from.y + to.y) / 2, { steps: 4 });
        await page.mouse.move(to.x, to.y, { steps: 4 });
        await page.mouse.up();
        await idle();
      } else if (ci === 1 && pi === 0) {
        // Place it wrongly and undo: the point is to do again.
        const wrong = await clientOf(u + 40, v + 40);
        await page.mouse.click(wrong.x, wrong.y);
        await idle();
        await page.keyboard.press('u');
        await idle();
        assert.equal((await pointState(ci, pi)).state, 'todo', 'undo returns the point to "todo"');
        await page.evaluate((i) => window.annotator.selectPoint(i), pi);
        const at = await clientOf(u, v);
        await page.mouse.click(at.x, at.y);
        await idle();
      } else {
        const at = await clientOf(u, v);
        await page.mouse.click(at.x, at.y);
        await idle();
      }
      const placed = await pointState(ci, pi);
      assert.equal(placed.state, 'placed', `${camera.name} ${group} ${point}`);
      const error = Math.hypot(placed.pixel[0] - u, placed.pixel[1] - v);
      assert.ok(error < MAX_CLICK_ERROR_PX, `${camera.name} ${group} ${point}: clicked ${error.toFixed(3)} px from the truth`);
      clicked++;
    }
  }
  console.log(`clicked ${clicked} points, marked ${invisible} invisible`);

  // Solve with the key, save with the button.
  await page.evaluate(() => window.annotator.selectCamera(0));
  await idle();
  await page.evaluate(() => window.annotator.view.fit());
  await page.keyboard.press('Enter');
  await waitUntil(page, () => window.annotator.state().solve !== null);
  const solve = await page.evaluate(() => window.annotator.state().solve);
  console.log(`solve: RMS ${solve.rms_px.toFixed(4)} px, max ${solve.max_px.toFixed(4)} px over ${solve.num_points} points; ` +
              solve.cameras.map((c) => `${c.camera} ${c.solved ? c.rms_px.toFixed(3) : 'not solved'}`).join(', '));
  assert.equal(solve.num_points, clicked);
  assert.ok(solve.accepted, solve.rejection);
  assert.ok(solve.rms_px < MAX_RMS_PX, `RMS ${solve.rms_px} px`);
  assert.ok(solve.cameras.every((c) => c.solved), 'every camera solved');
  await page.click('button[data-action="save"]');
  await waitUntil(page, () => document.getElementById('message').textContent === 'saved');
  assert.match(await page.textContent('#solve'), /RMS 0\.\d\d px/);
  if (screenshot) {
    await page.evaluate(() => window.annotator.selectPoint(1));
    await page.mouse.move(...Object.values(await page.evaluate(() => {
      const p = window.annotator.state().session.cameras[0].points[1].pixel;
      return window.annotator.imageToClient(p[0] + 14, p[1] + 10);
    })));
    await page.waitForTimeout(200);
    await page.screenshot({ path: screenshot });
    console.log(`wrote ${screenshot}`);
  }
  assert.deepEqual(errors, [], 'no page errors');
} finally {
  await browser.close();
  await server.stop();
}

// The written file, read back by a fresh server (the TSD reader) and compared with the truth.
assert.ok(existsSync(annotationsPath));
server = await startApp(mvtrack, ['annotate', trial, '--config', config]);
const saved = await server.getJson('/api/session');
await server.stop();
let compared = 0;
for (const camera of saved.cameras)
  for (const p of camera.points) {
    const t = truthOf(camera.name, p.group, p.point);
    if (!t.pixel) { assert.equal(p.state, 'invisible', `${camera.name} ${p.group} ${p.point}`); continue; }
    assert.equal(p.state, 'placed');
    assert.ok(Math.hypot(p.pixel[0] - t.pixel[0], p.pixel[1] - t.pixel[1]) < MAX_CLICK_ERROR_PX);
    compared++;
  }
console.log(`file ${annotationsPath}: ${compared} points within ${MAX_CLICK_ERROR_PX} px of the truth`);
console.log('PASS');
