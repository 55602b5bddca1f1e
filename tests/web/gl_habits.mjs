// Does the way wgpu's GL backend drives a draw cost SwiftShader time?
// (docs/web.md, "The browser frame against three.js"). On one WebGL2
// context, naga's GLSL for the seed's Phong (`phong-lab shader --emit glsl`)
// is drawn two ways: plainly (A) and with one of wgpu's habits, read off a
// trace of the bench page's WebGL calls (B). Blocks of BLOCK frames (20),
// each frame issued with the event loop run between frames, then one
// synchronous read; A and B alternate for PAIRS pairs (12), and the result
// is the median of the per-pair ratios B/A, so a load that comes and goes
// cancels. 'same' is B = A: the method's own spread.
//   node tests/web/gl_habits.mjs target/debug/phong-lab
//   VARIANTS=all,clears node tests/web/gl_habits.mjs target/debug/phong-lab
//   node tests/web/gl_habits.mjs target/debug/phong-lab --inside http://127.0.0.1:8766/app
// --inside runs A's loop in phong-lab's bench page (after its own run) and
// on a blank page, in turn, three times: what the page around it costs.
// Needs what tests/web/run.sh needs (playwright-core, three, Chromium).
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import * as THREE from 'three';
import { HAND } from './seed_glsl.mjs';
const [nativeBin, flag, appUrl] = process.argv.slice(2);
if (!nativeBin || (flag && (flag !== '--inside' || !appUrl))) {
  console.error('usage: node gl_habits.mjs NATIVE-phong-lab [--inside APP-URL]');
  process.exit(2);
}

const [W, H] = [640, 480];
const BLOCK = Number(process.env.BLOCK || 20), PAIRS = Number(process.env.PAIRS || 12);
const naga = (scheme, stage) => { const t = execFileSync(nativeBin, ['shader', '--shading', scheme, '--emit', 'glsl', '--stage', stage]).toString(); return t.slice(t.indexOf('#version')); };
const uniforms = execFileSync(nativeBin, ['shader', '--emit', 'uniforms', '--size', `${W}x${H}`]).toString().split('\n').filter((l) => l && !l.startsWith('//')).join('');
const g = new THREE.TorusGeometry(10, 3, 16, 25);
const torus = { position: Array.from(g.attributes.position.array), normal: Array.from(g.attributes.normal.array), index: Array.from(g.index.array) };
const prog = { vertex: naga('phong', 'vertex'), fragment: naga('phong', 'fragment') };
const F = prog.fragment;
const SAFE = /vec3 safe_normalize\(vec3 v_4\) \{[\s\S]*?\n\}/, POW = /float specular_power\(float r_dot_v, float n_2\) \{[\s\S]*?\n\}/;
if (!SAFE.test(F) || !POW.test(F)) throw new Error('guards not found');
const FRAG = {
  nosafe: F.replace(SAFE, 'vec3 safe_normalize(vec3 v_4) { return normalize(v_4); }'),
  nopow: F.replace(POW, 'float specular_power(float r_dot_v, float n_2) { return pow(clamp(r_dot_v, 0.0, 1.0), n_2); }'),
};
FRAG.fastsafe = F.replace(SAFE, `vec3 safe_normalize(vec3 v_4) {
    float d = dot(v_4, v_4);
    if (d > 1e-30 && d < 1e30) { return v_4 * inversesqrt(d); }
    float m = max(max(abs(v_4.x), abs(v_4.y)), abs(v_4.z));
    if (!((m > 1e-30))) { return vec3(0.0); }
    vec3 s_2 = (v_4 / vec3(m));
    return (s_2 * inversesqrt(dot(s_2, s_2)));
}`);
FRAG.recip = F.replace(SAFE, `vec3 safe_normalize(vec3 v_4) {
    float m = max(max(abs(v_4.x), abs(v_4.y)), abs(v_4.z));
    if (!((m > 1e-30))) { return vec3(0.0); }
    vec3 s_2 = v_4 * (1.0 / m);
    return (s_2 * inversesqrt(dot(s_2, s_2)));
}`);
FRAG.recipsel = F.replace(SAFE, `vec3 safe_normalize(vec3 v_4) {
    float m = max(max(abs(v_4.x), abs(v_4.y)), abs(v_4.z));
    vec3 s_2 = v_4 * (1.0 / max(m, 1e-30));
    vec3 r = s_2 * inversesqrt(max(dot(s_2, s_2), 1e-30));
    return m > 1e-30 ? r : vec3(0.0);
}`);
// twovar: the position a varying of its own again (the vertex stage writes
// it; the fragment stage reads it instead of rebuilding it from the pixel).
const VERT = {};
VERT.twovar = prog.vertex.replace('smooth out vec4 _vs2fs_location0;', 'smooth out vec4 _vs2fs_location0;\nsmooth out vec3 _vs2fs_location1;')
  .replace('_vs2fs_location0 = _e23.normal_depth;', '_vs2fs_location0 = _e23.normal_depth;\n    _vs2fs_location1 = (_e12 * vec4(v_2.position, 1.0)).xyz;');
FRAG.twovar = F.replace('smooth in vec4 _vs2fs_location0;', 'smooth in vec4 _vs2fs_location0;\nsmooth in vec3 _vs2fs_location1;')
  .replace('vec3 _e12 = view_position(in_2.clip.xy, in_2.normal_depth.w);', 'vec3 _e12 = _vs2fs_location1;');
if (!VERT.twovar.includes('location1 =') || !FRAG.twovar.includes('_e12 = _vs2fs_location1')) throw new Error('varyings not found');
// What a key that proved |v|² finite would allow: no scaling, only the zero guard, as a select.
FRAG.zerosel = F.replace(SAFE, `vec3 safe_normalize(vec3 v_4) {
    float d = dot(v_4, v_4);
    return d > 1e-36 ? v_4 * inversesqrt(d) : vec3(0.0);
}`);
// The same members as a named block instead of one struct inside a block.
{
  const struct = F.match(/struct Frame \{([\s\S]*?)\n\};/)[1];
  FRAG.blockinst = F.replace('layout(std140) uniform Frame_block_0Fragment { Frame _group_0_binding_0_fs; };',
    `layout(std140) uniform Frame_block_0Fragment {${struct}\n} _group_0_binding_0_fs;`);
  if (FRAG.blockinst === F) throw new Error('uniform block not found');
}
// naga's own inputs and uniforms, and main written as the hand-written
// shader's (plain normalize and pow; the position rebuilt as naga's is):
// what naga's helpers and structure cost. handfs_safe keeps safe_normalize.
{
  const head = F.slice(0, F.indexOf('vec3 safe_normalize('));
  const safe = F.match(SAFE)[0];
  const u = '_group_0_binding_0_fs';
  const body = (norm) => `
void main() {
  vec4 u = ${u}.unproject;
  float z = _vs2fs_location0.w;
  vec3 p = vec3(-z * ((gl_FragCoord.xy - u.xy) * u.zw), z);
  vec3 N = ${norm}(_vs2fs_location0.xyz);
  vec3 L = ${norm}(${u}.lights[0].vector.xyz - p);
  vec3 V = ${norm}(-p);
  float nl = dot(N, L);
  vec3 c = ${u}.ambient.rgb * ${u}.ka.rgb;
  if (nl > 0.0) {
    vec3 R = reflect(-L, N);
    c += ${u}.lights[0].color.rgb * (${u}.kd.rgb * nl + ${u}.ks.rgb * pow(max(dot(R, V), 0.0), ${u}.params.x));
  }
  _fs2p_location0 = vec4(clamp(c, 0.0, 1.0), 1.0);
}`;
  FRAG.handfs = head + body('normalize');
  // The same, its pieces in functions (as naga's are), then also returning
  // naga's Shade struct from the light's function.
  const calls = (shade) => `
float sp(float r, float n) { return pow(max(r, 0.0), n); }
${shade ? 'Shade' : 'vec3'} lt(vec3 N, vec3 V, vec3 L, vec3 rad) {
  ${shade ? 'Shade s = Shade(vec3(0.0), vec3(0.0));' : 'vec3 c = vec3(0.0);'}
  float nl = dot(N, L);
  if (nl > 0.0) {
    ${shade ? 's.tinted = rad * (' + u + '.kd.rgb * nl); s.specular = rad * (' + u + '.ks.rgb * sp(dot(reflect(-L, N), V), ' + u + '.params.x));'
            : 'c = rad * (' + u + '.kd.rgb * nl + ' + u + '.ks.rgb * sp(dot(reflect(-L, N), V), ' + u + '.params.x));'}
  }
  return ${shade ? 's' : 'c'};
}
vec3 vp(vec2 px, float z) { vec4 u = ${u}.unproject; return vec3(-z * ((px - u.xy) * u.zw), z); }
vec3 model(vec3 p, vec3 n) {
  vec3 N = normalize(n); vec3 V = normalize(-p);
  vec3 c = ${u}.ambient.rgb * ${u}.ka.rgb;
  ${shade ? 'Shade t = lt(N, V, normalize(' + u + '.lights[0].vector.xyz - p), ' + u + '.lights[0].color.rgb); c += t.tinted + t.specular;'
          : 'c += lt(N, V, normalize(' + u + '.lights[0].vector.xyz - p), ' + u + '.lights[0].color.rgb);'}
  return c;
}
void main() { _fs2p_location0 = vec4(clamp(model(vp(gl_FragCoord.xy, _vs2fs_location0.w), _vs2fs_location0.xyz), 0.0, 1.0), 1.0); }`;
  FRAG.handfs_calls = head + calls(false);
  FRAG.handfs_struct = head + calls(true);
  FRAG.handfs_safe = head + safe + '\n' + body('safe_normalize');
}
FRAG.noguards = FRAG.nosafe.replace(POW, 'float specular_power(float r_dot_v, float n_2) { return pow(clamp(r_dot_v, 0.0, 1.0), n_2); }');
// noguards and then: the tint (1 here) not multiplied; the terminator a constant.
FRAG.ng_notint = FRAG.noguards.replace(/ \* tint_[0-9]\)/g, ')');
FRAG.ng_noterm = FRAG.noguards.replace('float _e13 = terminator;', 'float _e13 = 0.0;');
FRAG.ng_nofront = FRAG.noguards.replace('bool front_2 = gl_FrontFacing;', '');
FRAG.ng_max = FRAG.noguards.replace('pow(clamp(r_dot_v, 0.0, 1.0), n_2)', 'pow(max(r_dot_v, 0.0), n_2)');
if (FRAG.ng_nofront === FRAG.noguards || FRAG.ng_max === FRAG.noguards) throw new Error('front or pow not found');
// Halves of naga's program against the hand-written forms: main as one
// expression (ng_main); phong_parts as one expression a light (ng_parts).
FRAG.ng_main = FRAG.noguards.slice(0, FRAG.noguards.indexOf('void main()')) +
  'void main() { _fs2p_location0 = display(phong_model(view_position(gl_FragCoord.xy, _vs2fs_location0.w), _vs2fs_location0.xyz, vec3(1.0))); }\n';
const PARTS = /Shade phong_parts\(vec3 p, vec3 n_in, vec3 tint_3\) \{[\s\S]*?\n\}\n/;
FRAG.ng_parts = FRAG.noguards.replace(PARTS, `Shade phong_parts(vec3 p, vec3 n_in, vec3 tint_3) {
    vec3 n = safe_normalize(n_in); vec3 v = safe_normalize(-p);
    Shade t = light_term(n, v, safe_normalize(_group_0_binding_0_fs.lights[0].vector.xyz - p), _group_0_binding_0_fs.lights[0].color.xyz, tint_3);
    return Shade(t.tinted + _group_0_binding_0_fs.ambient.xyz * _group_0_binding_0_fs.ka.xyz * tint_3, t.specular);
}
`);
// ng_parts in two steps: only the radiance var gone; only the Shade var.
FRAG.ng_rad = FRAG.noguards.replace('vec3 radiance_1 = vec3(0.0);', '').replace('radiance_1 = _e37.xyz;', '').replace('vec3 _e41 = radiance_1;', 'vec3 _e41 = _e37.xyz;');
FRAG.ng_shade = FRAG.noguards.replace('Shade s_1 = Shade(vec3(0.0), vec3(0.0));', '').replace('vec3 _e13 = s_1.tinted;', 'vec3 _e13 = vec3(0.0);')
  .replace('s_1.tinted = (_e13 + ((_e16.xyz * _e20.xyz) * tint_3));', 'vec3 amb = (_e13 + ((_e16.xyz * _e20.xyz) * tint_3));')
  .replace(/vec3 _e44 = s_1\.tinted;\s*s_1\.tinted = \(_e44 \+ _e42\.tinted\);\s*vec3 _e48 = s_1\.specular;\s*s_1\.specular = \(_e48 \+ _e42\.specular\);\s*\}\s*Shade _e51 = s_1;\s*return _e51;/,
    'return Shade(amb + _e42.tinted, _e42.specular); }');
if (FRAG.ng_rad === FRAG.noguards || !FRAG.ng_shade.includes('return Shade(amb') || /\bs_1\b/.test(FRAG.ng_shade)) throw new Error('radiance or Shade var not found');
// The same phong_parts with every guard kept.
FRAG.parts = F.replace(PARTS, FRAG.ng_parts.match(PARTS)[0]);
if (FRAG.ng_parts === FRAG.noguards || FRAG.parts === F) throw new Error('phong_parts not found');
if (FRAG.ng_notint === FRAG.noguards || FRAG.ng_noterm === FRAG.noguards) throw new Error('tint or terminator not found');

// Each habit (B's only change; 'all' is every one but polls85):
//   upload: the uniform block rewritten each frame; stencil: the stencil test on,
//   a no-op; scissor: over the whole target; inst: drawElementsInstanced, one
//   instance; inval: the depth invalidated after the pass; d32f: 32-bit float
//   depth; interleave: position and normal in one buffer; clears: colour and
//   depth cleared apart; fence: a fence and a flush a frame; polls: every
//   pending fence polled a frame; polls85: 85 fences polled a frame (what the
//   bench page held); reattach: the attachments re-attached each pass.
// And B's fragment shader changed instead (what the guards cost): nosafe:
//   safe_normalize as a plain normalize; nopow: specular_power's branches as
//   one clamp; noguards: both; recip, recipsel, fastsafe: other forms of
//   safe_normalize that keep its guarantees; zerosel: no scaling, the zero
//   guard as a select (safe only where |v|² cannot overflow); blockinst:
//   the uniforms as a named block's members, not a struct inside a block.
// handfs, handfs_safe: naga's fragment stage with main written by hand
//   (above).
// twovar: the position as a varying, not rebuilt from the pixel (both stages).
// hand: B is the hand-written Phong (tests/web/seed_glsl.mjs), both stages:
//   the whole gap between naga's program and it, in this method.
const VARIANTS = (process.env.VARIANTS || 'same,upload,stencil,scissor,inst,inval,d32f,interleave,clears,fence,polls,polls85,reattach,all,nosafe,nopow,noguards,recip,recipsel,fastsafe,zerosel,blockinst,handfs,handfs_safe,hand,ng_notint,ng_noterm,handfs_calls,handfs_struct,ng_nofront,ng_max,ng_main,ng_parts,ng_rad,ng_shade,parts,twovar').split(',');
function page(variant) {
  const P2 = variant === 'hand' ? HAND.phong : { vertex: VERT[variant] || prog.vertex, fragment: FRAG[variant] || prog.fragment };
  return `<!doctype html><html><body><canvas id="c" width="${W}" height="${H}"></canvas><script type="module">
const gl = document.getElementById('c').getContext('webgl2', { antialias: false });
const P = ${JSON.stringify(prog)}; const P2 = ${JSON.stringify(P2)}; const t = ${JSON.stringify(torus)}; const hex = ${JSON.stringify(uniforms)};
const v = ${JSON.stringify(variant)}; const has = (k) => v === k || (v === 'all' && k !== 'same' && k !== 'polls85');
function compile(type, text) { const s = gl.createShader(type); gl.shaderSource(s, text); gl.compileShader(s); if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s)); return s; }
function program(Q) { const p = gl.createProgram(); gl.attachShader(p, compile(gl.VERTEX_SHADER, Q.vertex)); gl.attachShader(p, compile(gl.FRAGMENT_SHADER, Q.fragment)); gl.linkProgram(p);
  for (const n of ['Frame', 'Frame_block_0Vertex', 'Frame_block_0Fragment']) { const i = gl.getUniformBlockIndex(p, n); if (i !== gl.INVALID_INDEX) gl.uniformBlockBinding(p, i, 0); } return p; }
const bytes = new Uint8Array(hex.length / 2).map((_, i) => parseInt(hex.substr(2 * i, 2), 16));
const ubo = gl.createBuffer(); gl.bindBuffer(gl.UNIFORM_BUFFER, ubo); gl.bufferData(gl.UNIFORM_BUFFER, bytes, gl.DYNAMIC_DRAW);
function vao(interleave) { const a = gl.createVertexArray(); gl.bindVertexArray(a);
  if (interleave) { const n = t.position.length / 3; const d = new Float32Array(6 * n);
    for (let i = 0; i < n; i++) for (let k = 0; k < 3; k++) { d[6 * i + k] = t.position[3 * i + k]; d[6 * i + 3 + k] = t.normal[3 * i + k]; }
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer()); gl.bufferData(gl.ARRAY_BUFFER, d, gl.STATIC_DRAW);
    for (const l of [0, 1]) { gl.enableVertexAttribArray(l); gl.vertexAttribPointer(l, 3, gl.FLOAT, false, 24, 12 * l); }
  } else [t.position, t.normal].forEach((d, l) => { gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer()); gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(d), gl.STATIC_DRAW); gl.enableVertexAttribArray(l); gl.vertexAttribPointer(l, 3, gl.FLOAT, false, 0, 0); });
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, gl.createBuffer()); gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint32Array(t.index), gl.STATIC_DRAW); gl.bindVertexArray(null); return a; }
function target(d32f) { const fb = gl.createFramebuffer(); gl.bindFramebuffer(gl.FRAMEBUFFER, fb); const tex = gl.createTexture(); gl.bindTexture(gl.TEXTURE_2D, tex); gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, ${W}, ${H});
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0); const rb = gl.createRenderbuffer(); gl.bindRenderbuffer(gl.RENDERBUFFER, rb);
  gl.renderbufferStorage(gl.RENDERBUFFER, d32f ? gl.DEPTH_COMPONENT32F : gl.DEPTH_COMPONENT24, ${W}, ${H}); gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, rb); return { fb, tex, rb }; }
function setup(wgpu) { const t = target(wgpu && has('d32f')); return { prog: program(wgpu ? P2 : P), vao: vao(wgpu && has('interleave')), fb: t.fb, tex: t.tex, rb: t.rb, wgpu }; }
const A = setup(false), B = setup(true);
let fence = null; const fences = [];
function draw(s) {
  const w = s.wgpu; const on = (k) => w && has(k);
  gl.bindFramebuffer(gl.FRAMEBUFFER, s.fb); gl.viewport(0, 0, ${W}, ${H});
  if (on('reattach')) { gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, s.fb); gl.framebufferTexture2D(gl.DRAW_FRAMEBUFFER, gl.DEPTH_STENCIL_ATTACHMENT, gl.TEXTURE_2D, null, 0);
    for (let i = 0; i < 8; i++) gl.framebufferTexture2D(gl.DRAW_FRAMEBUFFER, gl.COLOR_ATTACHMENT0 + i, gl.TEXTURE_2D, null, 0);
    gl.colorMask(true, true, true, true); gl.depthMask(true); gl.stencilMask(0xffffffff);
    gl.framebufferTexture2D(gl.DRAW_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, s.tex, 0); gl.framebufferRenderbuffer(gl.DRAW_FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, s.rb);
    gl.depthRange(0, 1); gl.drawBuffers([gl.COLOR_ATTACHMENT0]); }
  if (on('upload')) { gl.bindBuffer(gl.COPY_WRITE_BUFFER, ubo); gl.bufferSubData(gl.COPY_WRITE_BUFFER, 0, bytes); gl.bindBuffer(gl.COPY_WRITE_BUFFER, null); }
  gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, ubo);
  if (on('scissor')) { gl.enable(gl.SCISSOR_TEST); gl.scissor(0, 0, ${W}, ${H}); } else gl.disable(gl.SCISSOR_TEST);
  gl.disable(gl.STENCIL_TEST);
  if (on('clears')) { gl.clearBufferfv(gl.COLOR, 0, [0, 0, 0, 1]); gl.clearDepth(1); gl.clear(gl.DEPTH_BUFFER_BIT); } else gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  gl.useProgram(s.prog); gl.bindVertexArray(s.vao); gl.enable(gl.DEPTH_TEST); gl.enable(gl.CULL_FACE); gl.frontFace(gl.CW);
  if (on('stencil')) { gl.enable(gl.STENCIL_TEST); gl.stencilFuncSeparate(gl.FRONT_AND_BACK, gl.ALWAYS, 0, 0); gl.stencilMaskSeparate(gl.FRONT_AND_BACK, 0); }
  if (on('inst')) gl.drawElementsInstanced(gl.TRIANGLES, t.index.length, gl.UNSIGNED_INT, 0, 1); else gl.drawElements(gl.TRIANGLES, t.index.length, gl.UNSIGNED_INT, 0);
  if (on('inval')) gl.invalidateFramebuffer(gl.FRAMEBUFFER, [gl.DEPTH_ATTACHMENT]);
  gl.bindVertexArray(null);
  if (on('polls85')) { for (const f of fences) gl.getSyncParameter(f, gl.SYNC_STATUS); fences.push(gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0)); gl.flush(); while (fences.length > 85) gl.deleteSync(fences.shift()); }
  if (on('polls')) { for (let i = fences.length - 1; i >= 0; i--) { if (gl.getSyncParameter(fences[i], gl.SYNC_STATUS) === gl.SIGNALED) { gl.deleteSync(fences[i]); fences.splice(i, 1); } }
    fences.push(gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0)); gl.flush(); }
  if (on('fence')) { if (fence) { gl.getSyncParameter(fence, gl.SYNC_STATUS); gl.deleteSync(fence); } fence = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0); gl.flush(); }
}
const px = new Uint8Array(4);
const read = (s) => { gl.bindFramebuffer(gl.FRAMEBUFFER, s.fb); gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px); };
const ch = new MessageChannel(); const yieldNow = () => new Promise((r) => { ch.port1.onmessage = () => r(); ch.port2.postMessage(null); });
async function block(s) { read(s); const t0 = performance.now(); for (let i = 0; i < ${BLOCK}; i++) { draw(s); await yieldNow(); } read(s); return (performance.now() - t0) / ${BLOCK}; }
for (let i = 0; i < 3; i++) { await block(A); await block(B); }
const ratios = [], as = [], bs = [];
for (let i = 0; i < ${PAIRS}; i++) { const first = i % 2 ? B : A, second = i % 2 ? A : B; const x = await block(first), y = await block(second);
  const a = i % 2 ? y : x, b = i % 2 ? x : y; as.push(a); bs.push(b); ratios.push(b / a); }
const med = (v) => [...v].sort((p, q) => p - q)[Math.floor(v.length / 2)];
const c = new Uint8Array(4); gl.bindFramebuffer(gl.FRAMEBUFFER, B.fb); gl.readPixels(${W / 2 - 120}, ${H / 2}, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, c);
document.title = 'DONE ' + JSON.stringify({ ratio: med(ratios), lo: Math.min(...ratios), hi: Math.max(...ratios), a: med(as), b: med(bs), pixel: Array.from(c), err: gl.getError() });
</script></body></html>`;
}
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true, args: ['--headless', '--no-sandbox', '--disable-quic', '--no-first-run', '--disable-background-networking'] });
if (flag === '--inside') {
  // A's loop as a module script added to a page, on a canvas of its own.
  const html = page('same');
  const script = html.slice(html.indexOf('<script type="module">') + 22, html.lastIndexOf('</script>'))
    .replace("document.getElementById('c')", `(() => { const c = document.createElement('canvas'); c.width = ${W}; c.height = ${H}; document.body.appendChild(c); return c; })()`)
    .replace("document.title = 'DONE ' +", 'window.habits =');
  for (let round = 0; round < 3; round++) {
    for (const where of ['bench page', 'blank page']) {
      const p = await browser.newPage({ viewport: { width: 1000, height: 640 } });
      if (where === 'bench page') {
        await p.goto(`${appUrl}/?bench=1&w=${W}&h=${H}&frames=20&readback=end#v1&sh=phong`);
        await p.waitForFunction(() => /^(DONE|ERROR) /.test(document.title), null, { timeout: 300000 });
      } else {
        await p.route('http://bench.test/**', (r) => r.fulfill({ body: '<!doctype html><html><body></body></html>', contentType: 'text/html' }));
        await p.goto('http://bench.test/index.html');
      }
      await p.addScriptTag({ content: script, type: 'module' });
      await p.waitForFunction(() => window.habits, null, { timeout: 300000 });
      const r = JSON.parse(await p.evaluate(() => window.habits));
      console.log(`${where.padEnd(10)} naga's Phong, plain loop: ${r.a.toFixed(2)} ms a frame (pixel ${r.pixel})`);
      await p.close();
    }
  }
  await browser.close();
  process.exit(0);
}
for (const variant of VARIANTS) {
  const p = await browser.newPage({ viewport: { width: W, height: H } });
  await p.route('http://bench.test/**', (r) => r.fulfill({ body: page(variant), contentType: 'text/html' }));
  p.on('pageerror', (e) => console.log(variant, 'ERROR', String(e)));
  await p.goto('http://bench.test/index.html');
  await p.waitForFunction(() => /^(DONE|ERROR) /.test(document.title), null, { timeout: 300000 });
  const r = JSON.parse((await p.title()).slice(5));
  console.log(`${variant.padEnd(10)} B/A ${r.ratio.toFixed(3)} (${r.lo.toFixed(3)}-${r.hi.toFixed(3)})  A ${r.a.toFixed(2)} ms  B ${r.b.toFixed(2)} ms  pixel ${r.pixel} err ${r.err}`);
  await p.close();
}
await browser.close();
