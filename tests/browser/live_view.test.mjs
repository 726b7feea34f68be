// The live view in a real browser (docs/live-view.md, "Tests"): Debian's headless chromium, driven
// by playwright-core, loads the page of a running `mpcue serve --http` while this script plays the
// simulator (native input packets, a slalom) and the platform controller (it decodes the output
// packets' motion state). It checks that the pose and the traces move, that the park button parks
// the rig (seen in the output packets and on the page), and keeps a screenshot.
//
//   node live_view.test.mjs MPCUE_BINARY OUTPUT_DIR [COPY_SCREENSHOT_TO]
//
// Exits 0 (passed), 1 (failed) or 77 (skipped: no chromium, no playwright-core; ctest's
// SKIP_RETURN_CODE), printing one line saying which.
import { spawn } from 'node:child_process';
import dgram from 'node:dgram';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const SKIP = 77;
const [mpcue, outDir, copyTo] = process.argv.slice(2);
const chromiumPath = process.env.MPCUE_CHROMIUM || '/usr/bin/chromium';
const here = path.dirname(fileURLToPath(import.meta.url));

function skip(why) {
  console.log(`SKIPPED: ${why}`);
  process.exit(SKIP);
}
if (!mpcue || !outDir) {
  console.error('usage: node live_view.test.mjs MPCUE_BINARY OUTPUT_DIR [COPY_SCREENSHOT_TO]');
  process.exit(2);
}
if (!fs.existsSync(chromiumPath)) skip(`no ${chromiumPath} (apt-get install chromium)`);
let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch (e) {
  skip(`playwright-core cannot be loaded (${e.code || e.message}): npm ci in ${here}`);
}

const checks = [];
function check(ok, what) {
  checks.push({ ok, what });
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
async function until(condition, ms, step = 50) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    if (await condition()) return true;
    await sleep(step);
  }
  return false;
}

// ---- The platform controller: output packets (docs/protocol.md), state byte at offset 12 ----
const WIRE_STATES = ['parked', 'starting', 'cueing', 'parking', 'emergency-stop', 'stopped'];
const controller = dgram.createSocket('udp4');
const seen = { packets: 0, states: [] };
controller.on('message', (m) => {
  if (m.length !== 216 || m.toString('latin1', 0, 4) !== 'MPCO') return;
  seen.packets += 1;
  const state = WIRE_STATES[m.readUInt8(12)];
  if (seen.states[seen.states.length - 1] !== state) seen.states.push(state);
  seen.state = state;
});
await new Promise((r) => controller.bind(0, '127.0.0.1', r));

// A free UDP port for the server's telemetry (asked of the system, then released).
async function freeUdpPort() {
  const s = dgram.createSocket('udp4');
  await new Promise((r) => s.bind(0, '127.0.0.1', r));
  const port = s.address().port;
  await new Promise((r) => s.close(r));
  return port;
}
const telemetryPort = await freeUdpPort();

const server = spawn(mpcue, [
  'serve', '--listen', `127.0.0.1:${telemetryPort}`, '--send', `127.0.0.1:${controller.address().port}`,
  '--http', '127.0.0.1:0', '--platform', 'dim-hexapod', '--algorithm', 'washout', '--duration', '90', '-q',
], { stdio: ['ignore', 'ignore', 'pipe'] });
let stderr = '';
server.stderr.on('data', (d) => { stderr += d; });
const exited = new Promise((r) => server.on('exit', (code, signal) => r({ code, signal })));

// ---- The simulator: native input packets at 100 Hz, a slalom at 20 m/s ----
const simulator = dgram.createSocket('udp4');
let sequence = 0;
const started = Date.now();
function inputPacket(t) {
  const b = Buffer.alloc(144);
  b.write('MPCI', 0, 'latin1');
  b.writeUInt16LE(1, 4);  // version
  b.writeUInt16LE(0, 6);  // flags
  b.writeUInt32LE(++sequence, 8);
  b.writeDoubleLE(t, 16);
  const w = 2 * Math.PI * 0.4;
  const values = [
    1.5 * Math.sin(0.5 * w * t), 4.0 * Math.sin(w * t), 9.80665,  // specific force
    0, 0, 0.2 * Math.sin(w * t),                                  // p q r
    20, 0, 0,                                                     // velocity
  ];
  values.forEach((v, i) => b.writeDoubleLE(v, 24 + 8 * i));
  return b;
}
const sending = setInterval(() => {
  simulator.send(inputPacket((Date.now() - started) / 1000), telemetryPort, '127.0.0.1');
}, 10);

let browser;
let failed = false;
try {
  const ready = await until(() => /live view on (http:\/\/\S+), control token/.test(stderr), 15000);
  if (!ready) throw new Error(`mpcue serve printed no live-view address: ${stderr}`);
  const url = stderr.match(/live view on (http:\/\/\S+),/)[1];
  console.log(`live view at ${url}`);

  browser = await chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    // Root in CI: no sandbox. WebGL through SwiftShader, the software renderer chromium ships.
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
  const page = await browser.newPage({ viewport: { width: 1280, height: 820 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);

  // The hexapod starts (3 s) once telemetry flows.
  check(await until(async () => (await page.evaluate(() => window.mpcueLive.last?.state)) === 'cueing', 20000),
        'the page shows the rig cueing');
  check(seen.state === 'cueing', `the output packets say cueing (${seen.states.join(' -> ')})`);
  check(await page.evaluate(() => window.mpcueLive.scene), 'the 3D scene was built (three.js, WebGL)');

  const sample = () => page.evaluate(() => ({
    frames: window.mpcueLive.frames,
    pose: window.mpcueLive.last.pose,
    legs: window.mpcueLive.last.legs,
    trace: document.getElementById('trace-fy').toDataURL(),
    legsTrace: document.getElementById('trace-legs').toDataURL(),
    scene: document.querySelector('#scene canvas')?.toDataURL() ?? '',
  }));
  const a = await sample();
  await sleep(1200);
  const b = await sample();
  const moved = Math.max(...a.pose.map((v, i) => Math.abs(v - b.pose[i])));
  const legMoved = Math.max(...a.legs.map((v, i) => Math.abs(v - b.legs[i])));
  check(b.frames - a.frames >= 10, `frames keep arriving (${b.frames - a.frames} in 1.2 s)`);
  check(moved > 1e-4, `the pose moves (${moved.toExponential(2)} m or rad)`);
  check(legMoved > 1e-4, `the legs move (${legMoved.toExponential(2)} m)`);
  check(a.trace !== b.trace, 'the f_y trace scrolls');
  check(a.legsTrace !== b.legsTrace, 'the leg-length trace scrolls');
  check(a.scene !== b.scene && b.scene.length > 0, 'the 3D view is redrawn');
  const rate = await page.evaluate(() => window.mpcueLive.inputRate);
  check(rate > 30 && rate < 140, `the input rate shown is near the 100 Hz sent (${rate?.toFixed(1)})`);

  fs.mkdirSync(outDir, { recursive: true });
  const shot = path.join(outDir, 'live-view.png');
  await page.screenshot({ path: shot });
  console.log(`screenshot: ${shot}`);
  if (copyTo) fs.copyFileSync(shot, copyTo);

  // Park: the loopback page has the token; the output packets go parking -> parked.
  await page.click('#park');
  check(await until(() => seen.state === 'parked', 15000),
        `the park button parks the rig (output packets: ${seen.states.join(' -> ')})`);
  check(seen.states.includes('parking'), 'it parked through the parking ramp');
  check(await until(async () => (await page.evaluate(() => window.mpcueLive.last.state)) === 'parked', 3000),
        'the page shows the rig parked');
  check((await page.evaluate(() => window.mpcueLive.commands[0]?.status)) === 200,
        'the click was accepted (token embedded in the loopback page)');
  check(errors.length === 0, `no script error on the page${errors.length ? ': ' + errors.join('; ') : ''}`);
} catch (e) {
  console.log(`FAIL ${e.stack || e}`);
  failed = true;
} finally {
  clearInterval(sending);
  if (browser) await browser.close();
  server.kill('SIGTERM');
  const end = await Promise.race([exited, sleep(20000).then(() => null)]);
  if (!end) { server.kill('SIGKILL'); console.log('FAIL mpcue serve did not exit on SIGTERM'); failed = true; }
  simulator.close();
  controller.close();
}
const bad = checks.filter((c) => !c.ok).length;
console.log(`${checks.length - bad} passed, ${bad + (failed ? 1 : 0)} failed`);
process.exit(bad || failed ? 1 : 0);
