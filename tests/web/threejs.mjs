// three.js MeshPhongMaterial against phong-lab's "threejs" preset
// (assets/presets/threejs.json): the seed torus drawn by three 0.187 itself
// in the browser, and by `phong-lab render --preset threejs`, compared over
// the pixels both cover.
//
// The scene, in three.js's own units: TorusGeometry(10, 3, 16, 25) (the
// seed's; its vertices are checked against phong-lab's formula below), a
// PointLight of intensity 420·π at (−20, 10, 10) (decay 2, distance 0), an
// AmbientLight of 0.3·π, colours set as linear values, output sRGB, no tone
// mapping. three.js's diffuse is k_d/π times the irradiance, so its
// intensities are π times phong-lab's (docs/conventions.md). k_s is 0.2 on
// both sides (the preset's own is the seed's 1, where F0 = 1 makes Fresnel
// 1 everywhere). On this scene Fresnel still changes the image by under a
// level (V·H is near 1): its form is tested in tests/it/conventions.rs.
import { readFileSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { execFileSync } from 'node:child_process';
import { PNG } from 'pngjs';
import * as THREE from 'three';

const here = dirname(fileURLToPath(import.meta.url));
const THREE_JS = readFileSync(join(here, 'node_modules/three/build/three.module.js'));
const THREE_CORE = readFileSync(join(here, 'node_modules/three/build/three.core.js'));
const [W, H] = [640, 480];

// Bounds over pixels both images cover (three.js draws them through ANGLE's
// GLSL on SwiftShader, phong-lab through naga on lavapipe): the same model in
// f32, so interior pixels differ by f32 rounding, up to a few tenths of a
// level after the sRGB curve (whose slope reaches 12.92 near black, so 1e-4
// linear is 0.33 levels there); pixels on the silhouette, partly covered,
// can differ by much more on either rasterizer. Mean 1 and p99 3 levels hold
// the interior to about one level and leave the silhouette (about 1% of the
// covered pixels at this size) outside the 99th percentile.
const MAX_MEAN = 1;
const MAX_P99 = 3;

const PAGE = `<!doctype html><html><body style="margin:0;background:#000">
<canvas id="c" width="${W}" height="${H}"></canvas>
<script type="module">
import * as THREE from './three.module.js';
const canvas = document.getElementById('c');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
renderer.setSize(${W}, ${H}, false);
renderer.setClearColor(0x000000, 1);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(75, ${W} / ${H}, CAMERA_NEAR, CAMERA_FAR);
camera.position.set(0, 0, 25);
camera.lookAt(0, 0, 0);
const lin = (r, g, b) => new THREE.Color().setRGB(r, g, b, THREE.LinearSRGBColorSpace);
const material = new THREE.MeshPhongMaterial({ color: lin(0.25, 0.25, 0.85), specular: lin(0.2, 0.2, 0.2), shininess: 16 });
scene.add(new THREE.Mesh(new THREE.TorusGeometry(10, 3, 16, 25), material));
scene.add(new THREE.AmbientLight(lin(1, 1, 1), 0.3 * Math.PI));
const light = new THREE.PointLight(lin(1, 1, 1), 420 * Math.PI, 0, 2);
light.position.set(-20, 10, 10);
scene.add(light);
renderer.render(scene, camera);
window.done = true;
</script></body></html>`;

// three.js's TorusGeometry(10, 3, 16, 25), vertex for vertex, against the
// formula phong-lab's `Mesh::torus` evaluates (src/scene/mesh.rs).
function torusMatches() {
  const g = new THREE.TorusGeometry(10, 3, 16, 25);
  const p = g.attributes.position.array;
  let worst = 0, k = 0;
  for (let j = 0; j <= 16; j++) {
    for (let i = 0; i <= 25; i++, k++) {
      const u = (i / 25) * Math.PI * 2, v = (j / 16) * Math.PI * 2;
      const want = [(10 + 3 * Math.cos(v)) * Math.cos(u), (10 + 3 * Math.cos(v)) * Math.sin(u), 3 * Math.sin(v)];
      for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(p[3 * k + c] - want[c]));
    }
  }
  const indices = g.index.count;
  return { vertices: k, sameCount: p.length === 3 * k, worst, indices };
}

export async function threeJsAgrees(browser, nativeBin, work, check) {
  const t = torusMatches();
  // f32 positions of values up to 13: 1e-6 is a few ulps.
  check(t.sameCount && t.worst < 1e-5 && t.indices === 16 * 25 * 6,
    `three.js's TorusGeometry(10, 3, 16, 25) is phong-lab's torus vertex for vertex: ${t.vertices} vertices, worst ${t.worst.toExponential(1)}, ${t.indices} indices`);
  const seed = JSON.parse(execFileSync(nativeBin, ['link', '--json']).toString() || '{}');
  const near = seed.clip?.[0] ?? 0.1, far = seed.clip?.[1] ?? 1000;
  const page = await browser.newPage({ viewport: { width: W, height: H }, deviceScaleFactor: 1 });
  await page.route('http://three.test/**', (route) => {
    const path = new URL(route.request().url()).pathname;
    const body = path.endsWith('three.module.js') ? THREE_JS
      : path.endsWith('three.core.js') ? THREE_CORE
      : PAGE.replace('CAMERA_NEAR', String(near)).replace('CAMERA_FAR', String(far));
    route.fulfill({ body, contentType: path.endsWith('.js') ? 'text/javascript' : 'text/html' });
  });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto('http://three.test/index.html');
  await page.waitForFunction(() => window.done === true, null, { timeout: 30000 });
  const three = PNG.sync.read(await page.locator('#c').screenshot());
  await page.close();
  const out = join(work, 'threejs-preset.png');
  const link = execFileSync(nativeBin, ['link', '--preset', 'threejs']).toString().trim() + '&ks=0.2,0.2,0.2';
  execFileSync(nativeBin, ['render', '--link', link, '--size', `${W}x${H}`, '--out', out], { stdio: 'pipe' });
  const ours = PNG.sync.read(readFileSync(out));
  const diffs = [];
  for (let i = 0; i < W * H; i++) {
    const a = [0, 1, 2].map((c) => three.data[4 * i + c]);
    const b = [0, 1, 2].map((c) => ours.data[4 * i + c]);
    if (a.every((v) => v === 0) || b.every((v) => v === 0)) continue;
    diffs.push(Math.max(...a.map((v, c) => Math.abs(v - b[c]))));
  }
  diffs.sort((x, y) => x - y);
  const mean = diffs.reduce((s, d) => s + d, 0) / Math.max(diffs.length, 1);
  const p99 = diffs[Math.floor(diffs.length * 0.99)] ?? 255;
  check(errors.length === 0 && diffs.length > 10000 && mean <= MAX_MEAN && p99 <= MAX_P99,
    `three.js MeshPhongMaterial and the threejs preset agree over ${diffs.length} covered pixels: mean ${mean.toFixed(3)}, p99 ${p99}, max ${diffs.at(-1)} levels (bounds ${MAX_MEAN}, ${MAX_P99})${errors.length ? '; page errors: ' + errors.join(' | ') : ''}`);
}
