// Records real connections to the web front as seeds of fuzz_web_front: headless Chromium opens
// noVNC through a recording proxy in front of `qscope serve --demo`, connects, moves and clicks;
// every connection's client-to-server bytes become one seed (a set-up byte, then the bytes).
//
//   node tests/fuzz/capture_web_seeds.mjs --qscope build/qscope --out tests/fuzz/seeds/web_front
//
// Needs node_modules/playwright-core and /usr/bin/chromium (scripts/setup.sh).
import { spawn } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import net from 'node:net';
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
const out = resolve(arg('--out', join(repo, 'tests/fuzz/seeds/web_front')));
const { chromium } = createRequire(join(repo, 'package.json'))('playwright-core');

// the proxy first: its port goes into the server's --allow-host / --allow-origin
const recorded = [];
let target = 0;
const proxy = net.createServer((client) => {
  const record = { bytes: [], size: 0 };
  recorded.push(record);
  const upstream = net.connect(target, '127.0.0.1');
  client.on('data', (d) => {
    if (record.size < 65536) {
      record.bytes.push(d);
      record.size += d.length;
    }
    upstream.write(d);
  });
  upstream.on('data', (d) => client.write(d));
  client.on('close', () => upstream.destroy());
  upstream.on('close', () => client.destroy());
  client.on('error', () => upstream.destroy());
  upstream.on('error', () => client.destroy());
});
await new Promise((r) => proxy.listen(0, '127.0.0.1', r));
const proxyPort = proxy.address().port;

const server = spawn(qscope, ['serve', '--demo', '--size', '640x400', '--web-port', '0',
  '--allow-host', `127.0.0.1:${proxyPort}`, '--allow-origin', `http://127.0.0.1:${proxyPort}`],
{ stdio: ['ignore', 'pipe', 'inherit'] });
const url = await new Promise((ok, fail) => {
  let text = '';
  server.stdout.on('data', (d) => {
    text += d;
    const m = text.match(/open (http:\/\/127\.0\.0\.1:(\d+)\/\?token=\w+)/);
    if (m) ok(m);
  });
  server.on('exit', () => fail(new Error(`qscope serve exited: ${text}`)));
});
target = Number(url[2]);
const viaProxy = url[1].replace(`:${target}/`, `:${proxyPort}/`);

const profile = mkdtempSync(join(tmpdir(), 'qscope-seeds-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 800, height: 500 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run'],
});
const page = context.pages()[0] || (await context.newPage());
await page.goto(viaProxy);
await page.waitForSelector('html.noVNC_connected', { timeout: 30000 });
await page.mouse.move(200, 150);
await page.mouse.click(200, 150);
await page.keyboard.type('q1');
await page.waitForTimeout(1000);
await context.close();
rmSync(profile, { recursive: true, force: true });
server.kill('SIGTERM');
proxy.close();

// the harness's own token and port (fuzz_web_front.cpp), so that seeds get past the checks
const token = url[1].match(/token=(\w+)/)[1];
const harness = (bytes) => Buffer.from(bytes.toString('latin1')
  .replaceAll(token, '0123456789abcdef0123456789abcdef')
  .replaceAll(`127.0.0.1:${proxyPort}`, '127.0.0.1:6080'), 'latin1');
mkdirSync(out, { recursive: true });
let n = 0;
for (const r of recorded) {
  if (r.size === 0) continue;
  // set-up byte: plain HTTP, places free, bytes arriving 16 at a time
  writeFileSync(join(out, `chromium_${String(n++).padStart(2, '0')}.bin`),
    Buffer.concat([Buffer.from([4 << 2]), harness(Buffer.concat(r.bytes))]));
}
// and the input that made LibVNCServer 0.9.14 free twice: an upgrade, then one binary frame of
// 200 zero bytes (masked with a zero key)
const upgrade = 'GET /websockify?token=0123456789abcdef0123456789abcdef HTTP/1.1\r\n' +
  'Host: 127.0.0.1:6080\r\nOrigin: http://127.0.0.1:6080\r\nUpgrade: websocket\r\n' +
  'Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n' +
  'Sec-WebSocket-Version: 13\r\n\r\n';
writeFileSync(join(out, 'double_free.bin'), Buffer.concat([Buffer.from([0]),
  Buffer.from(upgrade, 'latin1'), Buffer.from([0x82, 0xfe, 0, 200, 0, 0, 0, 0]),
  Buffer.alloc(200)]));
console.log(`${n + 1} seeds written to ${out}`);
process.exit(0);
