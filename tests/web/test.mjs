// The browser test: the WebAssembly viewer in Debian's headless Chromium,
// driven by Playwright. `tests/web/run.sh` builds and serves the page and
// passes its address; this file asserts, per backend:
//   - the page loads with no console errors, and the panel names the backend;
//   - the canvas shows the seed torus, matching the native `phong-lab render`
//     of the same scene and size;
//   - a real click on "Gouraud" and a real drag on k_s change the pixels the
//     expected way (again checked against native renders);
//   - time to first frame, printed, against the 3 s goal;
//   - the bench mode (?bench=seed&shading=...) answers for each scheme with
//     positive numbers in document.title, and a bad query with an error.
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { threeJsAgrees } from './threejs.mjs';

const url = process.argv[2];
const nativeBin = process.argv[3];
if (!url || !nativeBin) {
  console.error('usage: node test.mjs URL PATH-TO-NATIVE-phong-lab');
  process.exit(2);
}

const BASE_FLAGS = [
  '--headless', '--no-sandbox', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];
// The two flag sets ../shared/TOOLCHAIN.md measured: none extra gives WebGL2
// (ANGLE on SwiftShader); the second gives WebGPU on SwiftShader.
const RUNS = [
  { name: 'WebGL2', backend: /\(Gl\)/, flags: [] },
  {
    name: 'WebGPU', backend: /\(BrowserWebGpu\)/, optional: true,
    flags: ['--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-vulkan=swiftshader', '--use-angle=swiftshader'],
  },
];

// Tolerances, from where the two images come from. Both are the same WGSL on
// different rasterizers and compilers (lavapipe natively, SwiftShader in the
// browser, through ANGLE's GLSL for WebGL2), so interior pixels differ by f32
// rounding: at most a few 8-bit levels. Silhouette pixels whose centre lies on
// an edge can differ entirely where the two rasterizers break the tie
// differently. Measured here (2026-12-12, Chromium 156, both backends, seed
// at 708x640): mean 0.006 levels, 0.005% of pixels (23) over 3 levels. The
// bounds leave 10x room for other SwiftShader and Mesa versions.
const PIXEL_LEVELS = 3;        // an "agreeing" pixel: every channel within 3 levels
const MAX_DISAGREEING = 0.0005; // at most 0.05% of the viewport's pixels disagree
const MAX_MEAN = 0.06;          // mean absolute channel difference, in levels

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

const work = mkdtempSync(join(tmpdir(), 'phong-lab-web-'));

function nativeRender(w, h, extra) {
  const out = join(work, `native-${w}x${h}-${extra.join('_').replace(/[^a-z0-9.]/gi, '')}.png`);
  execFileSync(nativeBin, ['render', '--scene', 'seed', '--size', `${w}x${h}`, '--out', out, ...extra], { stdio: 'pipe' });
  return PNG.sync.read(readFileSync(out));
}

function compare(a, b) {
  let sum = 0, bad = 0, max = 0;
  const n = a.width * a.height;
  for (let i = 0; i < n; i++) {
    let worst = 0;
    for (let c = 0; c < 3; c++) {
      const d = Math.abs(a.data[i * 4 + c] - b.data[i * 4 + c]);
      sum += d;
      worst = Math.max(worst, d);
    }
    if (worst > PIXEL_LEVELS) bad += 1;
    max = Math.max(max, worst);
  }
  return { mean: sum / (3 * n), disagreeing: bad / n, max };
}

function describe(c) {
  return `mean ${c.mean.toFixed(3)} levels, ${(100 * c.disagreeing).toFixed(3)}% of pixels over ${PIXEL_LEVELS} levels, max ${c.max}`;
}

// The brightest pixel's luminance: the specular highlight.
function peak(img) {
  let best = 0;
  for (let i = 0; i < img.width * img.height; i++) {
    best = Math.max(best, img.data[i * 4] + img.data[i * 4 + 1] + img.data[i * 4 + 2]);
  }
  return best / 3;
}

async function hook(page) {
  return page.evaluate(() => window.phongLab && JSON.parse(JSON.stringify(window.phongLab)));
}

// Waits until `pred` holds and the picture is stable: either the app drew
// `frames` more frames (it repaints continuously while it has GPU timestamps
// to plot), or it went idle for half a second (egui repaints only on input,
// so an idle app shows its last frame).
async function settle(page, pred = () => true, frames = 3) {
  const start = (await hook(page))?.frames ?? 0;
  let last = -1, still = 0;
  for (let i = 0; i < 400; i++) {
    const h = await hook(page);
    if (h && pred(h)) {
      still = h.frames === last ? still + 1 : 0;
      last = h.frames;
      if (h.frames >= start + frames || still >= 10) return h;
    }
    await page.waitForTimeout(50);
  }
  throw new Error(`the app did not settle: ${JSON.stringify(await hook(page))}`);
}

// The hook once widget `name` has kept its rectangle for half a second.
async function stableRect(page, name) {
  let last = '', since = Date.now();
  for (let i = 0; i < 200; i++) {
    const h = await hook(page);
    const r = JSON.stringify(h?.widgets?.[name] ?? null);
    if (r !== last) { last = r; since = Date.now(); }
    else if (r !== 'null' && Date.now() - since > 500) return h;
    await page.waitForTimeout(50);
  }
  throw new Error(`widget ${name} never stayed in place: ${last}`);
}

// A model short enough to type: Lambert's diffuse term.
const LAMBERT = [
  'fn shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, m: Material) -> vec3<f32> {',
  '    let l = normalize(light.vector - p);',
  '    return light.color * m.kd * max(dot(normalize(n), l), 0.0);',
  '}',
  '',
].join('\n');

async function shot(page, h) {
  const [x, y, w, hgt] = h.viewport;
  return PNG.sync.read(await page.screenshot({ clip: { x, y, width: w, height: hgt } }));
}

async function center(page, h, name) {
  const r = h.widgets[name];
  if (!r) throw new Error(`the panel did not report the "${name}" widget (it reported ${JSON.stringify(h.widgets)})`);
  return [r[0] + r[2] / 2, r[1] + r[3] / 2];
}

// Drops `bytes` on the canvas as a file called `name`, as a user dragging it in would.
async function dropFile(page, name, bytes) {
  await page.evaluate(([n, b64]) => {
    const data = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    const dt = new DataTransfer();
    dt.items.add(new File([data], n, { type: 'application/octet-stream' }));
    const canvas = document.getElementById('phong_lab_canvas');
    for (const type of ['dragenter', 'dragover', 'drop']) {
      canvas.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }
  }, [name, bytes.toString('base64')]);
}

// tests/it/hostile.rs's first file: one triangle's buffer, and an accessor with
// no bufferView, count 10^12, and one sparse value.
function sparseBomb() {
  const data = Buffer.alloc(36);
  [0, 0, 0, 1, 0, 0, 0, 1, 0].forEach((v, i) => data.writeFloatLE(v, 4 * i));
  return {
    asset: { version: '2.0' }, scene: 0, scenes: [{ nodes: [0] }], nodes: [{ mesh: 0 }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }],
    buffers: [{ byteLength: 36, uri: `data:application/octet-stream;base64,${data.toString('base64')}` }],
    bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: 36 }],
    accessors: [{
      componentType: 5126, count: 1e12, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0],
      sparse: { count: 1, indices: { bufferView: 0, componentType: 5125 }, values: { bufferView: 0 } },
    }],
  };
}

// The page's title once the bench mode has answered ("DONE {json}" or "ERROR ...").
async function benchTitle(browser, query) {
  const page = await browser.newPage({ viewport: { width: 1000, height: 640 }, deviceScaleFactor: 1 });
  try {
    await page.goto(`${url}/?${query}`);
    await page.waitForFunction(() => /^(DONE|ERROR) /.test(document.title), null, { timeout: 120000 });
    return await page.title();
  } finally {
    await page.close();
  }
}

// The bench mode: 30 frames of the seed at 320x240 per scheme. Numbers are
// printed, not judged: this machine is shared and SwiftShader is a CPU.
async function benchPages(browser, run) {
  for (const shading of ['flat', 'gouraud', 'phong']) {
    const title = await benchTitle(browser, `bench=seed&shading=${shading}&w=320&h=240&frames=30`);
    const ok = title.startsWith('DONE ');
    const r = ok ? JSON.parse(title.slice(5)) : {};
    check(ok && r.ms_per_frame > 0 && Number.isFinite(r.ms_per_frame) && r.frames === 30 && r.shading === shading
      && run.backend.test(r.backend), `bench page, ${shading}: ${title.slice(0, 200)}`);
  }
  // The same page from a link fragment: the link's scene is what is timed.
  const linked = await benchTitle(browser, 'bench=1&w=64&h=64&frames=5#v1&m=sphere:8&sh=flat&sp=blinn');
  const l = linked.startsWith('DONE ') ? JSON.parse(linked.slice(5)) : {};
  check(l.shading === 'flat' && l.scene === 'sphere' && l.frames === 5,
    `bench page from a link: ${linked.slice(0, 200)}`);
  const bad = await benchTitle(browser, 'bench=seed&w=0');
  check(/^ERROR \?w=0: /.test(bad), `a bad bench query names its key: "${bad}"`);
  // Throughput, the floor and the empty pass: each answers under its own name.
  for (const [query, readback, pass] of [
    ['readback=end', 'end', 'scene'], ['pass=floor', 'frame', 'floor'], ['pass=empty&readback=end', 'end', 'empty'],
  ]) {
    const t = await benchTitle(browser, `bench=seed&shading=phong&w=320&h=240&frames=30&${query}`);
    const r = t.startsWith('DONE ') ? JSON.parse(t.slice(5)) : {};
    check(r.readback === readback && r.pass === pass && r.ms_per_frame > 0 && Number.isFinite(r.ms_per_frame),
      `bench page, ${query}: ${t.slice(0, 200)}`);
  }
  // A grid link: every pane timed in rounds against pane 1, whose ratio to itself is 1.
  const grid = await benchTitle(browser,
    'bench=1&w=160&h=120&frames=20#v1&gr=phong:phong:scene;gouraud:phong:scene;flat:phong:threejs');
  const g = grid.startsWith('DONE ') ? JSON.parse(grid.slice(5)) : {};
  // Each ratio is a median of per-round ratios: near the ratio of the
  // medians, within the rounds' spread (a factor of 2 on this shared machine).
  const near = (p) => {
    const r = p.median_ms / g.panes[0].median_ms;
    return p.ratio > r / 2 && p.ratio < r * 2;
  };
  check(g.panes?.length === 3 && g.frames === 20 && g.panes.every((p) => p.median_ms > 0 && near(p))
    && /three\.js/.test(g.panes[2].label), `bench page, a grid: ${grid.slice(0, 300)}`);
}

// "Measure this grid" in the browser: the page has one thread, so the panes
// are timed on its event loop as the bench page times them.
async function gridTimes(browser) {
  // Tall enough for the Accuracy section's grid rows below the panel's others.
  const page = await browser.newPage({ viewport: { width: 1000, height: 1200 }, deviceScaleFactor: 1 });
  try {
    await page.goto(`${url}/#v1&gr=phong:phong:scene;gouraud:phong:scene;flat:phong:scene`);
    let h = await settle(page, (s) => s.viewport && s.widgets?.Accuracy);
    // A click that does not take is clicked again, once the last had time to open the section.
    for (let i = 0; i < 4 && !h.widgets['Measure this grid']; i++) {
      h = await stableRect(page, 'Accuracy');
      const [x, y] = await center(page, h, 'Accuracy');
      await page.mouse.click(x, y);
      for (let k = 0; k < 30 && !h.widgets['Measure this grid']; k++) {
        await page.waitForTimeout(100);
        h = await hook(page);
      }
    }
    h = await stableRect(page, 'Measure this grid');
    // Clicked until the measurement runs (a click again would restart it),
    // then waited for: about a minute on software WebGPU.
    for (let i = 0; i < 4 && !h.paneTimesRunning && !h.paneTimes && !h.paneTimesError; i++) {
      const [x, y] = await center(page, h, 'Measure this grid');
      await page.mouse.click(x, y);
      for (let k = 0; k < 30 && !h.paneTimesRunning && !h.paneTimes && !h.paneTimesError; k++) {
        await page.waitForTimeout(100);
        h = await hook(page);
      }
    }
    for (let k = 0; k < 1500 && !h.paneTimes && !h.paneTimesError; k++) {
      await page.waitForTimeout(200);
      h = await hook(page);
    }
    check(h.paneTimes?.length === 3 && h.paneTimes.every((t) => t > 0 && Number.isFinite(t)),
      `"Measure this grid" times each pane in the browser: ${JSON.stringify(h.paneTimes ?? h.paneTimesError ?? null)}`);
  } finally {
    await page.close();
  }
}

// Links: a page opened with a fragment shows that scene, an edit rewrites
// the address's fragment (no history entry), a bad fragment says why.
// The pixel probe at the seed torus's left arm (its tube's centre line sits
// 0.52 of the half-height left of the centre): Alt+click until the panel's
// report comes back through the hook (a click can land before the page has
// the focus), at most four times; the report as `phong-lab probe --json`
// writes it, or null.
async function probeLeftArm(page, h) {
  const [vx, vy, vw, vh] = h.viewport;
  const [px, py] = [vx + vw / 2 - 0.26 * vh, vy + vh / 2];
  for (let attempt = 1; attempt <= 4; attempt++) {
    await page.mouse.move(px, py);
    await page.keyboard.down('Alt');
    await page.mouse.click(px, py);
    await page.keyboard.up('Alt');
    const now = await settle(page, (s) => !!s.probe).catch(() => null);
    if (now?.probe) {
      if (attempt > 1) console.log(`note: the probe took ${attempt} clicks`);
      return JSON.parse(now.probe);
    }
  }
  return null;
}

// Flat's normal in the browser comes from dFdx/dFdy (WebGL2) or dpdx/dpdy
// (WebGPU) of the view-space position: its angle to the f64 face normal at
// a probed pixel of the seed's left arm, against the rounding bound the
// shader states (face_normal_rounding: about 3e-4 at this size).
async function flatNormal(browser, run) {
  const page = await browser.newPage({ viewport: { width: 1000, height: 640 }, deviceScaleFactor: 1 });
  try {
    await page.goto(`${url}/#v1&sh=flat`);
    let h = await settle(page, (s) => s.viewport && s.shading === 'flat');
    const probe = await probeLeftArm(page, h);
    const [g, r] = [probe?.gpu?.normal, probe?.reference?.steps?.normal];
    check(!!g && !!r, `a Flat pixel probes on ${run.name}`);
    if (g && r) {
      const dot = g[0] * r[0] + g[1] * r[1] + g[2] * r[2];
      const angle = Math.acos(Math.min(1, dot / Math.hypot(...g) / Math.hypot(...r)));
      console.log(`note: ${run.name} Flat normal from derivatives at pixel ${probe.pixel}: ${angle.toExponential(2)} rad from the f64 face normal`);
      check(angle < 3e-4, `${run.name}: Flat's derivative normal is within its rounding bound of the f64 face normal: ${angle.toExponential(2)} rad`);
    }
  } finally {
    await page.close();
  }
}

// Keys and touch, as a user's browser sends them: Playwright's keyboard,
// and for pinch and pan `TouchEvent`s dispatched from the page (Playwright's
// touchscreen only taps). The viewport's middle is right of the panel.
async function handsAndKeys(browser) {
  const page = await browser.newPage({ viewport: { width: 1000, height: 640 }, deviceScaleFactor: 1, hasTouch: true });
  try {
    await page.goto(`${url}/`);
    let h = await settle(page, (s) => s.viewport);
    const [vx, vy, vw, vh] = h.viewport;
    const [mx, my] = [vx + vw / 2, vy + vh / 2];
    const press = async (key, pred) => {
      const before = (await hook(page)).frames;
      await page.keyboard.press(key);
      return settle(page, (s) => s.frames > before && pred(s));
    };
    h = await press('1', (s) => s.shading === 'flat');
    check(h.shading === 'flat', `key 1 picks Flat: ${h.shading}`);
    h = await press('3', (s) => s.shading === 'phong');
    check(h.shading === 'phong', `key 3 picks Phong: ${h.shading}`);
    h = await press('b', (s) => s.specular !== 'phong');
    check(h.specular === 'blinn', `key B switches the specular model: ${h.specular}`);
    h = await press('s', (s) => s.split);
    check(h.split, 'key S shows the split view');
    h = await press('?', (s) => s.shortcutsShown);
    check(h.shortcutsShown, 'key ? lists the shortcuts');
    // Ctrl+L is the browser's: the viewer leaves it alone; a bare L copies the link.
    await page.keyboard.press('Control+l');
    h = await settle(page);
    check(!h.linkNote, `Ctrl+L is left to the browser: ${h.linkNote}`);
    h = await press('l', (s) => !!s.linkNote);
    check(/copied/.test(h.linkNote ?? ''), `key L copies the link: "${h.linkNote}"`);

    const touch = async (type, pts) => {
      const before = (await hook(page)).frames;
      await page.evaluate(([type, pts]) => {
        const c = document.getElementById('phong_lab_canvas');
        const ts = pts.map(([x, y], i) => new Touch({ identifier: i, target: c, clientX: x, clientY: y, pageX: x, pageY: y }));
        const down = type === 'touchend' ? [] : ts;
        c.dispatchEvent(new TouchEvent(type, { bubbles: true, cancelable: true, touches: down, targetTouches: down, changedTouches: ts }));
      }, [type, pts]);
      return settle(page, (s) => s.frames > before, 1);
    };
    const dist = (c) => Math.hypot(c[0] - c[3], c[1] - c[4], c[2] - c[5]);
    const start = h.camera;
    await touch('touchstart', [[mx - 50, my], [mx + 50, my]]);
    for (let k = 1; k <= 5; k++) await touch('touchmove', [[mx - 50 - 20 * k, my], [mx + 50 + 20 * k, my]]);
    h = await touch('touchmove', [[mx - 150, my], [mx + 150, my]]);
    const pinched = h.camera;
    check(dist(pinched) < 0.8 * dist(start), `two fingers spreading zoom in: distance ${dist(start).toFixed(2)} → ${dist(pinched).toFixed(2)}`);
    for (let k = 1; k <= 4; k++) await touch('touchmove', [[mx - 150, my + 20 * k], [mx + 150, my + 20 * k]]);
    h = await touch('touchend', [[mx - 150, my + 80], [mx + 150, my + 80]]);
    const moved = Math.hypot(...[3, 4, 5].map((i) => h.camera[i] - pinched[i]));
    check(moved > 0.1, `two fingers dragged together pan: the target moved ${moved.toFixed(3)}`);
    // The double tap is tested natively (tests/it/input.rs): here two taps
    // in one frame are not a double click to egui (eframe's touchend ends
    // the pointer too), and two frames of this software-rendered page are
    // further apart than egui's 0.3 s double-click window.
  } finally {
    await page.close();
  }
}

async function linkPages(browser) {
  const page = await browser.newPage({ viewport: { width: 1000, height: 640 }, deviceScaleFactor: 1 });
  try {
    await page.goto(`${url}/#v1&sh=gouraud&n=128`);
    let h = await settle(page, (s) => s.viewport && s.link !== undefined);
    check(h.shading === 'gouraud' && h.link === 'v1&sh=gouraud&n=128',
      `a link opens its scene: ${h.shading}, "${h.link}"`);
    const [, , w, hgt] = h.viewport;
    const cLink = compare(await shot(page, h), nativeRender(w, hgt, ['--link', 'v1&sh=gouraud&n=128']));
    check(cLink.disagreeing <= MAX_DISAGREEING && cLink.mean <= MAX_MEAN,
      `the link's page matches render --link of the same fragment: ${describe(cLink)}`);
    const historyBefore = await page.evaluate(() => history.length);
    const [cx, cy] = await center(page, h, 'Flat');
    await page.mouse.click(cx, cy);
    h = await settle(page, (s) => s.shading === 'flat');
    await page.waitForTimeout(600);
    await page.mouse.move(20, 20);
    h = await settle(page);
    const hash = await page.evaluate(() => location.hash);
    const historyAfter = await page.evaluate(() => history.length);
    check(hash === '#v1&sh=flat&n=128' && historyAfter === historyBefore,
      `an edit rewrites the address without a history entry: "${hash}", history ${historyBefore} -> ${historyAfter}`);
    await page.goto(`${url}/#v9&n=3`);
    await page.reload();
    h = await settle(page, (s) => s.viewport && s.linkNote);
    check(/version 9/.test(h.linkNote) && /showing the seed/.test(h.linkNote) && h.shading === 'phong',
      `a bad link says why and shows the seed: "${h.linkNote}"`);
  } finally {
    await page.close();
  }
}

for (const run of RUNS) {
  console.log(`\n== ${run.name} ==`);
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    // Playwright gives every launch a fresh temporary profile, which is what
    // TOOLCHAIN.md's --user-data-dir flag is for (Playwright refuses the flag).
    args: [...BASE_FLAGS, ...run.flags],
  });
  const page = await browser.newPage({ viewport: { width: 1000, height: 640 }, deviceScaleFactor: 1 });
  const errors = [];
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    // Where it came from: a resource that failed to load names itself here.
    const where = m.location() && m.location().url;
    // The browser's own favicon request: the WebGPU probe loads the served
    // script as a page, for which Chromium asks /favicon.ico on its own, and
    // the 404 can land after the errors are cleared (seen once in CI). The
    // app's page declares no icon and requests none.
    if (where && where.endsWith('/favicon.ico')) return;
    errors.push(where ? `${m.text()} (${where})` : m.text());
  });
  page.on('pageerror', (e) => errors.push(String(e)));
  // One file-chooser listener for the whole page, registered before it
  // loads. Playwright intercepts choosers only while a listener exists, and
  // turns interception on with a message that does not wait for Chromium: a
  // fresh `waitForEvent('filechooser')` per click (as this test had) can
  // lose that race to the click, and the chooser then opens unseen (the
  // "needs a second click" this test used to report).
  const choosers = [];
  page.on('filechooser', (c) => choosers.push(c));
  let skipped = false;
  viewer: try {
    if (run.optional) {
      // Probed on a page that exists (the served script, shown as text): a
      // missing page's 404 could log its console error after the clear
      // below and fail 'no console errors' at random (seen once in CI's
      // run of this test).
      await page.goto(`${url}/phong-lab.js`, { waitUntil: 'load' }).catch(() => {});
      const adapter = await page.evaluate(async () =>
        !!(navigator.gpu && await navigator.gpu.requestAdapter().catch(() => null)));
      if (!adapter) {
        console.log(`skip ${run.name}: this Chromium gives no WebGPU adapter with these flags`);
        skipped = true;
        break viewer;
      }
      errors.length = 0;
    }
    await page.goto(url);
    // Counts the clicks that reach a file input (the page's own, over the
    // "Open file…" button), to tell a click that missed the input from a
    // chooser that did not open.
    await page.evaluate(() => {
      window.fileInputClicks = 0;
      document.addEventListener('click', (e) => {
        if (e.target instanceof HTMLInputElement && e.target.type === 'file') window.fileInputClicks++;
      }, true);
    });
    let first;
    for (let i = 0; i < 600 && !first; i++) {
      const h = await hook(page);
      if (h && h.firstFrameMs && h.viewport) first = h;
      else await page.waitForTimeout(50);
    }
    check(!!first, 'the viewer started and drew a frame within 30 s');
    if (!first) break viewer;
    console.log(`time to first frame (navigation start to the first frame with the torus): ${first.firstFrameMs.toFixed(0)} ms (goal 3000 ms)`);
    check(run.backend.test(first.backend), `the panel reports the backend: "${first.backend}"`);

    let h = await settle(page);
    const [, , w, hgt] = h.viewport;
    check(Number.isInteger(w) && Number.isInteger(hgt) && w > 100 && hgt > 100, `viewport ${w}x${hgt} px`);
    const phongWeb = await shot(page, h);
    const phongNative = nativeRender(w, hgt, ['--shading', 'phong']);
    const cPhong = compare(phongWeb, phongNative);
    check(cPhong.disagreeing <= MAX_DISAGREEING && cPhong.mean <= MAX_MEAN, `seed, Phong, matches native render: ${describe(cPhong)}`);
    const covered = phongWeb.data.filter((v, i) => i % 4 === 2 && v > 20).length;
    check(covered > w * hgt * 0.1, `the torus covers ${covered} of ${w * hgt} pixels`);

    // A real click on the Gouraud button.
    let [cx, cy] = await center(page, h, 'Gouraud');
    await page.mouse.click(cx, cy);
    h = await settle(page, (s) => s.shading === 'gouraud');
    const gouraudWeb = await shot(page, h);
    const cGouraud = compare(gouraudWeb, nativeRender(w, hgt, ['--shading', 'gouraud']));
    check(cGouraud.disagreeing <= MAX_DISAGREEING && cGouraud.mean <= MAX_MEAN, `after clicking Gouraud, matches native Gouraud: ${describe(cGouraud)}`);
    const changed = compare(gouraudWeb, phongWeb);
    check(changed.disagreeing > 0.01, `the click changed the picture: ${describe(changed)} against Phong`);

    // A real drag on k_s's scale, leftwards: k_s falls, the highlight dims.
    [cx, cy] = await center(page, h, 'k_s scale');
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    for (let i = 1; i <= 10; i++) await page.mouse.move(cx - 6 * i, cy);
    await page.mouse.up();
    h = await settle(page, (s) => s.ks < 0.999);
    const dimWeb = await shot(page, h);
    const ks = h.ks.toFixed(6);
    const cDim = compare(dimWeb, nativeRender(w, hgt, ['--shading', 'gouraud', '--ks', `${ks},${ks},${ks}`]));
    check(cDim.disagreeing <= MAX_DISAGREEING && cDim.mean <= MAX_MEAN, `after dragging k_s to ${ks}, matches native: ${describe(cDim)}`);
    check(peak(dimWeb) < peak(gouraudWeb) - 10, `the highlight dimmed: peak ${peak(gouraudWeb).toFixed(1)} -> ${peak(dimWeb).toFixed(1)} levels`);

    check(!h.error, `no error in the panel (${h.error ?? 'none'})`);

    // A real click on "Open file…" and the browser's file chooser: a bad file
    // shows its error and the scene stays; a good one loads.
    // The button is covered by the page's own file input (src/app/web.rs,
    // FileInput), so the real click lands on the input itself. A pick still
    // needs a second click now and then (README, Known limits): the test
    // clicks again and prints a note.
    const pick = async (file) => {
      const [x, y] = await center(page, h, 'Open file');
      for (let attempt = 1; ; attempt++) {
        const before = await page.evaluate(() => window.fileInputClicks);
        choosers.length = 0;
        await page.mouse.click(x, y);
        // 20 s: software WebGPU can take seconds per frame.
        for (let t = 0; t < 400 && !choosers.length; t++) await page.waitForTimeout(50);
        const clicks = (await page.evaluate(() => window.fileInputClicks)) - before;
        if (choosers.length) {
          check(attempt === 1 && clicks === 1,
            `"Open file…" opens the chooser for ${file} on the first click (click ${attempt}; the page's file input received ${clicks})`);
          await choosers.shift().setFiles(file);
          return;
        }
        console.log(`note: click ${attempt} on "Open file…" for ${file} opened no chooser; the page's file input received ${clicks} click(s)`);
        if (attempt === 3) throw new Error(`no file chooser for ${file} after 3 clicks`);
        await settle(page);
      }
    };
    await pick('tests/gltf_invalid/nan_position.gltf');
    h = await settle(page, (s) => !!s.error);
    check(/nan_position\.gltf/.test(h.error) && /NaN or Inf/.test(h.error), `a bad file's error shows in the panel: "${h.error}"`);
    const afterBad = await shot(page, h);
    const cStay = compare(afterBad, dimWeb);
    check(h.triangles === 800 && cStay.max === 0, `and the previous scene stays (800 triangles, ${describe(cStay)})`);
    await pick('assets/suzanne.glb');
    h = await settle(page, (s) => s.triangles === 968);
    check(!h.error, `a good file from the picker loads: ${h.triangles} triangles (Suzanne has 968)`);

    // A meshopt-compressed, quantized file (gltfpack -cc) decodes in the page too.
    await dropFile(page, 'spot.gltfpack-cc-vpf.glb', readFileSync('tests/gltf_real/spot.gltfpack-cc-vpf.glb'));
    h = await settle(page, (s) => s.triangles === 5856 || !!s.error);
    check(h.triangles === 5856 && !h.error, `a dropped meshopt-compressed .glb loads: ${h.triangles} triangles (Spot has 5856) ${h.error ?? ''}`);

    // A textured, Draco-compressed quad (tests/gltf_textured/checker.draco.glb)
    // decodes and samples its texture in the page: the variant key says so,
    // and the pattern shows, red at its top-right cell (sRGB 222, 30, 100)
    // and green at its bottom-left one (30, 222, 100), each well away from
    // the light's highlight.
    await dropFile(page, 'checker.draco.glb', readFileSync('tests/gltf_textured/checker.draco.glb'));
    h = await settle(page, (s) => (s.triangles === 2 && / tex/.test(s.key)) || !!s.error);
    check(h.triangles === 2 && / tex/.test(h.key) && !h.error,
      `a dropped textured Draco .glb loads textured: ${h.triangles} triangles, key "${h.key}" ${h.error ?? ''}`);
    {
      const img = await shot(page, h);
      const at = (x, y) => { const i = 4 * (y * img.width + x); return [img.data[i], img.data[i + 1], img.data[i + 2]]; };
      const bg = at(0, 0);
      let [x0, y0, x1, y1] = [img.width, img.height, -1, -1];
      for (let y = 0; y < img.height; y++) for (let x = 0; x < img.width; x++) {
        const p = at(x, y);
        if (Math.abs(p[0] - bg[0]) + Math.abs(p[1] - bg[1]) + Math.abs(p[2] - bg[2]) > 6) {
          x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y);
        }
      }
      const cell = (i, j) => at(Math.round(x0 + (x1 - x0) * (2 * i + 1) / 8), Math.round(y0 + (y1 - y0) * (2 * j + 1) / 8));
      const [tr, bl] = [cell(3, 0), cell(0, 3)];
      check(x1 > x0 && tr[0] > tr[1] + 20 && bl[1] > bl[0] + 20,
        `and its pattern shows: top-right cell ${tr}, bottom-left cell ${bl}`);
    }

    // A file dropped on the page goes to the same loader.
    await dropFile(page, 'Box.glb', readFileSync('assets/Box.glb'));
    h = await settle(page, (s) => s.triangles === 12);
    check(!h.error, `a dropped .glb loads: ${h.triangles} triangles (Box has 12)`);

    // A hostile file dropped on the page: 700 bytes whose sparse accessor
    // asks for 10^12 vertices (it once aborted the page asking for 12 TB).
    // The page keeps running, names the problem, and keeps the Box.
    await dropFile(page, 'sparse_bomb.gltf', Buffer.from(JSON.stringify(sparseBomb())));
    h = await settle(page, (s) => !!s.error);
    // Natively the loader's own count check refuses it; in the browser (32-bit
    // usize) the JSON parser already refuses a count past usize, naming it.
    check(/sparse_bomb\.gltf/.test(h.error)
      && /more than 20000000 triangles|accessors\[0\]\.count/.test(h.error),
      `a dropped hostile file is refused by name: "${h.error}"`);
    const framesBefore = h.frames;
    await page.mouse.move(10, 10);
    h = await settle(page, (s) => s.frames > framesBefore);
    check(h.triangles === 12, `and the page still runs with the Box on screen (${h.triangles} triangles)`);

    // The heat-map and the NaN overlay read back asynchronously in the
    // browser too: Gouraud against Phong (the section needs a taller page).
    await page.setViewportSize({ width: 1000, height: 1000 });
    h = await settle(page);
    [cx, cy] = await center(page, h, 'Gouraud');
    await page.mouse.click(cx, cy);
    [cx, cy] = await center(page, h, 'Accuracy');
    await page.mouse.click(cx, cy);
    // Where timestamps exist (WebGPU) the section grows a GPU-time plot once
    // the first time arrives, moving the checkbox down: wait until it stays.
    // On software WebGPU a frame takes over a second, and a click whose
    // move, press and release land in one frame is sometimes not taken
    // (seen on the checkbox, not on the buttons above): click again, with a note.
    const clickUntil = async (name, done) => {
      for (let attempt = 1; attempt <= 4; attempt++) {
        const at = await stableRect(page, name);
        const [x, y] = await center(page, at, name);
        await page.mouse.click(x, y);
        await page.waitForTimeout(300);
        const now = await settle(page);
        if (done(now)) {
          if (attempt > 1) console.log(`note: ${name} took ${attempt} clicks`);
          return now;
        }
      }
      throw new Error(`${name} never took a click: ${JSON.stringify(await hook(page))}`);
    };
    h = await clickUntil('NaN overlay', (s) => s.nanOn || !!s.message);
    h = await settle(page, (s) => s.nanPixels !== undefined || !!s.message).catch(async (e) => {
      throw new Error(`${e.message}; layers: ${JSON.stringify(await hook(page).then((s) => [s.nanOn, s.nanPending, s.heatPending]))}`);
    });
    h = await clickUntil('vs Phong', (s) => !!s.heat || s.heatPending);
    h = await settle(page, (s) => !!s.heat);
    check(h.heat[1] > 0, `the heat-map arrives in the browser: mean ${h.heat[0].toFixed(2)}, max ${h.heat[1].toFixed(1)} levels`);
    check(h.nanPixels === 0 || /EXT_color_buffer_float/.test(h.message ?? ''),
      `the NaN overlay arrives (${h.nanPixels} pixels flagged) or says why not: "${h.message ?? ''}"`);

    // The pixel probe: Alt+click on the torus's left arm (its tube's centre
    // line sits 0.52 of the half-height left of the centre); the panel's
    // numbers come back through the hook, as `phong-lab probe --json` writes them.
    {
      const probe = await probeLeftArm(page, h);
      check(!!probe?.gpu && !!probe?.reference,
        `a probed pixel reports the GPU's steps beside the f64 model's: ${probe ? probe.pixel : 'no report'}`);
      if (probe?.gpu && probe?.reference) {
        const d = Math.max(...probe.gpu.levels.map((v, k) => Math.abs(v - probe.reference.levels[k])));
        check(d <= 1, `the probe's 8-bit value is within 1 level of the f64 model's: GPU ${probe.gpu.levels}, f64 ${probe.reference.levels}`);
        if (probe.shading === 'gouraud') {
          check(probe.vertices?.length === 3, `under Gouraud the probe reports the triangle's vertices: ${probe.vertices?.length}`);
        } else {
          const nl = probe.gpu.lights[0].n_dot_l[0], nl64 = probe.reference.steps.lights[0].n_dot_l[0];
          check(Math.abs(nl - nl64) < 1e-4, `the GPU's N·L is the f64 model's within f32 error: ${nl} vs ${nl64}`);
        }
      }
    }

    // Your own model, typed into the panel's editor: a broken line says
    // where and keeps what is drawn; the fixed model compiles and is drawn.
    h = await clickUntil('Your model', (s) => !!s.widgets?.['model editor']);
    const typeModel = async (text) => {
      const at = await stableRect(page, 'model editor');
      // Near its top: the editor is taller than what is left of the window.
      const [x] = await center(page, at, 'model editor');
      const y = at.widgets['model editor'][1] + 30;
      await page.mouse.click(x, y);
      await page.keyboard.press('Control+A');
      await page.keyboard.type(text);
    };
    await typeModel('fn shade(p: vec3<f32>) -> vec3<f32> {\n    return p +;\n}\n');
    h = await settle(page, (s) => !!s.modelError);
    check(/editor\.wgsl:2:/.test(h.modelError), `a broken line in the editor says where: "${h.modelError}"`);
    await typeModel(LAMBERT);
    h = await settle(page, (s) => !s.modelError && / user/.test(s.key));
    check(/ user/.test(h.key), `the fixed model compiles and is drawn: key "${h.key}"`);
    check(errors.length === 0, `no console errors${errors.length ? ': ' + errors.join(' | ') : ''}`);
  } catch (e) {
    check(false, `${run.name}: ${e.message}${errors.length ? '; console errors: ' + errors.join(' | ') : ''}`);
  }
  // Closed before the pages below: with it still open on software WebGPU,
  // each of their frames took 0.4 to 0.65 s, against 0.01 to 0.02 s in a
  // browser with no other page (frame_compare.sh), 2026-12-22.
  await page.close().catch(() => {});
  // The bench and link pages are their own page loads: checked whatever happened above.
  try {
    if (!skipped) await linkPages(browser);
  } catch (e) {
    check(false, `${run.name} link pages: ${e.message}`);
  }
  try {
    if (!skipped) await flatNormal(browser, run);
  } catch (e) {
    check(false, `${run.name} Flat normal: ${e.message}`);
  }
  try {
    // On WebGL2 only: the loop is the same wgpu code on both backends, and
    // on software WebGPU, beside the viewer's own frames, a pane's frame took
    // 4.6 s (2026-12-22), minutes for the check; the bench page's grid runs on both.
    if (!skipped && run.name === 'WebGL2') await gridTimes(browser);
  } catch (e) {
    check(false, `${run.name} grid times: ${e.message}`);
  }
  try {
    if (!skipped) await handsAndKeys(browser);
  } catch (e) {
    check(false, `${run.name} keys and touch: ${e.message}`);
  }
  // three.js itself against the threejs preset: once, on WebGL2 (three.js's renderer).
  try {
    if (!skipped && run.name === 'WebGL2') await threeJsAgrees(browser, nativeBin, work, check);
  } catch (e) {
    check(false, `three.js comparison: ${e.message}`);
  }
  try {
    if (!skipped) await benchPages(browser, run);
  } catch (e) {
    check(false, `${run.name} bench page: ${e.message}`);
  } finally {
    await browser.close();
  }
}

// The site around the viewer (scripts/site.sh), served under a sub-path:
// every link and image of its index and of every docs page resolves,
// relative to the page it is on, to a file the host serves.
async function siteLinks() {
  const hrefs = async (page) => {
    const html = await (await fetch(page)).text();
    return [...html.matchAll(/(?:href|src)="([^"#]+)[^"]*"/g)]
      .filter((m) => !/^https?:/.test(m[1]))
      .map((m) => new URL(m[1].replace(/&amp;/g, '&'), page).href);
  };
  const index = new URL('../index.html', `${url}/`).href;
  const docsIndex = new URL('docs/index.html', index).href;
  const pages = (await hrefs(docsIndex)).filter((l) => /\/docs\/[^/]+\.html$/.test(l));
  const links = [...await hrefs(index), ...await hrefs(docsIndex)];
  for (const p of new Set(pages)) links.push(...await hrefs(p));
  check(links.every((l) => l.startsWith(new URL('.', index).href)), 'every site link stays under the site\'s own sub-path');
  const broken = [];
  for (const l of new Set(links)) if (!(await fetch(l)).ok) broken.push(l);
  check(links.length > 10 && broken.length === 0, `the site's ${links.length} links resolve${broken.length ? '; broken: ' + broken.join(' ') : ''}`);
}
try {
  await siteLinks();
} catch (e) {
  check(false, `site links: ${e.message}`);
}

console.log(failures ? `\n${failures} check(s) failed` : '\nall browser checks passed');
process.exit(failures ? 1 : 0);
