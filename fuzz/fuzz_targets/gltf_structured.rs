//! A structure-aware target: the fuzzer's bytes choose a glTF document's
//! shape (huge and zero counts, sparse accessors without a view, node chains,
//! cycles, one mesh under many nodes, many buffers on one GLB chunk, one
//! accessor shared by many primitives, odd strides and offsets), which is
//! written as a GLB and loaded under a small budget. The load must return Ok
//! or Err, never panic, hang (libFuzzer's `-timeout`) or allocate past what
//! the budget allows (`-malloc_limit_mb`, see `docs/gltf.md#fuzzing`).
//! Beside the fuzzed arrays it may add a textured triangle whose PNG holds
//! a large `iCCP` profile and a hostile header, a meshopt placeholder of
//! zero blocks, and a camera; a camera the limits accept must give finite
//! matrices and a bounded frame cost.
#![no_main]

#[path = "../../tests/it/builders.rs"]
mod builders;

use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;
use serde_json::{Value, json};

/// The load budget here: small, so an allocation that escapes it stands out
/// against the 1 GiB malloc limit the run is given.
const BUDGET: u64 = 64 << 20;

#[derive(Arbitrary, Debug)]
enum Count {
    Small(u8),
    Medium(u16),
    /// The sizes that overflowed or aliased before: 2³², 10¹², u64::MAX …
    Edge(u8),
    Raw(u64),
}

impl Count {
    fn value(&self) -> u64 {
        const EDGES: [u64; 10] = [
            0,
            1,
            3,
            1 << 31,
            (1 << 32) - 1,
            1 << 32,
            1_000_000_000_000,
            60_000_000,
            u64::MAX / 12,
            u64::MAX,
        ];
        match self {
            Count::Small(v) => *v as u64,
            Count::Medium(v) => *v as u64,
            Count::Edge(i) => EDGES[*i as usize % EDGES.len()],
            Count::Raw(v) => *v,
        }
    }
}

#[derive(Arbitrary, Debug)]
struct Sparse {
    count: Count,
    indices_view: u8,
    indices_type: u8,
    values_view: u8,
}

#[derive(Arbitrary, Debug)]
struct Accessor {
    view: Option<u8>,
    offset: Count,
    component: u8,
    kind: u8,
    count: Count,
    normalized: bool,
    sparse: Option<Sparse>,
}

#[derive(Arbitrary, Debug)]
struct View {
    buffer: u8,
    offset: Count,
    length: Count,
    stride: Option<u8>,
}

#[derive(Arbitrary, Debug)]
struct Buffer {
    /// Some(n): `data:` URI of n bytes; None: the GLB's BIN chunk.
    data: Option<u8>,
    length: Count,
}

#[derive(Arbitrary, Debug)]
struct Primitive {
    position: u8,
    normal: Option<u8>,
    indices: Option<u8>,
    mode: Option<u8>,
}

#[derive(Arbitrary, Debug)]
struct Node {
    mesh: Option<u8>,
    children: Vec<u32>,
    scale: Option<[f32; 3]>,
}

#[derive(Arbitrary, Debug)]
struct Shape {
    accessors: Vec<Accessor>,
    views: Vec<View>,
    buffers: Vec<Buffer>,
    /// Copies of buffer 0, each naming the BIN chunk (or its URI).
    buffer_copies: u16,
    meshes: Vec<Vec<Primitive>>,
    /// The same primitive repeated, all on one accessor.
    primitive_copies: u16,
    nodes: Vec<Node>,
    /// A chain of nodes, each the only child of the one before, at most
    /// 2¹⁷ long; `chain_mesh` on its last node, `chain_cycle` back to its top.
    chain: u32,
    chain_mesh: Option<u8>,
    chain_cycle: bool,
    /// Nodes that each hold mesh 0, all roots (instancing).
    instances: u16,
    roots: Vec<u32>,
    bin: Vec<u8>,
    texture: Option<TextureShape>,
    meshopt: Option<MeshoptShape>,
    camera: Option<CameraShape>,
}

/// A textured triangle whose PNG has an `iCCP` profile of `1 + 258·k`
/// zero bytes and the header's width and height.
#[derive(Arbitrary, Debug)]
struct TextureShape {
    profile_k: u32,
    width: Count,
    height: Count,
}

/// A meshopt attribute view of `count` zero elements over a fallback
/// buffer of `length` bytes, as a triangle's positions.
#[derive(Arbitrary, Debug)]
struct MeshoptShape {
    count: Count,
    length: Count,
    stride: u8,
}

#[derive(Arbitrary, Debug)]
struct CameraShape {
    eye: [f32; 3],
    target: [f32; 3],
    fov: f32,
    near: f32,
    far: f32,
}

/// Standard base64 with padding, for `data:` URIs.
fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ABC[(n >> (18 - 6 * i)) as usize & 63] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn data_uri(bytes: &[u8]) -> String {
    format!("data:application/octet-stream;base64,{}", base64(bytes))
}

/// The PNG of `t`: a 1×1 image's data under a header of `t`'s size, and the profile.
fn png(t: &TextureShape) -> Vec<u8> {
    let mut png = builders::png_with_profile(t.profile_k as usize % (1 << 20));
    // IHDR's width and height sit at bytes 16..24 (signature 8, length 4, type 4).
    let side = |c: &Count| (c.value() as u32).to_be_bytes();
    png[16..20].copy_from_slice(&side(&t.width));
    png[20..24].copy_from_slice(&side(&t.height));
    let crc = builders::crc32(&png[12..29]);
    png[29..33].copy_from_slice(&crc.to_be_bytes());
    png
}

/// The extras: buffers, views, accessors and one mesh's primitives, to be
/// appended after the fuzzed ones (whose counts are given).
fn extras(shape: &Shape, doc: &mut Value) {
    let mut prims = Vec::new();
    if let Some(t) = &shape.texture {
        let mut bytes: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
            .iter()
            .chain([0.0f32, 0.0, 1.0, 0.0, 0.0, 1.0].iter())
            .flat_map(|c| c.to_le_bytes())
            .collect();
        let image = png(t);
        bytes.extend(&image);
        let buffer = push(doc, "buffers", json!({"byteLength": bytes.len(), "uri": data_uri(&bytes)}));
        let views = [(0, 36), (36, 24), (60, image.len())]
            .map(|(o, l)| push(doc, "bufferViews", json!({"buffer": buffer, "byteOffset": o, "byteLength": l})));
        let pos = push(doc, "accessors", json!({"bufferView": views[0], "componentType": 5126,
            "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}));
        let uv = push(doc, "accessors", json!({"bufferView": views[1], "componentType": 5126,
            "count": 3, "type": "VEC2"}));
        let img = push(doc, "images", json!({"bufferView": views[2], "mimeType": "image/png"}));
        let tex = push(doc, "textures", json!({"source": img}));
        let mat = push(doc, "materials", json!({"pbrMetallicRoughness": {"baseColorTexture": {"index": tex}}}));
        prims.push(json!({"attributes": {"POSITION": pos, "TEXCOORD_0": uv}, "material": mat}));
    }
    if let Some(m) = &shape.meshopt {
        let count = m.count.value() % (1 << 22);
        let stream = builders::zero_attribute_stream(count as usize);
        let data = push(doc, "buffers", json!({"byteLength": stream.len(), "uri": data_uri(&stream)}));
        let fallback = push(doc, "buffers", json!({"byteLength": m.length.value(),
            "extensions": {"EXT_meshopt_compression": {"fallback": true}}}));
        let view = push(doc, "bufferViews", json!({"buffer": fallback, "byteLength": m.length.value(),
            "extensions": {"EXT_meshopt_compression": {"buffer": data, "byteOffset": 0,
                "byteLength": stream.len(), "byteStride": m.stride, "count": count, "mode": "ATTRIBUTES"}}}));
        let pos = push(doc, "accessors", json!({"bufferView": view, "componentType": 5126,
            "count": count, "type": "VEC3", "min": [0, 0, 0], "max": [0, 0, 0]}));
        prims.push(json!({"attributes": {"POSITION": pos}}));
        doc["extensionsUsed"] = json!(["EXT_meshopt_compression"]);
    }
    if !prims.is_empty() {
        let mesh = push(doc, "meshes", json!({"primitives": prims}));
        let node = push(doc, "nodes", json!({"mesh": mesh}));
        doc["scenes"][0]["nodes"].as_array_mut().unwrap().push(json!(node));
    }
}

/// Appends `item` to the document's array `key`; its index.
fn push(doc: &mut Value, key: &str, item: Value) -> usize {
    if !doc[key].is_array() {
        doc[key] = json!([]);
    }
    let list = doc[key].as_array_mut().unwrap();
    list.push(item);
    list.len() - 1
}

/// A camera the limits accept gives finite matrices and a cost that is a
/// number, and the ray-cast's count returns.
fn check_camera(scene: &mut phong_lab::scene::Scene, c: &CameraShape) {
    use phong_lab::scene::{Camera, limits};
    let camera = Camera {
        eye: c.eye.into(),
        target: c.target.into(),
        fov_y_deg: c.fov,
        near: c.near,
        far: c.far,
    };
    if limits::camera(&camera).is_err() {
        return;
    }
    scene.camera = camera;
    assert!(camera.view_from_world().is_finite(), "{camera:?}");
    assert!(camera.clip_from_view(4.0 / 3.0).is_finite(), "{camera:?}");
    let cost = phong_lab::render::cost::frame_cost(scene, 64, 48);
    assert!(cost.total().is_finite(), "{camera:?}: {cost:?}");
    let _ = phong_lab::reference::raycast::ray_tests(scene, 64, 48);
}

fn pick(i: u8, n: usize) -> usize {
    if n == 0 { i as usize } else { i as usize % (n + 1) }
}

fn accessor(a: &Accessor, views: usize) -> Value {
    const COMPONENTS: [u64; 8] = [5120, 5121, 5122, 5123, 5125, 5126, 5124, 0];
    const KINDS: [&str; 8] = ["SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4", "VEC5"];
    let mut v = json!({
        "componentType": COMPONENTS[a.component as usize % 8],
        "type": KINDS[a.kind as usize % 8],
        "count": a.count.value(),
        "normalized": a.normalized,
        "min": [-1.0, -1.0, -1.0],
        "max": [1.0, 1.0, 1.0],
    });
    if let Some(view) = a.view {
        v["bufferView"] = json!(pick(view, views));
        v["byteOffset"] = json!(a.offset.value() % 4096);
    }
    if let Some(s) = &a.sparse {
        v["sparse"] = json!({
            "count": s.count.value(),
            "indices": {
                "bufferView": pick(s.indices_view, views),
                "componentType": ([5121, 5123, 5125, 5126][s.indices_type as usize % 4]),
            },
            "values": { "bufferView": pick(s.values_view, views) },
        });
    }
    v
}

fn buffers(shape: &Shape) -> Vec<Value> {
    let one = |b: &Buffer| match b.data {
        Some(n) => json!({
            "byteLength": b.length.value(),
            "uri": format!("data:application/octet-stream;base64,{}", "AAAA".repeat(n as usize / 3)),
        }),
        None => json!({ "byteLength": b.length.value() }),
    };
    let mut out: Vec<Value> = shape.buffers.iter().map(one).collect();
    if let Some(first) = out.first().cloned() {
        out.extend(std::iter::repeat_n(first, shape.buffer_copies as usize % 20_001));
    }
    out
}

fn meshes(shape: &Shape, accessors: usize) -> Vec<Value> {
    let primitive = |p: &Primitive| {
        let mut attributes = json!({ "POSITION": pick(p.position, accessors) });
        if let Some(n) = p.normal {
            attributes["NORMAL"] = json!(pick(n, accessors));
        }
        let mut v = json!({ "attributes": attributes });
        if let Some(i) = p.indices {
            v["indices"] = json!(pick(i, accessors));
        }
        if let Some(m) = p.mode {
            v["mode"] = json!(m % 8);
        }
        v
    };
    let mut out: Vec<Value> = shape
        .meshes
        .iter()
        .map(|m| json!({ "primitives": m.iter().map(primitive).collect::<Vec<_>>() }))
        .collect();
    if let Some(first) = shape.meshes.first().and_then(|m| m.first()) {
        let copies = vec![primitive(first); shape.primitive_copies as usize % 4_001];
        out.push(json!({ "primitives": copies }));
    }
    out
}

fn nodes(shape: &Shape, meshes: usize) -> (Vec<Value>, Vec<usize>) {
    let finite = |s: [f32; 3]| s.map(|x| if x.is_finite() { x } else { 1e38 });
    let mut out: Vec<Value> = shape
        .nodes
        .iter()
        .map(|n| {
            let mut v = json!({ "children": n.children.iter().map(|&c| c as usize % (shape.nodes.len() + 2)).collect::<Vec<_>>() });
            if let Some(m) = n.mesh {
                v["mesh"] = json!(pick(m, meshes));
            }
            if let Some(s) = n.scale {
                v["scale"] = json!(finite(s));
            }
            v
        })
        .collect();
    let mut roots: Vec<usize> = shape.roots.iter().map(|&r| r as usize % (out.len() + 2)).collect();
    let chain = shape.chain as usize % (1 << 17);
    if chain > 0 {
        let top = out.len();
        for i in 0..chain {
            let child = if i + 1 < chain { Some(top + i + 1) } else if shape.chain_cycle { Some(top) } else { None };
            out.push(match child {
                Some(c) => json!({ "children": [c] }),
                None => json!({}),
            });
        }
        if let Some(m) = shape.chain_mesh {
            out[top + chain - 1]["mesh"] = json!(pick(m, meshes));
        }
        roots.push(top);
    }
    for _ in 0..shape.instances as usize % 50_001 {
        roots.push(out.len());
        out.push(json!({ "mesh": 0 }));
    }
    (out, roots)
}

fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |v: &mut Vec<u8>, with: u8| {
        while v.len() % 4 != 0 {
            v.push(with);
        }
    };
    let (mut j, mut b) = (json.to_vec(), bin.to_vec());
    pad(&mut j, b' ');
    pad(&mut b, 0);
    let total = 12 + 8 + j.len() + 8 + b.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    out.extend_from_slice(&(b.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&b);
    out
}

fn document(shape: &Shape) -> Vec<u8> {
    let views: Vec<Value> = shape
        .views
        .iter()
        .map(|v| {
            let mut out = json!({
                "buffer": pick(v.buffer, shape.buffers.len()),
                "byteOffset": v.offset.value(),
                "byteLength": v.length.value(),
            });
            if let Some(s) = v.stride {
                out["byteStride"] = json!(s);
            }
            out
        })
        .collect();
    let accessors: Vec<Value> = shape.accessors.iter().map(|a| accessor(a, views.len())).collect();
    let meshes = meshes(shape, accessors.len());
    let (nodes, roots) = nodes(shape, meshes.len());
    let mut doc = json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": roots }],
        "nodes": nodes,
        "meshes": meshes,
        "accessors": accessors,
        "bufferViews": views,
        "buffers": buffers(shape),
    });
    extras(shape, &mut doc);
    glb(&serde_json::to_vec(&doc).unwrap(), &shape.bin)
}

fuzz_target!(|shape: Shape| {
    let loaded = phong_lab::fuzz_gltf_bytes_within(&document(&shape), BUDGET);
    if let (Ok(mut scene), Some(c)) = (loaded, &shape.camera) {
        check_camera(&mut scene, c);
    }
});
