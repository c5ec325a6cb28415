// Shared helpers of the end-to-end tests: start an `mvtrack <app> ... --port 0` server and
// read its URL line, drive Debian's Chromium headless through playwright-core, stop all.

import { spawn, execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { createInterface } from 'node:readline';

// ctest treats this exit code as "skipped" (SKIP_RETURN_CODE in CMakeLists.txt).
export const SKIP = 77;
export const CHROMIUM = process.env.MVTRACK_CHROMIUM || '/usr/bin/chromium';

// --name value pairs of process.argv.
export function args() {
  const out = {};
  const argv = process.argv.slice(2);
  for (let i = 0; i < argv.length; i += 2) out[argv[i].replace(/^--/, '')] = argv[i + 1];
  return out;
}

export function runMvtrack(mvtrack, argv) {
  return execFileSync(mvtrack, argv, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] });
}

// Starts `mvtrack <argv> --port 0` and resolves once the server printed its URL, with
//   url      the printed URL, http://127.0.0.1:PORT/<page>/?token=T (opening it sets the cookie)
//   origin   http://127.0.0.1:PORT
//   cookie   "mvtrack_token_PORT=T", the Cookie header a script sends (the server's access model
//            is in src/mvtrack/ui/web_access.h)
//   getJson(path)  GET origin+path as the owner (with the cookie); rejects on non-2xx
//   log      with { captureStderr: true }: the server's stderr lines so far (also echoed)
//   stop()   sends SIGTERM and waits for the exit code (rejects when it is not 0).
// Servers still running: a skip must end them, or their inherited stderr keeps ctest waiting.
const running = new Set();

function skip(message) {
  console.log(`SKIP: ${message}`);
  for (const child of running) child.kill('SIGKILL');
  process.exit(SKIP);
}

export function startApp(mvtrack, argv, { timeoutMs = 120000, captureStderr = false } = {}) {
  const child = spawn(mvtrack, [...argv, '--port', '0'], { stdio: ['ignore', 'pipe', captureStderr ? 'pipe' : 'inherit'] });
  running.add(child);
  child.on('exit', () => running.delete(child));
  const log = [];
  if (captureStderr) {
    createInterface({ input: child.stderr }).on('line', (line) => { log.push(line); process.stderr.write(`${line}\n`); });
  }
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  const url = new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`no URL from mvtrack ${argv.join(' ')} in ${timeoutMs} ms`)), timeoutMs);
    const lines = createInterface({ input: child.stdout });
    lines.on('line', (line) => {
      if (/^http:\/\/\S+$/.test(line.trim())) { clearTimeout(timer); resolve(line.trim()); }
    });
    exited.then(({ code }) => { clearTimeout(timer); reject(new Error(`mvtrack ${argv.join(' ')} exited with ${code} before serving`)); });
  });
  const stop = async () => {
    if (child.exitCode === null) child.kill('SIGTERM');
    const { code, signal } = await exited;
    if (code !== 0) throw new Error(`mvtrack ${argv[0]} ended with code ${code} signal ${signal}`);
  };
  return url.then((u) => {
    const parsed = new URL(u);
    const token = parsed.searchParams.get('token');
    if (!/^[0-9a-f]{64}$/.test(token ?? '')) throw new Error(`the printed URL carries no access token: ${u}`);
    const cookie = `mvtrack_token_${parsed.port}=${token}`;
    return { url: u, origin: parsed.origin, token, cookie, log, stop,
             getJson: (path) => getJson(new URL(path, parsed.origin), { headers: { cookie } }) };
  }, async (error) => { child.kill('SIGKILL'); throw error; });
}

// playwright-core's Chromium on Debian's binary (plus `extraArgs`); exits with SKIP when
// either is missing.
export async function launchBrowser(extraArgs = []) {
  let playwright;
  try {
    playwright = await import('playwright-core');
  } catch {
    skip('playwright-core is not installed (run npm ci in tests/e2e; scripts/setup.sh does)');
  }
  if (!existsSync(CHROMIUM)) {
    skip(`no Chromium at ${CHROMIUM} (apt-get install chromium; scripts/setup.sh does)`);
  }
  return playwright.chromium.launch({ executablePath: CHROMIUM, headless: true,
                                      args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', ...extraArgs] });
}

// page.waitForFunction without eval: the pages' Content-Security-Policy (script-src 'self')
// forbids the eval Playwright's polling uses, so poll with page.evaluate instead.
export async function waitUntil(page, predicate, arg, { timeout = 30000, interval = 50 } = {}) {
  const deadline = Date.now() + timeout;
  for (;;) {
    if (await page.evaluate(predicate, arg)) return;
    if (Date.now() > deadline) throw new Error(`waitUntil: timed out after ${timeout} ms: ${predicate}`);
    await new Promise((resolve) => setTimeout(resolve, interval));
  }
}

export async function getJson(url, init = {}) {
  const response = await fetch(url, init);
  if (!response.ok) throw new Error(`${url}: ${response.status} ${await response.text()}`);
  return response.json();
}
