// Browser test of `qscope serve`: headless Debian chromium (playwright-core, no browser download)
// opens the URL the server prints, waits for noVNC's canvas, checks that the remote resize gave
// the server the browser's size, drags the demo slider and checks that the picture changed.
// Screenshots: screenshots/remote_display_*.png.
//
//   node tests/serve/browser_test.mjs --qscope build/qscope [--screenshots screenshots]
//
// Exit codes: 0 pass, 1 fail, 77 skipped (node_modules/playwright-core or /usr/bin/chromium
// missing: run scripts/setup.sh).
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, rmSync } from 'node:fs';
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
      const m = output.match(/open (http:\/\/\S+)/);
      if (m) resolveUrl(m[1]);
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

// Screenshots only when asked for (--screenshots DIR); the committed ones are refreshed with
//   node tests/serve/browser_test.mjs --qscope build/qscope --screenshots screenshots
async function shot(page, name) {
  if (shots) await page.screenshot({ path: join(shots, name) });
}

let server;
let context;
const profile = mkdtempSync(join(tmpdir(), 'qscope-chromium-'));
let failed = false;
try {
  if (shots) mkdirSync(shots, { recursive: true });
  server = startServer(['--demo', '--size', '1600x1000']);
  const url = await server.url;
  console.log(`url: ${url}`);
  context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    headless: true,
    viewport,
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
    ],
  });
  const page = context.pages()[0] || (await context.newPage());
  page.on('pageerror', (e) => console.log(`page error: ${e.message}`));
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

  // drag the slider from 0.25 to 0.85 (canvas coordinates are page coordinates + the box)
  const box = await canvas.boundingBox();
  const sx = (v) => box.x + box.width * (0.1 + 0.8 * v);
  const sy = box.y + box.height * 0.5;
  await page.mouse.move(sx(0.25), sy);
  await page.mouse.down();
  await page.mouse.move(sx(0.85), sy, { steps: 12 });
  await page.mouse.up();
  await waitFor('the bar to follow the slider', async () => near(await canvasPixel(page, 0.1 + 0.8 * 0.6, 0.7), kBlue));
  const beyond = await canvasPixel(page, 0.1 + 0.8 * 0.95, 0.7);
  if (!near(beyond, kGrey)) throw new Error(`bar overshot: pixel at 0.95 is ${beyond}`);
  await shot(page, 'remote_display_after_drag.png');
  console.log('slider drag changed the picture: bar at 0.6 went grey -> blue');

  // the button: a click changes the click counter text (top-left label)
  await page.mouse.click(box.x + box.width * 0.25, box.y + box.height * 0.3);
  await page.waitForTimeout(500);
  await shot(page, 'remote_display_after_click.png');

  const code = await server.stop();
  server = null;
  if (code !== 0) throw new Error(`qscope serve exited with ${code} after SIGTERM`);
  await page.close();

  // the explorer itself, as `qscope serve` shows it by default
  server = startServer([]);
  const explorerUrl = await server.url;
  if (/no explorer/.test(server.output())) {
    console.log('note: this build has no explorer; explorer screenshot skipped');
  } else {
    const page2 = await context.newPage();
    await page2.goto(explorerUrl);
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
  console.log('PASS: noVNC session, remote resize, slider drag; screenshots in ' + shots);
} catch (e) {
  failed = true;
  console.error(`FAIL: ${e.stack || e}`);
  if (server) console.error(`server output:\n${server.output()}`);
} finally {
  if (context) await context.close().catch(() => {});
  if (server) await server.stop();
  rmSync(profile, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);
