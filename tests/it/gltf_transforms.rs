//! glTF node transforms under test: a UV sphere under a translated parent
//! and a child with a rotation and a non-uniform scale, with and without a
//! mirror. Each file renders like the same sphere with the transform baked
//! into its vertices (worked out here in f64), and like the f64 model on the
//! transformed mesh. A winding flip switched off, or the normal matrix
//! replaced by the model matrix, fails these.

use crate::common;

use base64::Engine as _;
use glam::{DMat3, DMat4, DQuat, DVec3};
use phong_lab::import::{self, Resources};
use phong_lab::metric::{self, compare};
use phong_lab::scene::{Mesh, Scene, Shading};
use serde_json::json;

const W: u32 = 320;
const H: u32 = 240;

/// A glTF of `mesh` (positions, normals, u32 indices) under `nodes`, the
/// last of which holds the mesh.
fn gltf(mesh: &Mesh, nodes: serde_json::Value) -> Vec<u8> {
    let mut bin = Vec::new();
    for v in mesh.positions.iter().chain(&mesh.normals) {
        for c in v.to_array() {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    for i in &mesh.indices {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    let n = mesh.positions.len();
    let (lo, hi) = mesh.bounds().unwrap();
    let doc = json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": nodes,
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
        "buffers": [{"byteLength": bin.len(), "uri": format!("data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&bin))}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 12 * n},
            {"buffer": 0, "byteOffset": 12 * n, "byteLength": 12 * n},
            {"buffer": 0, "byteOffset": 24 * n, "byteLength": 4 * mesh.indices.len()},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3",
             "min": lo.to_array(), "max": hi.to_array()},
            {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5125, "count": mesh.indices.len(), "type": "SCALAR"},
        ],
    });
    serde_json::to_vec(&doc).unwrap()
}

/// `mesh` with `m` applied in f64: positions by `m`, normals by its inverse
/// transpose then made unit, winding flipped where `m` mirrors.
fn baked(mesh: &Mesh, m: DMat4) -> Mesh {
    let m3 = DMat3::from_mat4(m);
    let normal = m3.inverse().transpose();
    let mut out = mesh.clone();
    out.positions = mesh
        .positions
        .iter()
        .map(|p| m.transform_point3(p.as_dvec3()).as_vec3())
        .collect();
    out.normals = mesh
        .normals
        .iter()
        .map(|n| (normal * n.as_dvec3()).normalize().as_vec3())
        .collect();
    if m3.determinant() < 0.0 {
        for t in out.indices.chunks_exact_mut(3) {
            t.swap(1, 2);
        }
    }
    out
}

fn scene_of(bytes: &[u8], name: &str) -> Scene {
    let imported = import::load_bytes(bytes, name, Resources::None, None).unwrap();
    Scene::from_import(imported)
}

fn check(mirror: bool) {
    let ctx = common::gpu();
    let sphere = Mesh::uv_sphere(1.0, 48, 24);
    let parent = DMat4::from_translation(DVec3::new(3.0, -1.0, 0.5));
    let rotation = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
    let scale = DVec3::new(if mirror { -2.0 } else { 2.0 }, 1.0, 0.5);
    let child = DMat4::from_scale_rotation_translation(scale, rotation, DVec3::ZERO);
    let nodes = json!([
        {"translation": [3.0, -1.0, 0.5], "children": [1]},
        {"rotation": rotation.to_array(), "scale": scale.to_array(), "mesh": 0},
    ]);
    let node_scaled = scene_of(&gltf(&sphere, nodes), "node-scaled.gltf");
    let flat_nodes = json!([{"mesh": 0}]);
    let baked_file = gltf(&baked(&sphere, parent * child), flat_nodes);
    let baked_in = scene_of(&baked_file, "baked.gltf");
    for &shading in Shading::ALL {
        let (mut a, mut b) = (node_scaled.clone(), baked_in.clone());
        a.shading = shading;
        b.shading = shading;
        let what = format!("{} mirror={mirror}", shading.name());
        let ia = metric::from_rgba8(&common::render_rgba8(ctx, &a, W, H));
        let ib = metric::from_rgba8(&common::render_rgba8(ctx, &b, W, H));
        let c = compare(&ia, &ib);
        eprintln!("{what}: node vs baked {:?}", c);
        assert!(
            c.shading.count > 5_000,
            "{what}: the sphere is in view: {c:?}"
        );
        // The two meshes' f32 vertices differ by rounding (the loader
        // transforms in f32, the bake in f64): a pixel centre within that of
        // an edge may change face or coverage. Elsewhere: 1 level, the two
        // images' own UNORM rounding.
        assert!(
            c.geometric_pixels() * 200 < c.shading.count,
            "{what}: {c:?}"
        );
        if shading != Shading::Flat {
            assert!(c.shading.max <= 1.0, "{what}: {c:?}");
        } else {
            assert!(c.shading.p99 <= 1.0, "{what}: {c:?}");
        }
        // And the f64 model on the transformed mesh (the seed's bounds).
        let reference = common::reference(&a, W, H);
        let r = compare(&ia, &reference);
        eprintln!("{what}: vs f64 {:?}", r);
        assert!(
            r.shading.mean <= 0.6 && r.shading.p99 <= 1.0,
            "{what}: {r:?}"
        );
    }
    // Front faces, outward normals: the side facing the light is the lit one.
    let ia = metric::from_rgba8(&common::render_rgba8(ctx, &node_scaled, W, H));
    let brightest = ia
        .iter()
        .flatten()
        .map(|c| c.max_element())
        .fold(0.0, f64::max);
    assert!(
        brightest > 0.9,
        "mirror={mirror}: the lit side faces the light ({brightest})"
    );
}

#[test]
fn a_non_uniform_scale_under_a_translated_parent_renders_as_baked() {
    check(false);
}

#[test]
fn a_mirroring_node_renders_front_faces_as_baked() {
    check(true);
}
