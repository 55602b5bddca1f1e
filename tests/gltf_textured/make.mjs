// Writes the textured test models of this folder (issue 13):
//
//   cd /some/dir && npm install sharp@0.34 && node /path/to/make.mjs OUTDIR
//
// sharp (libvips) encodes the JPEG; the PNG is written here with zlib. Each
// file is a 2 × 2 quad in the XY plane facing +Z, with UV (0, 0) at its
// top-left corner (-1, 1) and (1, 1) at its bottom-right corner (1, -1), and
// a 4 × 4 pattern of cells: cell (col, row) has the sRGB colour
// (30 + 64·col, 30 + 64·row, 100). tests/textures.rs checks that each cell
// lands where the UVs say.
import { createRequire } from "module";
import { deflateSync } from "zlib";
import { writeFileSync } from "fs";
import { join } from "path";
const require = createRequire(process.cwd() + "/");
const sharp = require("sharp");

const out = process.argv[2] ?? ".";
const cell = (col, row) => [30 + 64 * col, 30 + 64 * row, 100];

// RGB pixels, `px` pixels per cell side.
function pattern(px) {
  const side = 4 * px;
  const data = Buffer.alloc(side * side * 3);
  for (let y = 0; y < side; y++)
    for (let x = 0; x < side; x++)
      data.set(cell(Math.floor(x / px), Math.floor(y / px)), 3 * (y * side + x));
  return { side, data };
}

function crc32(buf) {
  let c = ~0;
  for (const b of buf) {
    c ^= b;
    for (let k = 0; k < 8; k++) c = c & 1 ? (c >>> 1) ^ 0xedb88320 : c >>> 1;
  }
  return ~c >>> 0;
}

function png({ side, data }) {
  const chunk = (type, body) => {
    const len = Buffer.alloc(4);
    len.writeUInt32BE(body.length);
    const tb = Buffer.concat([Buffer.from(type), body]);
    const crc = Buffer.alloc(4);
    crc.writeUInt32BE(crc32(tb));
    return Buffer.concat([len, tb, crc]);
  };
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(side, 0);
  ihdr.writeUInt32BE(side, 4);
  ihdr.set([8, 2, 0, 0, 0], 8); // 8-bit RGB
  const rows = [];
  for (let y = 0; y < side; y++) {
    rows.push(Buffer.from([0]), data.subarray(3 * side * y, 3 * side * (y + 1)));
  }
  return Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    chunk("IHDR", ihdr),
    chunk("IDAT", deflateSync(Buffer.concat(rows))),
    chunk("IEND", Buffer.alloc(0)),
  ]);
}

const pad4 = (b) => Buffer.concat([b, Buffer.alloc((4 - (b.length % 4)) % 4)]);
const f32 = (a) => Buffer.from(new Float32Array(a).buffer);

// A GLB of the quad with `image` (bytes, mime), `sampler` and an optional
// KHR_texture_transform on the base-colour texture.
function glb(image, mime, sampler, transform) {
  const pos = f32([-1, 1, 0, 1, 1, 0, -1, -1, 0, 1, -1, 0]);
  const nrm = f32([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1]);
  const uv = f32([0, 0, 1, 0, 0, 1, 1, 1]);
  const idx = Buffer.from(new Uint16Array([0, 2, 1, 1, 2, 3]).buffer);
  const parts = [pos, nrm, uv, pad4(idx), pad4(image)];
  const views = [];
  let off = 0;
  for (const p of parts) {
    views.push({ buffer: 0, byteOffset: off, byteLength: p.length });
    off += p.length;
  }
  views[3].byteLength = 12;
  views[4].byteLength = image.length;
  const info = { index: 0 };
  const json = {
    asset: { version: "2.0", generator: "phong-lab tests/gltf_textured/make.mjs" },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0 }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0, NORMAL: 1, TEXCOORD_0: 2 }, indices: 3, material: 0 }] }],
    materials: [{ pbrMetallicRoughness: { baseColorTexture: info, metallicFactor: 0 } }],
    textures: [{ source: 0, sampler: 0 }],
    samplers: [sampler],
    images: [{ bufferView: 4, mimeType: mime }],
    accessors: [
      { bufferView: 0, componentType: 5126, count: 4, type: "VEC3", min: [-1, -1, 0], max: [1, 1, 0] },
      { bufferView: 1, componentType: 5126, count: 4, type: "VEC3" },
      { bufferView: 2, componentType: 5126, count: 4, type: "VEC2" },
      { bufferView: 3, componentType: 5123, count: 6, type: "SCALAR" },
    ],
    bufferViews: views,
    buffers: [{ byteLength: off }],
  };
  if (transform) {
    info.extensions = { KHR_texture_transform: transform };
    json.extensionsUsed = ["KHR_texture_transform"];
  }
  return container(json, Buffer.concat(parts));
}

// A GLB of `json` and its binary chunk.
function container(json, bin) {
  const jsonBuf = Buffer.from(JSON.stringify(json));
  const jsonChunk = Buffer.concat([jsonBuf, Buffer.alloc((4 - (jsonBuf.length % 4)) % 4, 0x20)]);
  const header = Buffer.alloc(12);
  header.writeUInt32LE(0x46546c67, 0);
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + 8 + jsonChunk.length + 8 + bin.length, 8);
  const ch = (len, type) => {
    const b = Buffer.alloc(8);
    b.writeUInt32LE(len, 0);
    b.writeUInt32LE(type, 4);
    return b;
  };
  return Buffer.concat([header, ch(jsonChunk.length, 0x4e4f534a), jsonChunk, ch(bin.length, 0x004e4942), bin]);
}

// A `side` × `side` RGB image of one colour.
function solid(side, rgb) {
  const data = Buffer.alloc(side * side * 3);
  for (let i = 0; i < side * side; i++) data.set(rgb, 3 * i);
  return { side, data };
}

// Three quads in a row, x ∈ [-3, -1], [-1, 1], [1, 3]: the left one samples
// the pattern (texture 0), the middle one has no texture and base colour
// 0.5 grey, the right one samples another texture (texture 1, solid red)
// under a white base colour. phong-lab draws one texture per model: the
// right quad must show its base colour (white), not either image.
function threeMaterials(pattern, red) {
  const quads = [-2, 0, 2];
  const parts = [];
  const views = [];
  let off = 0;
  const push = (b) => {
    const p = pad4(b);
    views.push({ buffer: 0, byteOffset: off, byteLength: b.length });
    parts.push(p);
    off += p.length;
    return views.length - 1;
  };
  const accessors = [];
  const prims = quads.map((cx, k) => {
    const pos = push(f32([cx - 1, 1, 0, cx + 1, 1, 0, cx - 1, -1, 0, cx + 1, -1, 0]));
    const nrm = push(f32([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1]));
    const uv = push(f32([0, 0, 1, 0, 0, 1, 1, 1]));
    const idx = push(Buffer.from(new Uint16Array([0, 2, 1, 1, 2, 3]).buffer));
    accessors.push(
      { bufferView: pos, componentType: 5126, count: 4, type: "VEC3", min: [cx - 1, -1, 0], max: [cx + 1, 1, 0] },
      { bufferView: nrm, componentType: 5126, count: 4, type: "VEC3" },
      { bufferView: uv, componentType: 5126, count: 4, type: "VEC2" },
      { bufferView: idx, componentType: 5123, count: 6, type: "SCALAR" },
    );
    return { attributes: { POSITION: 4 * k, NORMAL: 4 * k + 1, TEXCOORD_0: 4 * k + 2 }, indices: 4 * k + 3, material: k };
  });
  const img0 = push(pattern);
  const img1 = push(red);
  const json = {
    asset: { version: "2.0", generator: "phong-lab tests/gltf_textured/make.mjs" },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0 }],
    meshes: [{ primitives: prims }],
    materials: [
      { pbrMetallicRoughness: { baseColorTexture: { index: 0 }, metallicFactor: 0 } },
      { pbrMetallicRoughness: { baseColorFactor: [0.5, 0.5, 0.5, 1], metallicFactor: 0 } },
      { pbrMetallicRoughness: { baseColorTexture: { index: 1 }, metallicFactor: 0 } },
    ],
    textures: [{ source: 0, sampler: 0 }, { source: 1, sampler: 0 }],
    samplers: [nearest],
    images: [{ bufferView: img0, mimeType: "image/png" }, { bufferView: img1, mimeType: "image/png" }],
    accessors,
    bufferViews: views,
    buffers: [{ byteLength: off }],
  };
  return container(json, Buffer.concat(parts));
}

// NEAREST, clamped, no mipmaps: one texel per cell.
const nearest = { magFilter: 9728, minFilter: 9728, wrapS: 33071, wrapT: 33071 };
const png4 = png(pattern(1));
writeFileSync(join(out, "checker.glb"), glb(png4, "image/png", nearest));
// The extension's own example: offset (0, 1), rotation π/2, scale 0.5.
writeFileSync(
  join(out, "checker_transform.glb"),
  glb(png4, "image/png", nearest, { offset: [0, 1], rotation: Math.PI / 2, scale: [0.5, 0.5] }),
);
// Repeat along u, mirrored repeat along v, NEAREST, with the coordinates
// scaled by 2 (so they run over [0, 2]).
writeFileSync(
  join(out, "checker_repeat.glb"),
  glb(png4, "image/png", { magFilter: 9728, minFilter: 9728, wrapS: 10497, wrapT: 33648 }, { scale: [2, 2] }),
);
writeFileSync(join(out, "three_materials.glb"), threeMaterials(png4, png(solid(2, [250, 40, 40]))));
// JPEG, 16 pixels per cell, no chroma subsampling; glTF's default sampler
// (trilinear, repeat).
const { side, data } = pattern(16);
const jpeg = await sharp(data, { raw: { width: side, height: side, channels: 3 } })
  .jpeg({ quality: 100, chromaSubsampling: "4:4:4" })
  .toBuffer();
writeFileSync(join(out, "checker_jpeg.glb"), glb(jpeg, "image/jpeg", {}));
