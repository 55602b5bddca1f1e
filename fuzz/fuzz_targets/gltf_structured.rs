//! A structure-aware target: the fuzzer's bytes choose a glTF document's
//! shape (huge and zero counts, sparse accessors without a view, node chains,
//! cycles, one mesh under many nodes, many buffers on one GLB chunk, one
//! accessor shared by many primitives, odd strides and offsets), which is
//! written as a GLB and loaded under a small budget. The load must return Ok
//! or Err, never panic, hang (libFuzzer's `-timeout`) or allocate past what
//! the budget allows (`-malloc_limit_mb`, see `docs/gltf.md#fuzzing`).
#![no_main]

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
    let doc = json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": roots }],
        "nodes": nodes,
        "meshes": meshes,
        "accessors": accessors,
        "bufferViews": views,
        "buffers": buffers(shape),
    });
    glb(&serde_json::to_vec(&doc).unwrap(), &shape.bin)
}

fuzz_target!(|shape: Shape| {
    let _ = phong_lab::fuzz_gltf_bytes_within(&document(&shape), BUDGET);
});
