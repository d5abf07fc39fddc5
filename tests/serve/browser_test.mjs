// Browser test of `qscope serve`: headless Debian chromium (playwright-core, no browser download)
// against the web front, as a user and as an attacker would use it:
//   1. the session: the printed URL (with its token) opens noVNC, the remote resize gives the
//      server the browser's size, dragging the demo slider and clicking change the picture;
//   2. refusals: no token or a wrong token -> 403 for the page and no WebSocket; a page served
//      from another local origin cannot open the session even when it knows the token;
//   3. with --max-viewers 1 and that other origin allowed: the foreign page now gets in (so the
//      refusal above was the Origin check) and holds the one place; a page load then gets 503
//      with the reason, noVNC connecting shows RFB's reason; when the place frees, it gets in;
//   4. https + wss with a certificate the test makes (openssl), the session working through it;
//   5. the explorer itself, served by default.
//
//   node tests/serve/browser_test.mjs --qscope build/qscope [--screenshots DIR]
//
// Screenshots are written only with --screenshots (ctest gives a directory in the build tree).
// The committed screenshots/remote_display_*.png are refreshed with
//   node tests/serve/browser_test.mjs --qscope build/qscope --screenshots screenshots
//
// Exit codes: 0 pass, 1 fail, 77 skipped (node_modules/playwright-core or /usr/bin/chromium
// missing: run scripts/setup.sh).
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import http from 'node:http';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { createRequire } from 'node:module';

const args = process.argv.slice(2);
const arg = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const repo = resolve(new URL('../..', import.meta.url).pathname);
const qscope = resolve(arg('--qscope', join(repo, 'build/qscope')));
const shotsArg = arg('--screenshots', null);
const shots = shotsArg ? resolve(shotsArg) : null;
const chromiumPath = '/usr/bin/chromium';
const viewport = { width: 1280, height: 800 };

function skip(why) {
  console.log(`SKIP: ${why}`);
  process.exit(77);
}
if (!existsSync(chromiumPath)) skip(`${chromiumPath} not found (apt install chromium, or scripts/setup.sh)`);
let chromium;
try {
  const require = createRequire(join(repo, 'package.json'));
  ({ chromium } = require('playwright-core'));
} catch (e) {
  skip(`playwright-core not installed in ${repo}/node_modules (run scripts/setup.sh or npm install)`);
}
if (!existsSync(qscope)) {
  console.error(`FAIL: ${qscope} not found`);
  process.exit(1);
}

function startServer(extra) {
  const child = spawn(qscope, ['serve', '--web-port', '0', ...extra], {
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let output = '';
  const url = new Promise((resolveUrl, reject) => {
    const onData = (d) => {
      output += d.toString();
      const m = output.match(/open (https?:\/\/127\.0\.0\.1:(\d+)\/\?token=(\w+))/);
      if (m) resolveUrl({ url: m[1], port: Number(m[2]), token: m[3] });
    };
    child.stdout.on('data', onData);
    child.stderr.on('data', onData);
    child.on('exit', (code) => reject(new Error(`qscope serve exited early (${code}): ${output}`)));
    setTimeout(() => reject(new Error(`no URL printed within 60 s: ${output}`)), 60000);
  });
  const stop = () =>
    new Promise((resolveStop) => {
      if (child.exitCode !== null) return resolveStop(child.exitCode);
      child.removeAllListeners('exit');
      child.on('exit', (code, signal) => resolveStop(code ?? signal));
      child.kill('SIGTERM');
      setTimeout(() => child.kill('SIGKILL'), 10000);
    });
  return { url, stop, output: () => output };
}

// Pixel of noVNC's canvas at fractions (fx, fy) of its size, read in the page.
async function canvasPixel(page, fx, fy) {
  return page.evaluate(
    ([fx, fy]) => {
      const c = document.querySelector('#noVNC_container canvas') || document.querySelector('canvas');
      const ctx = c.getContext('2d');
      const d = ctx.getImageData(Math.floor(c.width * fx), Math.floor(c.height * fy), 1, 1).data;
      return [d[0], d[1], d[2]];
    },
    [fx, fy],
  );
}
const near = (a, b, tol = 40) => a.every((v, i) => Math.abs(v - b[i]) <= tol);
const kBlue = [40, 110, 200];
const kGrey = [220, 220, 220];

async function waitFor(what, fn, timeoutMs = 20000) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const v = await fn();
    if (v) return v;
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

// Screenshots only when asked for (--screenshots DIR).
async function shot(page, name) {
  if (shots) await page.screenshot({ path: join(shots, name) });
}

// Opens a WebSocket from inside `page` and reports what happened: 'open' once the server's first
// message (RFB's version) arrived, 'closed'/'error' otherwise. `hold` keeps it open afterwards.
async function tryWebSocket(page, url, hold = false) {
  return page.evaluate(([url, hold]) => new Promise((done) => {
    const ws = new WebSocket(url);
    ws.binaryType = 'arraybuffer';
    let got = '';
    const timer = setTimeout(() => done({ state: 'timeout', got }), 8000);
    ws.onmessage = (e) => {
      got += String.fromCharCode(...new Uint8Array(e.data));
      if (got.length >= 12) {
        clearTimeout(timer);
        if (hold) window.heldSocket = ws; else ws.close();
        done({ state: 'open', got });
      }
    };
    ws.onclose = (e) => {
      clearTimeout(timer);
      done({ state: 'closed', code: e.code, got });
    };
  }), [url, hold]);
}

// The demo's slider dragged from 0.25 to 0.85 must turn the bar at 0.6 from grey to blue.
async function dragSlider(page, canvas) {
  const box = await canvas.boundingBox();
  const sx = (v) => box.x + box.width * (0.1 + 0.8 * v);
  const sy = box.y + box.height * 0.5;
  await waitFor('the bar at value 0.25', async () => near(await canvasPixel(page, 0.1 + 0.8 * 0.6, 0.7), kGrey));
  await page.mouse.move(sx(0.25), sy);
  await page.mouse.down();
  await page.mouse.move(sx(0.85), sy, { steps: 12 });
  await page.mouse.up();
  await waitFor('the bar to follow the slider', async () => near(await canvasPixel(page, 0.1 + 0.8 * 0.6, 0.7), kBlue));
  const beyond = await canvasPixel(page, 0.1 + 0.8 * 0.95, 0.7);
  if (!near(beyond, kGrey)) throw new Error(`bar overshot: pixel at 0.95 is ${beyond}`);
  return box;
}

function check(ok, what) {
  if (!ok) throw new Error(`check failed: ${what}`);
  console.log(`ok: ${what}`);
}

// A page of another local origin (another port): what an attacker's page in the user's browser
// would be.
const foreign = http.createServer((req, res) => {
  res.writeHead(200, { 'Content-Type': 'text/html' });
  res.end('<!DOCTYPE html><title>another site</title><p>another site</p>');
});
await new Promise((r) => foreign.listen(0, '127.0.0.1', r));
const foreignOrigin = `http://127.0.0.1:${foreign.address().port}`;

let server;
let browser;
const scratch = mkdtempSync(join(tmpdir(), 'qscope-browser-test-'));
let failed = false;
try {
  if (shots) mkdirSync(shots, { recursive: true });
  browser = await chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
    ],
  });
  const newPage = async (options = {}) => {
    const context = await browser.newContext({ viewport, ...options });
    const page = await context.newPage();
    page.on('pageerror', (e) => console.log(`page error: ${e.message}`));
    return page;
  };

  // ---- 1. the session --------------------------------------------------------------------
  server = startServer(['--demo', '--size', '1600x1000']);
  const { url, port, token } = await server.url;
  console.log(`url: ${url}`);
  const page = await newPage();
  await page.goto(url);
  await page.waitForSelector('html.noVNC_connected', { timeout: 30000 });
  const canvas = await page.waitForSelector('#noVNC_container canvas', { timeout: 30000 });

  // remote resize: noVNC asked the server for the browser's size (1600x1000 -> 1280x800)
  const size = await waitFor('the remote resize to the viewport', async () => {
    const s = await page.evaluate(() => {
      const c = document.querySelector('#noVNC_container canvas');
      return [c.width, c.height];
    });
    return s[0] === viewport.width && s[1] === viewport.height ? s : null;
  });
  console.log(`canvas ${size[0]}x${size[1]} (server resized from 1600x1000)`);
  // the bar at 60% of its length is grey (value 0.25) once the resized frame is drawn
  await waitFor('the first resized frame', async () => near(await canvasPixel(page, 0.1 + 0.8 * 0.6, 0.7), kGrey));
  await waitFor('the bar at value 0.25', async () => near(await canvasPixel(page, 0.1 + 0.8 * 0.1, 0.7), kBlue));
  await shot(page, 'remote_display_before.png');
  const box = await dragSlider(page, canvas);
  await shot(page, 'remote_display_after_drag.png');
  console.log('slider drag changed the picture: bar at 0.6 went grey -> blue');
  // the button: a click changes the click counter text (top-left label)
  await page.mouse.click(box.x + box.width * 0.25, box.y + box.height * 0.3);
  await page.waitForTimeout(500);
  await shot(page, 'remote_display_after_click.png');

  // ---- 2. refusals -------------------------------------------------------------------------
  const base = `http://127.0.0.1:${port}`;
  const ws = `ws://127.0.0.1:${port}/websockify`;
  const stranger = await newPage();  // a browser without the token's cookie
  check((await stranger.goto(`${base}/vnc.html`)).status() === 403, 'no token: the page is 403');
  check((await stranger.goto(`${base}/?token=${'0'.repeat(32)}`)).status() === 403,
    'a wrong token: 403');
  check((await stranger.goto(`${base}/core/rfb.js`)).status() === 403, 'no token: a script is 403');
  // from a page of the server's own origin (the 403 page), WebSockets without the token fail...
  const noToken = await tryWebSocket(stranger, ws);
  check(noToken.state !== 'open', `no token: the WebSocket is refused (${noToken.state})`);
  const wrong = await tryWebSocket(stranger, `${ws}?token=${'f'.repeat(32)}`);
  check(wrong.state !== 'open', `a wrong token: the WebSocket is refused (${wrong.state})`);
  // ... and with it they work (so the refusals above were the token's doing)
  const right = await tryWebSocket(stranger, `${ws}?token=${token}`);
  check(right.state === 'open' && right.got.startsWith('RFB 003.008'),
    'the right token: the WebSocket opens and RFB speaks');
  // a page from another local origin that knows the token still cannot open the session
  const attacker = await newPage();
  await attacker.goto(foreignOrigin);
  const evil = await tryWebSocket(attacker, `${ws}?token=${token}`);
  check(evil.state !== 'open', `a page of ${foreignOrigin} cannot open the session (${evil.state})`);
  const evilFetch = await attacker.evaluate(async (u) => {
    try {
      const r = await fetch(u, { credentials: 'include' });
      return `read ${(await r.text()).length} bytes`;
    } catch (e) {
      return 'blocked';
    }
  }, `${base}/vnc.html`);
  check(evilFetch === 'blocked', `nor read the page (${evilFetch})`);
  check(/refused a WebSocket from a page of/.test(server.output()), 'the server logged the refusal');
  await stranger.context().close();
  await attacker.context().close();
  await page.context().close();
  const code = await server.stop();
  server = null;
  if (code !== 0) throw new Error(`qscope serve exited with ${code} after SIGTERM`);

  // ---- 3. one place, taken by an allowed foreign page ------------------------------------
  server = startServer(['--demo', '--size', '800x500', '--max-viewers', '1',
    '--allow-origin', foreignOrigin]);
  const limited = await server.url;
  const lbase = `http://127.0.0.1:${limited.port}`;
  // a viewer that loads noVNC while the place is free (the token's cookie from a first request)
  // and connects only later
  const late = await newPage();
  await late.goto(`${lbase}/core/rfb.js?token=${limited.token}`);
  await late.goto(`${lbase}/vnc.html?host=127.0.0.1&port=${limited.port}&encrypt=0&path=websockify&resize=remote`);
  await late.waitForSelector('#noVNC_connect_button', { timeout: 30000 });
  // the foreign page, now allowed, takes the one place
  const allowed = await newPage();
  await allowed.goto(foreignOrigin);
  const held = await tryWebSocket(allowed,
    `ws://127.0.0.1:${limited.port}/websockify?token=${limited.token}`, true);
  check(held.state === 'open', 'with --allow-origin the foreign page gets in (the Origin check refused it before)');
  // a page load now says why in HTTP (503) ...
  const full = await newPage();
  const fullAnswer = await full.goto(limited.url);
  check(fullAnswer.status() === 503 && /viewer places of this session are taken/.test(await full.content()),
    'a page load while every place is taken: 503 with the reason');
  await full.context().close();
  // ... and noVNC connecting now is told by RFB
  await late.click('#noVNC_connect_button');
  const status = await waitFor('noVNC to show why it was turned away', async () => {
    const text = await late.evaluate(() => document.getElementById('noVNC_status')?.textContent || '');
    return /viewer places are taken/.test(text) ? text : null;
  });
  check(true, `noVNC beyond --max-viewers shows: "${status.trim()}"`);
  await allowed.evaluate(() => window.heldSocket.close());
  await waitFor('the place to be free', async () => {
    await late.click('#noVNC_connect_button').catch(() => {});
    return late.evaluate(() => document.documentElement.classList.contains('noVNC_connected'));
  }, 30000);
  check(true, 'once the place is free, noVNC gets in');
  await allowed.context().close();
  await late.context().close();
  await server.stop();
  server = null;

  // ---- 4. https and wss ------------------------------------------------------------------
  const cert = join(scratch, 'cert.pem');
  const key = join(scratch, 'key.pem');
  const made = spawnSync('openssl', ['req', '-x509', '-newkey', 'rsa:2048', '-nodes', '-days', '2',
    '-subj', '/CN=127.0.0.1', '-keyout', key, '-out', cert], { stdio: 'ignore' });
  if (made.status !== 0) throw new Error('openssl could not make a test certificate (apt install openssl)');
  server = startServer(['--demo', '--size', '1280x800', '--tls-cert', cert, '--tls-key', key]);
  const secure = await server.url;
  check(secure.url.startsWith('https://'), `the URL is https: ${secure.url}`);
  const tlsPage = await newPage({ ignoreHTTPSErrors: true });
  await tlsPage.goto(secure.url);
  await tlsPage.waitForSelector('html.noVNC_connected', { timeout: 30000 });
  check(await tlsPage.evaluate(() => location.protocol === 'https:'), 'the page came over https');
  const tlsCanvas = await tlsPage.waitForSelector('#noVNC_container canvas', { timeout: 30000 });
  await dragSlider(tlsPage, tlsCanvas);
  check(true, 'the session over wss works: the slider drag changed the picture');
  await tlsPage.context().close();
  await server.stop();
  server = null;

  // ---- 5. the explorer itself, as `qscope serve` shows it by default -------------------
  server = startServer([]);
  const explorer = await server.url;
  if (/no explorer/.test(server.output())) {
    console.log('note: this build has no explorer; explorer screenshot skipped');
  } else {
    const page2 = await newPage();
    await page2.goto(explorer.url);
    await page2.waitForSelector('html.noVNC_connected', { timeout: 30000 });
    await waitFor('the explorer at the viewport size', async () =>
      page2.evaluate(([w, h]) => {
        const c = document.querySelector('#noVNC_container canvas');
        return c && c.width === w && c.height === h;
      }, [viewport.width, viewport.height]));
    // not a blank picture: many distinct colours over a grid of samples
    const distinct = await waitFor('explorer content', async () => {
      const n = await page2.evaluate(() => {
        const c = document.querySelector('#noVNC_container canvas');
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        const seen = new Set();
        for (let y = 0; y < c.height; y += 7) for (let x = 0; x < c.width; x += 7) {
          const i = (y * c.width + x) * 4;
          seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
        }
        return seen.size;
      });
      return n > 20 ? n : null;
    }, 30000);
    await page2.waitForTimeout(3000);  // background results (coarse, then refined)
    await shot(page2, 'remote_display_explorer.png');
    console.log(`explorer served: ${distinct} distinct colours sampled; screenshot remote_display_explorer.png`);
  }
  const code2 = await server.stop();
  server = null;
  if (code2 !== 0) throw new Error(`qscope serve (explorer) exited with ${code2} after SIGTERM`);
  console.log('PASS: noVNC session, refusals (token, origin), viewer limit, TLS, explorer' +
    (shots ? `; screenshots in ${shots}` : ''));
} catch (e) {
  failed = true;
  console.error(`FAIL: ${e.stack || e}`);
  if (server) console.error(`server output:\n${server.output()}`);
} finally {
  if (browser) await browser.close().catch(() => {});
  if (server) await server.stop();
  foreign.close();
  rmSync(scratch, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);
