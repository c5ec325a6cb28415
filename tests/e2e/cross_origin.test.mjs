// End-to-end: pages of other origins cannot use a running mvtrack server, not even in the
// owner's browser, which holds the access cookie.
//   node cross_origin.test.mjs --mvtrack <binary> --source <repo root> --work <scratch dir>
// Simulates a short trial and starts `mvtrack annotate` on it. Chromium opens the printed URL
// (so it holds the cookie), then
//   1. loads a page from ANOTHER port of 127.0.0.1 (a small node http server: the same site,
//      another origin) whose script tries GET, POST and PUT on the API with and without
//      credentials, no-cors requests, a form POST and an <img>;
//   2. loads a page as evil.test:PORT, a name the browser resolves to 127.0.0.1 (DNS
//      rebinding: the attacker's page and the server are then the same origin), whose script
//      tries the same-origin GET and POST.
// Asserts that no attempt got an answer it could read (other than 403), that every request
// that reached the server was refused (403/405, from its -v log), that the annotation files on
// disk are unchanged, and that the owner's page still works afterwards.

import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { existsSync, mkdirSync, readFileSync, rmSync, statSync } from 'node:fs';
import { join } from 'node:path';

import { args, launchBrowser, runMvtrack, startApp, waitUntil } from './harness.mjs';

const { mvtrack, work } = args();
assert.ok(mvtrack && work, 'usage: --mvtrack <binary> --source <repo> --work <dir>');
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
const trial = join(work, 'trial');
runMvtrack(mvtrack, ['simulate', trial, '--duration', '1', '--seed', '3', '--quiet']);

// The attacks, run in the attacker's page; each resolves to what the page could see.
function attackScript(target, point) {
  return `
const target = ${JSON.stringify(target)};
const point = ${JSON.stringify(point)};
async function attempt(url, init) {
  try {
    const response = await fetch(url, init);
    let body = '';
    try { body = await response.text(); } catch {}
    return { outcome: response.type === 'opaque' ? 'opaque' : 'answer', status: response.status, body };
  } catch (error) {
    return { outcome: 'failed', error: String(error) };
  }
}
function image(url) {
  return new Promise((resolve) => {
    const img = new Image();
    img.onload = () => resolve({ outcome: 'answer', status: 200, body: 'image ' + img.width + 'x' + img.height });
    img.onerror = () => resolve({ outcome: 'failed', error: 'image error' });
    img.src = url;
  });
}
function form(url) {
  return new Promise((resolve) => {
    const frame = document.createElement('iframe');
    frame.name = 'sink';
    document.body.appendChild(frame);
    const f = document.createElement('form');
    f.method = 'POST'; f.action = url; f.enctype = 'text/plain'; f.target = 'sink';
    const field = document.createElement('input');
    field.name = '{"camera":"back","skipped":true,"x":"'; field.value = '"}';
    f.appendChild(field);
    document.body.appendChild(f);
    frame.onload = () => resolve({ outcome: 'navigated' });
    setTimeout(() => resolve({ outcome: 'navigated (no load event)' }), 3000);
    f.submit();
  });
}
window.attacks = (async () => ({
  'GET /api/session': await attempt(target + '/api/session', { credentials: 'omit' }),
  'GET /api/session with credentials': await attempt(target + '/api/session', { credentials: 'include' }),
  'GET /api/session no-cors': await attempt(target + '/api/session', { mode: 'no-cors', credentials: 'include' }),
  'POST /api/save text/plain with credentials': await attempt(target + '/api/save',
      { method: 'POST', credentials: 'include', headers: { 'Content-Type': 'text/plain' }, body: '{}' }),
  'POST /api/save no-cors': await attempt(target + '/api/save',
      { method: 'POST', mode: 'no-cors', credentials: 'include', body: '{}' }),
  'PUT /api/point json with credentials': await attempt(target + '/api/point',
      { method: 'PUT', credentials: 'include', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(point) }),
  'POST /api/camera json': await attempt(target + '/api/camera',
      { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: '{"camera":"back","skipped":true}' }),
  'GET /api/image/back.png as <img>': await image(target + '/api/image/back.png'),
  'POST /api/save as a form': await form(target + '/api/save'),
}))();
`;
}

// The files the attacks must leave alone.
const server = await startApp(mvtrack, ['annotate', trial, '-v'], { captureStderr: true });
const session = await server.getJson('/api/session');
const annotationsPath = session.annotations_path;
const sidePath = annotationsPath.replace(/\.yaml$/, '.annotate.json');
const before = { bytes: readFileSync(annotationsPath), mtime: statSync(annotationsPath).mtimeMs, side: existsSync(sidePath) };
const port = new URL(server.origin).port;
const point = { camera: 'back', group: 'table', point: 'ul', state: 'invisible' };

// The attacker's server: another port of the same loopback address.
const attacker = createServer((request, response) => {
  response.writeHead(200, { 'Content-Type': 'text/html' });
  response.end(`<!doctype html><title>not mvtrack</title><script>${attackScript(server.origin, point)}</script>`);
});
await new Promise((resolve) => attacker.listen(0, '127.0.0.1', resolve));
const attackerOrigin = `http://127.0.0.1:${attacker.address().port}`;

// evil.test resolves to loopback, and Chromium's own Local/Private Network Access checks
// (which already stop a rebound page's requests in Chromium 156) are off: what stops the
// attacks must be the server.
const browser = await launchBrowser([
  '--host-resolver-rules=MAP evil.test 127.0.0.1',
  '--disable-features=LocalNetworkAccessChecks,BlockInsecurePrivateNetworkRequests,PrivateNetworkAccessSendPreflights']);
const context = await browser.newContext();
const serverLines = (from) => server.log.slice(from).filter((l) => /web server: [A-Z]+ \S+ -> \d+/.test(l));
let refusedAll = true;
try {
  // The owner opens the printed URL: the context now holds the cookie.
  const owner = await context.newPage();
  await owner.goto(server.url);
  await owner.evaluate(() => window.annotator.ready);
  assert.ok((await context.cookies()).some((c) => `${c.name}=${c.value}` === server.cookie), 'the browser holds the cookie');
  await owner.close();
  await new Promise((resolve) => setTimeout(resolve, 1000));  // its last requests are answered and logged

  // 1. Another port of 127.0.0.1.
  let mark = server.log.length;
  const page = await context.newPage();
  await page.goto(`${attackerOrigin}/`);
  await waitUntil(page, () => window.attacks !== undefined);
  const attacks = await page.evaluate(() => window.attacks);
  await page.waitForTimeout(500);  // the form's request is logged
  for (const [name, seen] of Object.entries(attacks)) {
    console.log(`from ${attackerOrigin}: ${name}: ${JSON.stringify(seen).slice(0, 160)}`);
    assert.ok(seen.outcome !== 'answer', `${name}: the attacker's page read an answer: ${JSON.stringify(seen)}`);
    if (seen.outcome === 'opaque') assert.equal(seen.body, '', `${name}: an opaque answer has no body`);
  }
  let lines = serverLines(mark);
  console.log(lines.join('\n'));
  for (const line of lines) {
    const ok = / -> (403|405)$/.test(line);
    refusedAll &&= ok;
    assert.ok(ok, `the server served an attacker's request: ${line}`);
  }
  for (const expected of ['GET /api/session -> 403', 'POST /api/save -> 403', 'OPTIONS /api/point -> 405',
                          'OPTIONS /api/camera -> 405', 'GET /api/image/back.png -> 403'])
    assert.ok(lines.some((l) => l.endsWith(expected)), `the server saw and refused "${expected}"`);
  assert.ok(!lines.some((l) => / PUT /.test(l)), 'no PUT got past its preflight');
  await page.close();

  // 2. DNS rebinding: the attacker's page served as evil.test:PORT, then same-origin requests
  // that reach the mvtrack server on 127.0.0.1:PORT.
  mark = server.log.length;
  const rebound = await context.newPage();
  const reboundOrigin = `http://evil.test:${port}`;
  await rebound.route(`${reboundOrigin}/rebind.html`, (route) => route.fulfill({
    contentType: 'text/html', body: `<!doctype html><script>${attackScript(reboundOrigin, point)}</script>` }));
  const direct = await rebound.goto(`${reboundOrigin}/annotate/`);
  assert.equal(direct.status(), 403, 'the page itself, through a rebound name');
  await rebound.goto(`${reboundOrigin}/rebind.html`);
  await waitUntil(rebound, () => window.attacks !== undefined);
  const same = await rebound.evaluate(() => window.attacks);
  for (const [name, seen] of Object.entries(same)) {
    console.log(`from ${reboundOrigin}: ${name}: ${JSON.stringify(seen).slice(0, 160)}`);
    assert.ok(seen.outcome !== 'answer' || seen.status === 403, `${name}: ${JSON.stringify(seen)}`);
  }
  assert.equal(same['GET /api/session with credentials'].status, 403);
  assert.match(same['GET /api/session with credentials'].body, /is not this server/);
  assert.equal(same['PUT /api/point json with credentials'].status, 403);
  lines = serverLines(mark);
  console.log(lines.join('\n'));
  for (const line of lines) assert.ok(/ -> 403$/.test(line), `served through a rebound name: ${line}`);
  assert.ok(lines.some((l) => l.endsWith('PUT /api/point -> 403')), 'the rebound PUT reached the server and was refused');
  await rebound.close();

  // The owner's page (cookie, no token in the URL now) still reads the session.
  const again = await context.newPage();
  await again.goto(`${server.origin}/annotate/`);
  await again.evaluate(() => window.annotator.ready);
  assert.equal(await again.evaluate(() => window.annotator.state().session.trial), session.trial);
  await again.close();
} finally {
  await browser.close();
  attacker.close();
  await server.stop();
}

const after = { bytes: readFileSync(annotationsPath), mtime: statSync(annotationsPath).mtimeMs, side: existsSync(sidePath) };
assert.ok(after.bytes.equals(before.bytes), 'the annotation file is unchanged');
assert.equal(after.mtime, before.mtime, 'the annotation file was not rewritten');
assert.equal(after.side, before.side, 'no side file appeared');
assert.ok(refusedAll);
console.log(`cross-origin e2e: ok (annotations ${annotationsPath} unchanged)`);
