// Latency as a user sees it: mouse-up on the iteration arrow to the first changed pixels of the
// performance plot on the canvas (the clicked panel's answer), and to the first changed pixels
// of the slice plot (the new iteration's content, which the server sends after the clicked
// window), in headless Debian chromium (playwright-core) through our page (qscope serve's
// /qscope.html, noVNC's RFB module) at 1600x1000, with the server's CPU time per click (from
// /proc) and the breakdown:
//   server: frames (ImGui + GL submit) and capture (rasterise + read back + tile diff + copy),
//     from /view/server_stats.json, per click; and split finer: frames that drew (partial
//     redraw: only where the draw lists changed) and the pixels they drew, ImGui (the app's
//     draw + Render + the damage compare), GL calls, raster + finish (glFinish: llvmpipe), copy +
//     diff of the drawn area, and how long a button change waited for the frame that took it;
//   to first bytes: mouse-up to the first bytes of the update that shows the change arriving in
//     the page (input relay, frames, LibVNCServer's wait and encode, transport);
//   browser decode: those bytes to the canvas flip that shows the change (noVNC's decoders).
//
//   node bench/bench_browser.mjs --qscope build/qscope [--clicks 30] [--encodings tight-lossless,tight,raw]
//        [--json out.json]
//
// Prints, per encoding, the median and p95 of mouse-up -> visible change, and the breakdown.
// The machine is shared: run it a few times and compare encodings within one run.
// Exit 77 when chromium or playwright-core is missing.
import { spawn } from 'node:child_process';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { createRequire } from 'node:module';

const args = process.argv.slice(2);
const arg = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const repo = resolve(new URL('..', import.meta.url).pathname);
const qscope = resolve(arg('--qscope', join(repo, 'build/qscope')));
const clicks = Number(arg('--clicks', '30'));
const encodingList = arg('--encodings', 'tight-lossless,tight,raw').split(',');
const jsonOut = arg('--json', null);
const chromiumPath = '/usr/bin/chromium';
const width = 1600, height = 1000, barHeight = 24;

if (!existsSync(chromiumPath)) { console.log(`SKIP: ${chromiumPath} not found`); process.exit(77); }
let chromium;
try {
  ({ chromium } = createRequire(join(repo, 'package.json'))('playwright-core'));
} catch (e) {
  console.log('SKIP: playwright-core not installed'); process.exit(77);
}

function startServer() {
  const child = spawn(qscope, ['serve', '--web-port', '0', '--size', `${width}x${height}`],
    { stdio: ['ignore', 'pipe', 'pipe'] });
  let output = '';
  const url = new Promise((ok, fail) => {
    const onData = (d) => {
      output += d.toString();
      const m = output.match(/open (http:\/\/127\.0\.0\.1:(\d+)\/\?token=(\w+))/);
      if (m) ok({ url: m[1], port: Number(m[2]), token: m[3] });
    };
    child.stdout.on('data', onData);
    child.stderr.on('data', onData);
    child.on('exit', (code) => fail(new Error(`qscope serve exited (${code}): ${output}`)));
  });
  const stop = () => new Promise((done) => {
    child.removeAllListeners('exit');
    child.on('exit', () => done());
    child.kill('SIGTERM');
  });
  // the server's CPU time (user + system, all threads) in ms, from /proc
  const cpuMs = () => {
    const f = readFileSync(`/proc/${child.pid}/stat`, 'utf8');
    const fields = f.slice(f.lastIndexOf(')') + 2).split(' ');
    return (Number(fields[11]) + Number(fields[12])) * 10;  // clock ticks of 10 ms
  };
  return { url, stop, cpuMs };
}

const quantile = (xs, q) => {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(q * (s.length - 1) + 0.5))];
};
const median = (xs) => quantile(xs, 0.5);

async function measure(browser, server, encoding, cpuMs) {
  const context = await browser.newContext({ viewport: { width, height: height + barHeight } });
  const page = await context.newPage();
  const base = `http://127.0.0.1:${server.port}`;
  await page.goto(`${server.url}`);
  await page.goto(`${base}/qscope.html?encoding=${encoding}`);
  await page.waitForSelector('html.qscope_connected', { timeout: 30000 });
  await page.waitForFunction(([w, h]) => {
    const c = document.querySelector('#screen canvas');
    return c && c.width === w && c.height === h;
  }, [width, height], { timeout: 30000 });
  await page.waitForTimeout(4000);  // the opening view's background results
  const widgets = await (await page.request.get(`${base}/view/widgets.json`)).json();
  const next = widgets.widgets.iteration_next, prev = widgets.widgets.iteration_prev;
  const plot = widgets.plots.performance, slice = widgets.plots.slice;
  // hooks in the page: the time of each RFB message and of each flip that changed the clicked
  // panel's plot (the first visible answer) and the slice plot (the new iteration's content)
  await page.evaluate(([areas]) => {
    const rfb = window.qscopeRfb;
    const canvas = document.querySelector('#screen canvas');
    const ctx = canvas.getContext('2d');
    const region = ([x0, y0, x1, y1]) => ctx.getImageData(x0, y0, x1 - x0, y1 - y0).data;
    const sameAs = (a, b) => { for (let i = 0; i < a.length; i += 4) if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2]) return false; return true; };
    const w = { messages: [], flips: [], sliceFlip: null, baseline: null, sliceBaseline: null,
                bytes: 0, pending: null };
    window.bench = w;
    const sock = rfb._sock;
    const onmessage = sock._websocket.onmessage;
    sock._websocket.onmessage = (e) => {
      const now = performance.now();
      w.messages.push(now);
      if (w.pending === null) w.pending = now;  // the first bytes of the next update
      w.bytes += e.data.byteLength || 0;
      return onmessage.call(sock._websocket, e);
    };
    const display = rfb._display;
    const flip = display.flip.bind(display);
    display.flip = (fromQueue) => {
      const r = flip(fromQueue);
      const started = w.pending;
      w.pending = null;
      if (w.baseline) {
        if (!sameAs(region(areas[0]), w.baseline)) {
          w.flips.push(performance.now());
          w.changeStart = started ?? w.flips[0];
          w.baseline = null;
        }
      }
      if (w.sliceBaseline) {
        if (!sameAs(region(areas[1]), w.sliceBaseline)) {
          w.sliceFlip = performance.now();
          w.sliceBaseline = null;
        }
      }
      return r;
    };
    w.arm = () => {
      w.baseline = region(areas[0]); w.sliceBaseline = region(areas[1]);
      w.messages = []; w.flips = []; w.sliceFlip = null; w.bytes = 0;
    };
    canvas.addEventListener('mouseup', () => { w.up = performance.now(); }, true);
  }, [[plot, slice].map((a) => a.slice(0, 4).map(Math.round))]);
  const stats0 = await (await page.request.get(`${base}/view/server_stats.json`)).json();
  const cpu0 = cpuMs();
  const total = [], toBytes = [], decode = [], bytes = [], sliceTotal = [];
  let lost = 0;
  for (let i = 0; i < clicks; ++i) {
    const target = i % 2 === 0 ? next : prev;
    const cx = (target[0] + target[2]) / 2, cy = barHeight + (target[1] + target[3]) / 2;
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    await page.waitForTimeout(150);  // the press's own highlight has arrived
    await page.evaluate(() => window.bench.arm());
    await page.mouse.up();
    const r = await page.waitForFunction(() => {
      const w = window.bench;
      if (!w.flips.length || w.sliceFlip === null || w.up === undefined) return null;
      // the update that showed the change: its first bytes' arrival splits server + transport
      // from the browser's decoding (earlier updates, e.g. of the press, do not count)
      const start = Math.max(w.changeStart, w.up);
      return { total: w.flips[0] - w.up, toBytes: start - w.up, decode: w.flips[0] - start,
               slice: w.sliceFlip - w.up, bytes: w.bytes };
    }, null, { timeout: 15000, polling: 5 }).then((h) => h.jsonValue()).catch(() => null);
    if (!r) {  // no change on the canvas within 15 s: counted, not timed
      ++lost;
      if (lost >= 3) break;
      continue;
    }
    total.push(r.total); sliceTotal.push(r.slice); toBytes.push(r.toBytes); decode.push(r.decode); bytes.push(r.bytes);
    await page.waitForTimeout(250);  // settling frames, background work of the new iteration
  }
  const cpu1 = cpuMs();
  const stats1 = await (await page.request.get(`${base}/view/server_stats.json`)).json();
  await context.close();
  const per = (k) => (stats1[k] - stats0[k]) / clicks;
  if (!total.length) return { encoding, clicks, lost };
  return {
    encoding, clicks, lost,
    median_ms: median(total), p95_ms: quantile(total, 0.95), max_ms: Math.max(...total),
    slice_median_ms: median(sliceTotal), slice_p95_ms: quantile(sliceTotal, 0.95),
    to_first_bytes_ms: median(toBytes), browser_decode_ms: median(decode),
    bytes_per_click: median(bytes),
    server_cpu_ms_per_click: (cpu1 - cpu0) / clicks,
    server_per_click: {
      frames: per('frames_rendered'), frame_ms: per('render_ms'), capture_ms: per('capture_ms'),
      rects: per('rects_marked'), pixels: per('pixels_marked'), rfb_bytes: per('bytes_to_viewers'),
      frames_drawn: per('frames_drawn'), pixels_drawn: per('pixels_drawn'),
      imgui_ms: per('imgui_ms'), gl_ms: per('gl_ms'), finish_ms: per('finish_ms'),
      copy_ms: per('copy_ms'),
      input_wait_ms: (stats1.input_wait_ms - stats0.input_wait_ms) /
        Math.max(1, stats1.button_events - stats0.button_events),
    },
  };
}

const server = startServer();
const browser = await chromium.launch({ executablePath: chromiumPath, headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run'] });
const results = [];
try {
  const s = await server.url;
  for (const encoding of encodingList) {
    const r = await measure(browser, s, encoding, server.cpuMs);
    results.push(r);
    if (r.median_ms === undefined) {
      console.log(`${encoding.padEnd(15)} no visible change within 15 s in ${r.lost} clicks`);
      continue;
    }
    const sp = r.server_per_click;
    console.log(`${encoding.padEnd(15)} median ${r.median_ms.toFixed(1)} ms  p95 ${r.p95_ms.toFixed(1)} ms` +
      `  max ${r.max_ms.toFixed(1)} ms | slice plot: median ${r.slice_median_ms.toFixed(1)} ms` +
      `  p95 ${r.slice_p95_ms.toFixed(1)} ms | to first bytes ${r.to_first_bytes_ms.toFixed(1)} ms,` +
      ` browser decode ${r.browser_decode_ms.toFixed(1)} ms, ${Math.round(r.bytes_per_click / 1024)} KiB` +
      ` | server per click: ${r.server_cpu_ms_per_click.toFixed(0)} ms CPU, ${sp.frames.toFixed(1)} frames, ${sp.frame_ms.toFixed(1)} ms frame,` +
      ` ${sp.capture_ms.toFixed(1)} ms capture, ${sp.rects.toFixed(1)} rects, ${Math.round(sp.pixels / 1000)} kpx` +
      `\n${''.padEnd(15)} per click: ${sp.frames_drawn.toFixed(1)} frames drawn (${Math.round(sp.pixels_drawn / 1000)} kpx),` +
      ` imgui ${sp.imgui_ms.toFixed(1)} ms, gl ${sp.gl_ms.toFixed(1)} ms, raster+finish ${sp.finish_ms.toFixed(1)} ms,` +
      ` copy+diff ${sp.copy_ms.toFixed(1)} ms; a button waited ${sp.input_wait_ms.toFixed(1)} ms for its frame` +
      (r.lost ? ` | ${r.lost} clicks showed nothing within 15 s` : ''));
  }
} finally {
  await browser.close();
  await server.stop();
}
if (jsonOut) writeFileSync(jsonOut, JSON.stringify(results, null, 2));
