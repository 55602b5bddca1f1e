// phong-lab's browser frame against three.js's and a plain WebGL2 page's,
// in the browser test's headless Chromium (docs/web.md, "The browser frame
// against three.js"). Run by tests/web/frame_compare.sh, which builds and
// serves the site; usage: node frame_compare.mjs APP-URL NATIVE-phong-lab OUT.json
//
// Every page draws the seed torus, TorusGeometry(10, 3, 16, 25) (the
// browser test checks it is phong-lab's vertex for vertex), at 640×480 with
// the seed's model, and times FRAMES frames after WARMUP untimed ones, two
// ways:
//   - latency ("frame"): each frame finished before the next, phong-lab by
//     an awaited one-pixel read-back (its bench page's default), the WebGL
//     pages by a synchronous one-pixel readPixels: the median frame;
//   - throughput ("end"): every frame issued, the page's event loop run
//     between frames without waiting for the GPU, then one read of one
//     pixel: the wall time over the frames.
// The pages:
//   - phong-lab's bench page: each scheme, its floor (positions only, the
//     same mesh) and an empty pass (a clear), on WebGL2 and on WebGPU;
//   - three.js 0.187 (tests/web/package.json) with a ShaderMaterial holding
//     textbook Phong in its own GLSL, per scheme, and an empty scene, drawn
//     into an offscreen WebGLRenderTarget (RGBA8 and depth, as phong-lab's);
//   - a plain WebGL2 page running, on the same buffers and the same uniform
//     block, the GLSL naga writes for the seed's variant (`phong-lab shader
//     --emit glsl`), the GLSL wgpu hands WebGL2 for it in the page (caught
//     on its way into shaderSource), and a hand-written equivalent: the
//     shader's own cost; naga's also on a 32-bit float depth buffer, the
//     depth format phong-lab draws with.
// Each set runs ROUNDS times in turn (phong-lab, three.js, plain, again),
// so a load that comes and goes shows as a spread between rounds.
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import * as THREE from 'three';
import { HAND } from './seed_glsl.mjs';

const [appUrl, nativeBin, outFile] = process.argv.slice(2);
if (!appUrl || !nativeBin || !outFile) {
  console.error('usage: node frame_compare.mjs APP-URL NATIVE-phong-lab OUT.json');
  process.exit(2);
}
const here = dirname(fileURLToPath(import.meta.url));
const THREE_JS = readFileSync(join(here, 'node_modules/three/build/three.module.js'));
const THREE_CORE = readFileSync(join(here, 'node_modules/three/build/three.core.js'));
const [W, H] = [640, 480];
const FRAMES = Number(process.env.FRAMES || 200);
const WARMUP = 10;
const ROUNDS = Number(process.env.ROUNDS || 2);
const MODES = ['frame', 'end'];
const SCHEMES = ['phong', 'gouraud', 'flat'];

const BASE_FLAGS = [
  '--headless', '--no-sandbox', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];
// WebGPU on SwiftShader takes about 0.4 s a frame with its read-back
// (the browser test, 2026-12-22): it times fewer frames.
const BACKENDS = [
  { name: 'WebGL2', flags: [], frames: FRAMES },
  {
    name: 'WebGPU', frames: Number(process.env.WEBGPU_FRAMES || 30),
    flags: ['--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-vulkan=swiftshader', '--use-angle=swiftshader'],
  },
];

// The seed's textbook Phong in GLSL ES 3.00, as three.js's ShaderMaterial
// runs it (three.js turns varying and gl_FragColor into GLSL ES 3.00's in, out
// and its output on WebGL2): I = Ia·ka + Ip·(kd·max(N·L, 0) + ks·max(R·V, 0)^n),
// the specular term only where N·L > 0, clamped, written unencoded.
const MODEL = `
vec3 shade(vec3 p, vec3 N) {
  vec3 L = normalize(uLight - p);
  vec3 V = normalize(-p);
  float nl = dot(N, L);
  vec3 c = uIa * uKa;
  if (nl > 0.0) {
    vec3 R = reflect(-L, N);
    c += uIp * (uKd * nl + uKs * pow(max(dot(R, V), 0.0), uN));
  }
  return clamp(c, 0.0, 1.0);
}`;
const THREE_UNIFORMS = 'uniform vec3 uLight; uniform vec3 uIa; uniform vec3 uIp; uniform vec3 uKa; uniform vec3 uKd; uniform vec3 uKs; uniform float uN;';
const THREE_SHADERS = {
  phong: {
    vertex: 'varying vec3 vPos; varying vec3 vNormal; void main() { vec4 p = modelViewMatrix * vec4(position, 1.0); vPos = p.xyz; vNormal = normalMatrix * normal; gl_Position = projectionMatrix * p; }',
    fragment: `${THREE_UNIFORMS} varying vec3 vPos; varying vec3 vNormal; ${MODEL}
      void main() { gl_FragColor = vec4(shade(vPos, normalize(vNormal)), 1.0); }`,
  },
  gouraud: {
    vertex: `${THREE_UNIFORMS} varying vec3 vColor; ${MODEL}
      void main() { vec4 p = modelViewMatrix * vec4(position, 1.0); vColor = shade(p.xyz, normalize(normalMatrix * normal)); gl_Position = projectionMatrix * p; }`,
    fragment: 'varying vec3 vColor; void main() { gl_FragColor = vec4(vColor, 1.0); }',
  },
  flat: {
    vertex: 'varying vec3 vPos; void main() { vec4 p = modelViewMatrix * vec4(position, 1.0); vPos = p.xyz; gl_Position = projectionMatrix * p; }',
    fragment: `${THREE_UNIFORMS} varying vec3 vPos; ${MODEL}
      void main() { gl_FragColor = vec4(shade(vPos, normalize(cross(dFdx(vPos), dFdy(vPos)))), 1.0); }`,
  },
};

// The timing loop every WebGL page shares: draw() issues one frame,
// read() reads one pixel synchronously. Throughput returns to the event
// loop between frames (a MessageChannel post, no wait for the GPU), as
// phong-lab's bench page does.
const LOOP = `
const channel = new MessageChannel();
const yieldNow = () => new Promise((resolve) => { channel.port1.onmessage = () => resolve(); channel.port2.postMessage(null); });
async function measure(draw, read, mode, frames, warmup) {
  for (let i = 0; i < warmup; i++) { draw(); read(); }
  if (mode === 'end') {
    const t0 = performance.now();
    for (let i = 0; i < frames; i++) { draw(); if (i + 1 < frames) await yieldNow(); }
    read();
    return { ms: (performance.now() - t0) / frames };
  }
  const times = [];
  for (let i = 0; i < frames; i++) {
    const t0 = performance.now();
    draw(); read();
    times.push(performance.now() - t0);
  }
  times.sort((a, b) => a - b);
  return { ms: times[Math.floor(times.length / 2)] };
}`;

function threePage(scheme, mode) {
  return `<!doctype html><html><body style="margin:0"><canvas id="c" width="${W}" height="${H}"></canvas>
<script>window.shaderErrors = []; const e = console.error; console.error = (...a) => { window.shaderErrors.push(String(a[0]).slice(0, 300)); e(...a); };</script>
<script type="module">
import * as THREE from './three.module.js';
${LOOP}
const renderer = new THREE.WebGLRenderer({ canvas: document.getElementById('c'), antialias: false });
renderer.setPixelRatio(1);
renderer.setSize(${W}, ${H}, false);
const camera = new THREE.PerspectiveCamera(75, ${W} / ${H}, 0.1, 1000);
camera.position.set(0, 0, 25);
camera.lookAt(0, 0, 0);
camera.updateMatrixWorld();
const scene = new THREE.Scene();
const scheme = ${JSON.stringify(scheme)};
if (scheme !== 'empty') {
  const s = ${JSON.stringify(THREE_SHADERS)}[scheme];
  const v3 = (x, y, z) => new THREE.Vector3(x, y, z);
  const light = v3(-20, 10, 10).applyMatrix4(camera.matrixWorldInverse);
  const material = new THREE.ShaderMaterial({
    vertexShader: s.vertex, fragmentShader: s.fragment,
    uniforms: {
      uLight: { value: light }, uIa: { value: v3(0.3, 0.3, 0.3) }, uIp: { value: v3(0.7, 0.7, 0.7) },
      uKa: { value: v3(0.25, 0.25, 0.85) }, uKd: { value: v3(0.25, 0.25, 0.85) }, uKs: { value: v3(1, 1, 1) }, uN: { value: 16 },
    },
  });
  scene.add(new THREE.Mesh(new THREE.TorusGeometry(10, 3, 16, 25), material));
}
// Offscreen, as phong-lab and the plain page draw: an RGBA8 target with a
// depth buffer (a canvas would also be composited at every yield).
const target = new THREE.WebGLRenderTarget(${W}, ${H}, { depthBuffer: true });
renderer.setRenderTarget(target);
const px = new Uint8Array(4);
const read = (x, y, out) => renderer.readRenderTargetPixels(target, x, y, 1, 1, out);
const r = await measure(() => renderer.render(scene, camera), () => read(0, 0, px),
  ${JSON.stringify(mode)}, ${FRAMES}, ${WARMUP});
// A pixel on the torus's left arm, to show the frame was drawn (GL's rows run bottom up).
const centre = new Uint8Array(4);
renderer.render(scene, camera);
read(${W / 2 - 120}, ${H / 2}, centre);
r.pixel = Array.from(centre);
r.errors = window.shaderErrors;
document.title = 'DONE ' + JSON.stringify(r);
</script></body></html>`;
}

function plainPage(program, mode, torus, uniformHex) {
  return `<!doctype html><html><body style="margin:0"><canvas id="c" width="${W}" height="${H}"></canvas>
<script type="module">
${LOOP}
const gl = document.getElementById('c').getContext('webgl2', { antialias: false });
const p = ${JSON.stringify(program)};
function compile(type, text) {
  const s = gl.createShader(type); gl.shaderSource(s, text); gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
  return s;
}
const prog = gl.createProgram();
gl.attachShader(prog, compile(gl.VERTEX_SHADER, p.vertex));
gl.attachShader(prog, compile(gl.FRAGMENT_SHADER, p.fragment));
gl.linkProgram(prog);
if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(prog));
for (const name of ['Frame', 'Frame_block_0Vertex', 'Frame_block_0Fragment']) {
  const i = gl.getUniformBlockIndex(prog, name);
  if (i !== gl.INVALID_INDEX) gl.uniformBlockBinding(prog, i, 0);
}
const hex = ${JSON.stringify(uniformHex)};
const bytes = new Uint8Array(hex.length / 2).map((_, i) => parseInt(hex.substr(2 * i, 2), 16));
const ubo = gl.createBuffer();
gl.bindBuffer(gl.UNIFORM_BUFFER, ubo);
gl.bufferData(gl.UNIFORM_BUFFER, bytes, gl.STATIC_DRAW);
gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, ubo);
const t = ${JSON.stringify(torus)};
const vao = gl.createVertexArray();
gl.bindVertexArray(vao);
[t.position, t.normal].forEach((data, loc) => {
  gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
  gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(data), gl.STATIC_DRAW);
  gl.enableVertexAttribArray(loc);
  gl.vertexAttribPointer(loc, 3, gl.FLOAT, false, 0, 0);
});
gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, gl.createBuffer());
gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint32Array(t.index), gl.STATIC_DRAW);
// An offscreen RGBA8 target with a depth buffer, as phong-lab draws into.
const fb = gl.createFramebuffer();
gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
const tex = gl.createTexture();
gl.bindTexture(gl.TEXTURE_2D, tex);
gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, ${W}, ${H});
gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0);
const depth = gl.createRenderbuffer();
gl.bindRenderbuffer(gl.RENDERBUFFER, depth);
// 24-bit depth, or 32-bit float as phong-lab's Depth32Float (p.depth32f).
gl.renderbufferStorage(gl.RENDERBUFFER, p.depth32f ? gl.DEPTH_COMPONENT32F : gl.DEPTH_COMPONENT24, ${W}, ${H});
gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, depth);
gl.viewport(0, 0, ${W}, ${H});
gl.enable(gl.DEPTH_TEST);
gl.enable(gl.CULL_FACE);
// naga's GLSL flips y (WebGPU's clip space in GL's), which turns the winding.
gl.frontFace(p.flipsY ? gl.CW : gl.CCW);
gl.useProgram(prog);
const px = new Uint8Array(4);
const draw = () => {
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  gl.drawElements(gl.TRIANGLES, t.index.length, gl.UNSIGNED_INT, 0);
};
const r = await measure(draw, () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px), ${JSON.stringify(mode)}, ${FRAMES}, ${WARMUP});
// A pixel on the torus's left arm, to show the program drew it.
const centre = new Uint8Array(4);
gl.readPixels(${W / 2 - 120}, ${H / 2}, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, centre);
r.pixel = Array.from(centre);
document.title = 'DONE ' + JSON.stringify(r);
</script></body></html>`;
}

// What `phong-lab shader` prints for the seed under `scheme`: one stage's GLSL from its #version on.
function nagaGlsl(scheme, stage) {
  const text = execFileSync(nativeBin, ['shader', '--shading', scheme, '--emit', 'glsl', '--stage', stage]).toString();
  return text.slice(text.indexOf('#version'));
}

function torusArrays() {
  const g = new THREE.TorusGeometry(10, 3, 16, 25);
  return {
    position: Array.from(g.attributes.position.array),
    normal: Array.from(g.attributes.normal.array),
    index: Array.from(g.index.array),
  };
}

async function titled(page, address, what) {
  await page.goto(address);
  await page.waitForFunction(() => /^(DONE|ERROR) /.test(document.title), null, { timeout: 300000 });
  const title = await page.title();
  if (!title.startsWith('DONE ')) throw new Error(`${what}: ${title.slice(0, 300)}`);
  return JSON.parse(title.slice(5));
}

// A page served from memory at http://bench.test/ (three.js beside it).
async function served(browser, html) {
  const page = await browser.newPage({ viewport: { width: W, height: H }, deviceScaleFactor: 1 });
  await page.route('http://bench.test/**', (route) => {
    const path = new URL(route.request().url()).pathname;
    const body = path.endsWith('three.module.js') ? THREE_JS : path.endsWith('three.core.js') ? THREE_CORE : html;
    route.fulfill({ body, contentType: path.endsWith('.js') ? 'text/javascript' : 'text/html' });
  });
  return page;
}

async function phongLabRow(browser, pass, scheme, mode, frames) {
  const page = await browser.newPage({ viewport: { width: 1000, height: 640 }, deviceScaleFactor: 1 });
  try {
    const q = `bench=1&w=${W}&h=${H}&frames=${frames}&readback=${mode}&pass=${pass}`;
    const r = await titled(page, `${appUrl}/?${q}#v1&sh=${scheme}`, `phong-lab ${pass} ${scheme} ${mode}`);
    return { ms: r.median_ms, backend: r.backend };
  } finally {
    await page.close();
  }
}

// A page's result; an uncaught error on it (a shader that does not compile) fails the row.
async function htmlRow(browser, html, what) {
  const page = await served(browser, html);
  try {
    const r = await Promise.race([
      titled(page, 'http://bench.test/index.html', what),
      new Promise((_, reject) => page.on('pageerror', (e) => reject(new Error(`${what}: ${e}`)))),
    ]);
    return r;
  } finally {
    await page.close();
  }
}

// PAGES=plain (or phong-lab, three.js, comma-separated) times only those.
const pages = (name) => !process.env.PAGES || process.env.PAGES.split(',').includes(name);
const rows = [];
let failed = 0;
function record(row) {
  rows.push(row);
  console.log(`${row.backend.padEnd(7)} ${row.page.padEnd(18)} ${row.what.padEnd(8)} ${row.mode.padEnd(6)} round ${row.round}: ${row.ms.toFixed(3)} ms${row.note ? ' ' + row.note : ''}`);
}

// The GLSL wgpu itself hands WebGL2 for the seed's Phong, caught on its
// way into shaderSource on a bench page: run on the plain page beside
// naga's (as `phong-lab shader` prints it) and the hand-written one.
async function wgpuGlsl(browser) {
  const page = await browser.newPage({ viewport: { width: 1000, height: 640 }, deviceScaleFactor: 1 });
  try {
    await page.addInitScript(() => {
      window.caughtSources = [];
      const original = WebGL2RenderingContext.prototype.shaderSource;
      WebGL2RenderingContext.prototype.shaderSource = function (shader, source) {
        window.caughtSources.push(source);
        return original.call(this, shader, source);
      };
    });
    await titled(page, `${appUrl}/?bench=1&w=64&h=64&frames=2#v1&sh=phong`, 'the shaders wgpu compiles');
    const sources = await page.evaluate(() => window.caughtSources);
    const vertex = sources.find((t) => /PhongOut/.test(t) && /gl_Position =/.test(t));
    const fragment = sources.find((t) => /PhongOut/.test(t) && /phong_parts/.test(t) && !/gl_Position =/.test(t));
    return vertex && fragment ? { vertex, fragment, flipsY: true } : null;
  } finally {
    await page.close();
  }
}

const torus = torusArrays();
const uniforms = execFileSync(nativeBin, ['shader', '--emit', 'uniforms', '--size', `${W}x${H}`]).toString()
  .split('\n').filter((l) => l && !l.startsWith('//')).join('');
const plain = {};
for (const scheme of ['phong', 'gouraud']) {
  plain[`naga ${scheme}`] = { vertex: nagaGlsl(scheme, 'vertex'), fragment: nagaGlsl(scheme, 'fragment'), flipsY: true };
  // The same program on a 32-bit float depth buffer, phong-lab's format.
  plain[`naga-d32f ${scheme}`] = { ...plain[`naga ${scheme}`], depth32f: true };
  plain[`hand ${scheme}`] = { ...HAND[scheme], flipsY: false };
}

// BACKENDS=WebGL2 (or WebGPU) runs one of them.
for (const backend of BACKENDS.filter((b) => !process.env.BACKENDS || process.env.BACKENDS.split(',').includes(b.name))) {
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true, args: [...BASE_FLAGS, ...backend.flags],
  });
  try {
    if (backend.name === 'WebGL2' && pages('plain')) {
      const caught = await wgpuGlsl(browser);
      console.log(caught ? 'caught the GLSL wgpu compiles for the seed\'s Phong' : 'did not catch wgpu\'s GLSL');
      if (caught) plain['wgpu phong'] = caught;
      if (caught && process.env.SAVE_GLSL) writeFileSync(process.env.SAVE_GLSL, `${caught.vertex}\n// ----\n${caught.fragment}`);
    }
    for (let round = 1; round <= ROUNDS; round++) {
      for (const mode of MODES) {
        for (const [pass, scheme] of pages('phong-lab') ? [...SCHEMES.map((s) => ['scene', s]), ['floor', 'phong'], ['empty', 'phong']] : []) {
          const r = await phongLabRow(browser, pass, scheme, mode, backend.frames);
          record({ backend: backend.name, page: 'phong-lab', what: pass === 'scene' ? scheme : pass, mode, round, ms: r.ms, note: r.backend });
        }
        if (backend.name !== 'WebGL2') continue;
        for (const scheme of pages('three.js') ? [...SCHEMES, 'empty'] : []) {
          const r = await htmlRow(browser, threePage(scheme, mode), `three.js ${scheme} ${mode}`);
          const note = `pixel ${r.pixel}${r.errors?.length ? '; errors: ' + r.errors.join(' | ') : ''}`;
          record({ backend: backend.name, page: 'three.js', what: scheme, mode, round, ms: r.ms, note });
        }
        for (const [name, program] of pages('plain') ? Object.entries(plain) : []) {
          const r = await htmlRow(browser, plainPage(program, mode, torus, uniforms), `plain ${name} ${mode}`);
          const [page, scheme] = name.split(' ');
          record({ backend: backend.name, page: `plain WebGL2, ${page}`, what: scheme, mode, round, ms: r.ms, note: `pixel ${r.pixel}` });
        }
      }
    }
  } catch (e) {
    console.log(`${backend.name}: ${e.message}`);
    failed += 1;
  } finally {
    await browser.close();
  }
}

// Each (backend, page, what, mode): its rounds and their median.
const groups = new Map();
for (const r of rows) {
  const k = [r.backend, r.page, r.what, r.mode].join('|');
  if (!groups.has(k)) groups.set(k, []);
  groups.get(k).push(r.ms);
}
const median = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];
const summary = [...groups].map(([k, v]) => {
  const [backend, page, what, mode] = k.split('|');
  return { backend, page, what, mode, rounds: v, median_ms: median(v) };
});
writeFileSync(outFile, JSON.stringify({
  date: new Date().toISOString(), size: [W, H], frames: Object.fromEntries(BACKENDS.map((b) => [b.name, b.frames])),
  warmup: WARMUP, rounds: ROUNDS,
  chromium: execFileSync(process.env.CHROMIUM || '/usr/bin/chromium', ['--version'], { stdio: ['ignore', 'pipe', 'ignore'] }).toString().trim(),
  rows, summary,
}, null, 1));
console.log('\n| backend | page | what | latency (ms) | throughput (ms) |\n|---|---|---|---:|---:|');
const at = (b, p, w, m) => summary.find((s) => s.backend === b && s.page === p && s.what === w && s.mode === m);
const seen = new Set();
for (const s of summary) {
  const k = [s.backend, s.page, s.what].join('|');
  if (seen.has(k)) continue;
  seen.add(k);
  const cell = (m) => {
    const x = at(s.backend, s.page, s.what, m);
    return x ? `${x.median_ms.toFixed(2)} (${x.rounds.map((v) => v.toFixed(2)).join(', ')})` : '—';
  };
  console.log(`| ${s.backend} | ${s.page} | ${s.what} | ${cell('frame')} | ${cell('end')} |`);
}
console.log(`\nwritten ${outFile}`);
process.exit(failed ? 1 : 0);
