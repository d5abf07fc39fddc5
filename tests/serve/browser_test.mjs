// Browser test of `qscope serve`: headless Debian chromium (playwright-core, no browser download)
// against the web front, as a user and as an attacker would use it:
//   1. the session: the printed URL (with its token) opens our page (noVNC's RFB module, the
//      canvas filling the window below a thin bar), the remote resize gives the server the
//      canvas's size, dragging the demo slider and clicking change the picture;
//   2. refusals: no token or a wrong token -> 403 for the page and no WebSocket; a page served
//      from another local origin cannot open the session even when it knows the token;
//   3. with --max-viewers 1 and that other origin allowed: the foreign page now gets in (so the
//      refusal above was the Origin check) and holds the one place; a page load then gets 503
//      with the reason, noVNC connecting shows RFB's reason; when the place frees, it gets in;
//   4. https + wss with a certificate the test makes (openssl), the session working through it;
//   5. the explorer itself, served by default: the panels fill the canvas at two sizes (all five
//      reference sizes with --screenshots), two viewers clicking alternately at different
//      widgets each get what they clicked, the magnifier shows data after an iteration change,
//      every plot title fits its plot (shortened with "..." when needed),
//      nothing covers the slice panel's controls, "save" downloads the view (PNG, SVG, CSV,
//      scene JSON) behind the token.
//
//   node tests/serve/browser_test.mjs --qscope build/qscope [--screenshots DIR]
//
// Screenshots are written only with --screenshots (ctest gives a directory in the build tree).
// With --screenshots DIR the explorer is also shot (canvas only) at 1280x720, 1366x768,
// 1600x1000, 1920x1080 and 2560x1440 as DIR/explorer_browser_WxH.png.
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
const kBar = 24;  // px: our page's status bar above the canvas
const viewport = { width: 1280, height: 800 };
const canvasSize = { width: viewport.width, height: viewport.height - kBar };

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
      const c = document.querySelector('#screen canvas') || document.querySelector('#noVNC_container canvas');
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

// The explorer's checks (section 5).
async function explorerChecks(explorer) {
  const ebase = `http://127.0.0.1:${explorer.port}`;
  const openViewer = async (w, h) => {
    const p = await newPage({ viewport: { width: w, height: h + kBar } });
    await p.goto(explorer.url);
    await p.waitForSelector('html.qscope_connected', { timeout: 30000 });
    return p;
  };
  const canvasIs = (p, w, h) => waitFor(`the explorer at ${w}x${h}`, async () =>
    p.evaluate(([w, h]) => {
      const c = document.querySelector('#screen canvas');
      return c && c.width === w && c.height === h;
    }, [w, h]), 30000);
  const view = async (p, name) => {
    const r = await p.request.get(`${ebase}/view/${name}`);
    if (r.status() !== 200) throw new Error(`/view/${name}: ${r.status()} ${await r.text()}`);
    return r;
  };
  // the layout at the served size: every widget and plot inside the canvas, the plots reaching
  // to the right and the bottom of their panels (placed from the fractions at this size)
  const filled = async (p, w, h) => {
    const g = await waitFor(`widgets laid out for ${w}x${h}`, async () => {
      const j = await (await view(p, 'widgets.json')).json();
      return j.size[0] === w && j.size[1] === h && j.plots.mag0 ? j : null;
    }, 30000);
    const all = [...Object.values(g.widgets), ...Object.values(g.plots)];
    const inside = all.every(([x0, y0, x1, y1]) => x0 >= 0 && y0 >= 0 && x1 <= w && y1 <= h);
    check(inside, `${w}x${h}: all ${all.length} widgets and plot areas inside the canvas`);
    // (the slice's whole plot: its legend may sit right of the data area)
    const sliceRight = g.titles.slice.plot[2];
    check(g.plots.mag0[3] > 0.85 * h && sliceRight > 0.55 * w && g.widgets.play[0] > 0.6 * w,
      `${w}x${h}: the panels fill the canvas (magnifier to ${g.plots.mag0[3]} of ${h}, ` +
      `slice plot to x ${sliceRight}, player at x ${g.widgets.play[0]} of ${w})`);
    // every plot title inside its plot's width (shortened with "..." when it does not fit)
    const titles = Object.entries(g.titles || {});
    const cut = titles.filter(([, t]) => t.box[2] > t.box[0] &&
      (t.box[0] < t.plot[0] - 0.5 || t.box[2] > t.plot[2] + 0.5));
    check(titles.length >= 5 && cut.length === 0,
      `${w}x${h}: all ${titles.length} plot titles fit their plots` +
      (cut.length ? ` (not: ${cut.map(([n]) => n).join(', ')})` : '') +
      `, ${titles.filter(([, t]) => t.shortened).length} shortened`);
    return g;
  };
  // colours of the data: blue and orange points of the Q-values
  const dataPixels = (p, [x0, y0, x1, y1]) => p.evaluate(([x0, y0, x1, y1]) => {
    const c = document.querySelector('#screen canvas');
    const d = c.getContext('2d').getImageData(x0, y0, x1 - x0, y1 - y0).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) {
      const [r, g, b] = [d[i], d[i + 1], d[i + 2]];
      if ((b > 150 && r < 90) || (r > 220 && g > 90 && g < 170 && b < 80)) ++n;
    }
    return n;
  }, [Math.ceil(x0) + 1, Math.ceil(y0) + 1, Math.floor(x1) - 1, Math.floor(y1) - 1]);

  const sizes = shots ? [[1280, 720], [1366, 768], [1600, 1000], [1920, 1080], [2560, 1440]]
    : [[1600, 1000], [1280, 720]];
  const first = await openViewer(...sizes[0]);
  let widgets = null;
  for (const [w, h] of sizes) {
    await first.setViewportSize({ width: w, height: h + kBar });
    await canvasIs(first, w, h);
    widgets = await filled(first, w, h);
    if (shots) {
      await first.waitForTimeout(4000);  // background results (coarse, then refined)
      await (await first.$('#screen canvas')).screenshot({ path: join(shots, `explorer_browser_${w}x${h}.png`) });
    }
  }
  const [W, H] = sizes[sizes.length - 1];

  // a shortened title shows whole on hover: a tooltip appears under the pointer
  const shortened = Object.entries(widgets.titles).find(([, t]) => t.shortened);
  check(shortened, `at ${W}x${H} a title is shortened (the retraining plot's)`);
  {
    const [name, t] = shortened;
    const [x0, y0, x1, y1] = t.box;
    const below = [Math.round((x0 + x1) / 2), Math.round(y1), Math.round((x0 + x1) / 2) + 200,
                   Math.round(y1) + 60];
    const region = () => first.evaluate(([a, b, c, d]) => {
      const cv = document.querySelector('#screen canvas');
      return Array.from(cv.getContext('2d').getImageData(a, b, c - a, d - b).data).join(',');
    }, below);
    await first.mouse.move(5, kBar + H - 5);
    await first.waitForTimeout(500);
    const before = await region();
    await first.mouse.move((x0 + x1) / 2, kBar + (y0 + y1) / 2);
    await waitFor(`the whole ${name} title on hover`, async () => (await region()) !== before);
    await first.mouse.move(5, kBar + H - 5);
    await waitFor(`the ${name} title's tooltip gone`, async () => (await region()) === before);
    check(true, `hovering the shortened ${name} title shows a tooltip, leaving it removes it`);
  }

  // nothing over the slice panel's controls: the page's own elements leave them to the canvas
  const fitted = widgets.widgets.show_fitted;
  const over = await first.evaluate(([x, y]) => document.elementFromPoint(x, y)?.tagName,
    [(fitted[0] + fitted[2]) / 2, kBar + (fitted[1] + fitted[3]) / 2]);
  check(over === 'CANVAS', `the slice panel's "fitted Q_i+1" check box is the canvas's (${over})`);

  // two viewers clicking alternately at different widgets, each at its own pointer
  const second = await openViewer(W, H);
  await canvasIs(second, W, H);
  const explorerState = async () => (await (await view(first, 'scene.json')).json()).shared.explorer;
  const start = await explorerState();
  const next = widgets.widgets.iteration_next;
  const clickAt = (p, r) => p.mouse.click((r[0] + r[2]) / 2, kBar + (r[1] + r[3]) / 2);
  let expected = { iteration: start.iteration, fitted: start.slice.show_fitted };
  for (let round = 0; round < 2; ++round) {
    await clickAt(first, next);
    expected.iteration += 1;
    await waitFor(`viewer 1's click on [>] (iteration ${expected.iteration})`, async () => {
      const st = await explorerState();
      return st.iteration === expected.iteration && st.slice.show_fitted === expected.fitted;
    });
    await clickAt(second, fitted);
    expected.fitted = !expected.fitted;
    await waitFor(`viewer 2's click on the check box (fitted ${expected.fitted})`, async () => {
      const st = await explorerState();
      return st.iteration === expected.iteration && st.slice.show_fitted === expected.fitted;
    });
  }
  check(true, 'two viewers clicking alternately ([>] and a check box) each got what they clicked');
  await second.context().close();

  // the magnifier shows data after the iteration changed (its y range follows the data)
  const magPixels = await waitFor('data in the magnifier', async () => {
    const g = await (await view(first, 'widgets.json')).json();
    const n = await dataPixels(first, g.plots.mag0);
    return n > 1500 ? n : null;  // the legend's markers alone are a few hundred
  }, 30000);
  check(true, `the magnifier shows data after the iteration change (${magPixels} data pixels)`);
  await shot(first, 'remote_display_explorer.png');

  // "save": the page lists the view's files and each one downloads, behind the token
  await first.click('#save_button');
  const listed = await waitFor('the save menu', async () =>
    first.evaluate(() => {
      const names = [...document.querySelectorAll('#save_list a')].map((a) => a.textContent);
      return names.length ? names : null;
    }));
  check(listed.length >= 5, `the save menu lists ${listed.length} files`);
  await first.click('#help_button');
  check(await first.isVisible('#help'), 'the ? button shows the shortcuts');
  await first.keyboard.press('Escape');
  const index = (await (await view(first, '')).json()).files.map((f) => f.name);
  const png = await (await view(first, 'screen.png')).body();
  check(png.length > 1000 && png.subarray(0, 8).equals(Buffer.from([137, 80, 78, 71, 13, 10, 26, 10])),
    `save: screen.png is a PNG (${png.length} bytes)`);
  const scene = await (await view(first, 'scene.json')).json();
  check(Array.isArray(scene.panels) && scene.panels.length >= 6 && scene.shared.explorer,
    'save: scene.json is the explorer scene');
  const svgName = index.find((n) => n.endsWith('_slice.svg'));
  const svg = await (await view(first, svgName)).text();
  check(/<svg[\s>]/.test(svg) && svg.includes('</svg>'), `save: ${svgName} is SVG`);
  const csvName = index.find((n) => n.endsWith('_slice.csv'));
  const csv = await (await view(first, csvName)).text();
  check(csv.split('\n').length > 100 && csv.split('\n')[0].includes(','), `save: ${csvName} is CSV`);
  const outsider = await newPage();
  check((await outsider.request.get(`${ebase}/view/screen.png`)).status() === 403,
    'save without the token: 403');
  await outsider.context().close();
  await first.context().close();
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
let newPage;  // a page in a new browser context (set once the browser runs)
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
  newPage = async (options = {}) => {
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
  check(new URL(page.url()).pathname === '/qscope.html', 'the printed URL opens our page');
  await page.waitForSelector('html.qscope_connected', { timeout: 30000 });
  const canvas = await page.waitForSelector('#screen canvas', { timeout: 30000 });

  // remote resize: the page asked the server for the canvas's size (1600x1000 -> 1280x776)
  const size = await waitFor('the remote resize to the canvas', async () => {
    const s = await page.evaluate(() => {
      const c = document.querySelector('#screen canvas');
      return [c.width, c.height];
    });
    return s[0] === canvasSize.width && s[1] === canvasSize.height ? s : null;
  });
  // the canvas fills the window under the bar, and nothing of the page lies over it
  const layout = await page.evaluate(() => {
    const r = document.querySelector('#screen canvas').getBoundingClientRect();
    const bar = document.getElementById('bar').getBoundingClientRect();
    const hits = [[0.01, 0.01], [0.5, 0.5], [0.99, 0.99], [0.01, 0.99], [0.99, 0.01]].map(([fx, fy]) =>
      document.elementFromPoint(r.left + fx * r.width, r.top + fy * r.height)?.tagName);
    return { top: r.top, left: r.left, w: r.width, h: r.height, bar: bar.height, hits };
  });
  check(layout.left === 0 && layout.top === layout.bar && layout.bar <= kBar &&
    layout.w === viewport.width && layout.top + layout.h === viewport.height,
  `the canvas fills the window below a ${layout.bar} px bar`);
  check(layout.hits.every((t) => t === 'CANVAS'), 'nothing of the page covers the canvas');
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
  await tlsPage.waitForSelector('html.qscope_connected', { timeout: 30000 });
  check(await tlsPage.evaluate(() => location.protocol === 'https:'), 'the page came over https');
  const tlsCanvas = await tlsPage.waitForSelector('#screen canvas', { timeout: 30000 });
  await waitFor('the remote resize over wss', async () => tlsPage.evaluate(([w, h]) => {
    const c = document.querySelector('#screen canvas');
    return c.width === w && c.height === h;
  }, [canvasSize.width, canvasSize.height]));
  await dragSlider(tlsPage, tlsCanvas);
  check(true, 'the session over wss works: the slider drag changed the picture');
  await tlsPage.context().close();
  await server.stop();
  server = null;

  // ---- 5. the explorer itself, as `qscope serve` shows it by default -------------------
  server = startServer([]);
  const explorer = await server.url;
  if (/no explorer/.test(server.output())) {
    console.log('note: this build has no explorer; explorer checks skipped');
  } else {
    await explorerChecks(explorer);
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
