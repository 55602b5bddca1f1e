//! Issue 24's importer items, each with a file built here: memory a load
//! holds beyond what its budget counted (the meshopt copy, PNG metadata,
//! external reads, smoothing), a Draco POSITION of the wrong shape, and the
//! glTF features drawn as the spec says or noted (default morph weights,
//! skinned nodes, what is left out).

use crate::builders::{png_with_profile, zero_attribute_stream};
use crate::common;

use std::path::{Path, PathBuf};

use phong_lab::import::{self, Resources};
use serde_json::{Value, json};

/// Every hostile size below: 192 MiB, so that a second copy or an
/// uncounted buffer of it is three times [`SLACK`], and small enough to
/// build and load in a few seconds on two cores.
const HOSTILE: usize = 192 << 20;

/// Peak-memory slack allowed over the seed's render plus the budgeted
/// bytes: allocator and driver variation between two renders of a few
/// triangles at 64×64 (another pipeline variant, the file's JSON and
/// mesh), a guess at a tenth of the seed's own peak and not measured here.
/// A third of [`HOSTILE`], so no uncounted copy of a hostile part fits in it.
const SLACK: u64 = 64 << 20;

/// A fresh folder under the system's temporary folder.
fn scratch(name: &str) -> std::path::PathBuf {
    common::scratch("import", name)
}

fn f32_bytes(values: &[[f32; 3]]) -> Vec<u8> {
    values
        .iter()
        .flatten()
        .flat_map(|c| c.to_le_bytes())
        .collect()
}

/// One triangle in the z = 0 plane.
const TRIANGLE: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

/// `phong-lab render` of `scene` at 64×64 into `dir`.
#[cfg(target_os = "linux")]
fn render(scene: &str, dir: &Path) -> (i32, String, u64) {
    let out = dir.join("out.png");
    let args = ["render", "--scene", scene, "--size", "64x64", "--out"];
    let mut args: Vec<&std::ffi::OsStr> = args.iter().map(std::ffi::OsStr::new).collect();
    args.push(out.as_os_str());
    common::run_with_peak(&args, None)
}

/// Renders the model at `path` (which loads, `budgeted` bytes counted) and
/// the seed, and checks that the model's peak stays within the seed's plus
/// what was budgeted plus [`SLACK`].
#[cfg(target_os = "linux")]
fn assert_peak_within_budget(path: &Path, budgeted: u64, what: &str) {
    let dir = path.parent().unwrap();
    let (code, err, seed) = render("seed", dir);
    assert_eq!(code, 0, "{err}");
    let (code, err, peak) = render(path.to_str().unwrap(), dir);
    assert_eq!(code, 0, "{what}: {err}");
    eprintln!("{what}: peak {peak} bytes; the seed's {seed}, budgeted {budgeted}");
    let _ = std::fs::remove_dir_all(dir);
    assert!(
        peak <= seed + budgeted + SLACK,
        "{what}: peak RSS {peak} bytes, over the seed's {seed} + {budgeted} budgeted + {SLACK} slack"
    );
}

/// A GLB of one triangle (buffer view 0) whose JSON `patch` edits, with
/// `extra` appended to the binary chunk after the triangle's 36 bytes.
fn triangle_glb(extra: &[u8], patch: impl FnOnce(&mut Value)) -> Vec<u8> {
    let mut bin = f32_bytes(&TRIANGLE);
    bin.extend_from_slice(extra);
    let mut json = json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"byteLength": bin.len().next_multiple_of(4)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
            "min": [0, 0, 0], "max": [1, 1, 0]}],
    });
    patch(&mut json);
    common::glb(&serde_json::to_vec(&json).unwrap(), &bin)
}

/// Writes `bytes` as `name` in a fresh folder and loads it in-process.
fn written(name: &str, file: &str, bytes: &[u8]) -> (PathBuf, import::Imported) {
    let path = scratch(name).join(file);
    std::fs::write(&path, bytes).unwrap();
    let imported = import::load_file(&path, None).unwrap_or_else(|e| panic!("{e}"));
    (path, imported)
}

#[cfg(target_os = "linux")]
#[test]
fn a_meshopt_buffer_is_held_once_as_the_budget_counts_it() {
    // Item 7: a placeholder of HOSTILE bytes decoded from zero blocks was
    // copied into a second buffer while the first lived: twice the budget.
    let count = HOSTILE / 4;
    let stream = zero_attribute_stream(count);
    let glb = triangle_glb(&stream, |j| {
        j["extensionsUsed"] = json!(["EXT_meshopt_compression"]);
        push(
            &mut j["buffers"],
            json!({"byteLength": HOSTILE,
            "extensions": {"EXT_meshopt_compression": {"fallback": true}}}),
        );
        push(
            &mut j["bufferViews"],
            json!({"buffer": 1, "byteLength": HOSTILE,
            "extensions": {"EXT_meshopt_compression": {"buffer": 0, "byteOffset": 36,
                "byteLength": stream.len(), "byteStride": 4, "count": count,
                "mode": "ATTRIBUTES"}}}),
        );
    });
    let (path, imported) = written("meshopt", "zeros.glb", &glb);
    let budgeted = imported.budgeted_bytes;
    assert!(budgeted >= HOSTILE as u64, "{budgeted}");
    drop(imported);
    assert_peak_within_budget(&path, budgeted, "meshopt placeholder");
}

/// Appends `item` to the JSON array `list`.
fn push(list: &mut Value, item: Value) {
    list.as_array_mut().expect("a JSON array").push(item);
}

/// A GLB of one textured triangle whose base-colour image is `png`.
fn textured_glb(png: &[u8]) -> Vec<u8> {
    let uvs: Vec<u8> = [0.0f32, 0.0, 1.0, 0.0, 0.0, 1.0]
        .iter()
        .flat_map(|c| c.to_le_bytes())
        .collect();
    let mut extra = uvs;
    extra.extend_from_slice(png);
    triangle_glb(&extra, |j| {
        push(
            &mut j["bufferViews"],
            json!({"buffer": 0, "byteOffset": 36, "byteLength": 24}),
        );
        push(
            &mut j["bufferViews"],
            json!({"buffer": 0, "byteOffset": 60, "byteLength": png.len()}),
        );
        push(
            &mut j["accessors"],
            json!({"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}),
        );
        j["images"] = json!([{"bufferView": 2, "mimeType": "image/png"}]);
        j["textures"] = json!([{"source": 0}]);
        j["materials"] = json!([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]);
        j["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = json!(1);
        j["meshes"][0]["primitives"][0]["material"] = json!(0);
    })
}

#[cfg(target_os = "linux")]
#[test]
fn a_png_profile_is_never_inflated_past_the_decoders_margin() {
    // Item 6: a 1×1 PNG whose iCCP profile inflates to HOSTILE bytes (its
    // compressed form is 1.3 MB): the decoder was given the whole budget,
    // and the load charged only the pixel. Now the decoder may hold the
    // header's pixels plus DECODER_MARGIN, which the load counts.
    let png = png_with_profile(HOSTILE / 258);
    let (path, imported) = written("iccp", "profile.glb", &textured_glb(&png));
    assert!(imported.mesh.is_textured(), "the texture was dropped");
    let budgeted = imported.budgeted_bytes;
    assert!(
        budgeted >= phong_lab::scene::texture::DECODER_MARGIN,
        "{budgeted}"
    );
    // What the budget counts stays far under the profile.
    assert!(budgeted < (HOSTILE / 8) as u64, "{budgeted}");
    drop(imported);
    assert_peak_within_budget(&path, budgeted, "iCCP profile");
}

#[cfg(target_os = "linux")]
#[test]
fn buffers_naming_one_big_file_read_only_what_they_declare() {
    // Item 8: thirty buffers of byteLength 1 name one HOSTILE-byte file;
    // it was read whole (and copied). Now once, up to the 1 byte declared.
    let dir = scratch("external");
    let big = std::fs::File::create(dir.join("big.bin")).unwrap();
    // Sparse: no disk written, and read back as zeros.
    big.set_len(HOSTILE as u64).unwrap();
    let data = f32_bytes(&TRIANGLE);
    std::fs::write(dir.join("tri.bin"), &data).unwrap();
    let mut buffers = vec![json!({"byteLength": 36, "uri": "tri.bin"})];
    buffers.extend((0..30).map(|_| json!({"byteLength": 1, "uri": "big.bin"})));
    let json = json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": buffers,
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
            "min": [0, 0, 0], "max": [1, 1, 0]}],
    });
    let path = dir.join("model.gltf");
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    let imported = import::load_file(&path, None).unwrap_or_else(|e| panic!("{e}"));
    // The triangle's 36 bytes and big.bin's 1, then the mesh: far under
    // the file's size (it was counted whole before).
    assert!(
        imported.budgeted_bytes < 1 << 20,
        "{}",
        imported.budgeted_bytes
    );
    let budgeted = imported.budgeted_bytes;
    drop(imported);
    assert_peak_within_budget(&path, budgeted, "30 buffers on one big file");
}

#[test]
fn smoothing_counts_against_the_load_budget() {
    // Item 5: smoothing's tables and new mesh are counted (smooth_cost)
    // against the budget the load was counted against, and refused past it.
    let glb = triangle_glb(&[], |_| {});
    let within = |limit| import::load_bytes_within(&glb, "tri.glb", Resources::None, None, limit);
    let full = within(u64::MAX).unwrap();
    let cost = import::smooth_cost(&full.mesh);
    assert!(cost > 0);
    let mut tight = within(full.budgeted_bytes + cost - 1).unwrap();
    let err = tight.smooth().unwrap_err().to_string();
    assert!(
        err.contains("tri.glb") && err.contains("smoothing") && err.contains("budget"),
        "{err}"
    );
    assert!(!tight.source.smoothed, "refused, yet marked smoothed");
    let mut enough = within(full.budgeted_bytes + cost).unwrap();
    enough.smooth().unwrap();
    assert_eq!(enough.budgeted_bytes, full.budgeted_bytes + cost);
    assert!(enough.source.smoothed);
}

#[test]
fn a_draco_position_of_two_components_is_refused() {
    // Item 14: the checker's Draco stream holds POSITION (id 0, 3
    // components) and TEXCOORD_0 (id 2, 2 components). POSITION mapped to
    // id 2 was read with z = 0; its accessor is VEC3, so it is refused.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf_textured/checker.draco.glb");
    let bytes = std::fs::read(path).unwrap();
    let (json, bin) = common::glb_chunks(&bytes);
    let mut v: Value = serde_json::from_slice(json).unwrap();
    v["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]["POSITION"] =
        json!(2);
    let glb = common::glb(&serde_json::to_vec(&v).unwrap(), bin);
    let err = import::load_bytes(&glb, "flat.glb", Resources::None, None)
        .map(|i| i.mesh.positions)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("flat.glb")
            && err.contains(
                "POSITION is Draco attribute 2 of 2 component(s), but its accessor has 3"
            ),
        "{err}"
    );
}

/// Khronos' SimpleMorph in small: a triangle and two position targets,
/// each moving one vertex by +1 in z.
fn simple_morph(patch: impl FnOnce(&mut Value)) -> import::Imported {
    let mut bin = f32_bytes(&TRIANGLE);
    bin.extend(f32_bytes(&[
        [0.0, 0.0, 1.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
    ]));
    bin.extend(f32_bytes(&[
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, 0.0],
    ]));
    let accessor = |view: usize, max: [f32; 3]| {
        json!({"bufferView": view, "componentType": 5126, "count": 3, "type": "VEC3",
            "min": [0, 0, 0], "max": max})
    };
    let mut json = json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0},
            "targets": [{"POSITION": 1}, {"POSITION": 2}]}], "weights": [0.5, 0.5]}],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": (0..3).map(|i| json!({"buffer": 0, "byteOffset": 36 * i, "byteLength": 36}))
            .collect::<Vec<_>>(),
        "accessors": [accessor(0, [1.0, 1.0, 0.0]), accessor(1, [0.0, 0.0, 1.0]),
            accessor(2, [0.0, 0.0, 1.0])],
    });
    patch(&mut json);
    let glb = common::glb(&serde_json::to_vec(&json).unwrap(), &bin);
    import::load_bytes(&glb, "morph.glb", Resources::None, None).unwrap_or_else(|e| panic!("{e}"))
}

/// The z of each drawn vertex (a file without normals emits its
/// triangle's three vertices in order).
fn zs(imported: &import::Imported) -> Vec<f32> {
    imported.mesh.positions.iter().map(|p| p.z).collect()
}

#[test]
fn default_morph_weights_shape_the_mesh_and_a_nodes_own_weights_win() {
    // glTF 2.0 §3.7.2.2: the unanimated shape is base + Σ wᵢ·targetᵢ with
    // the mesh's weights, [0.5, 0.5] here: vertices 0 and 1 rise to 0.5.
    let half = simple_morph(|_| {});
    assert_eq!(zs(&half), [0.5, 0.5, 0.0]);
    // A node's own weights override the mesh's.
    let m = simple_morph(|j| j["nodes"][0]["weights"] = json!([1.0, 0.0]));
    assert_eq!(zs(&m), [1.0, 0.0, 0.0]);
    // The budget counts the targets and the morphed copy: more than the
    // same file with both weights 0 (nothing morphed, nothing read).
    let flat = simple_morph(|j| j["meshes"][0]["weights"] = json!([0.0, 0.0]));
    assert_eq!(zs(&flat), [0.0, 0.0, 0.0]);
    // Two weighted target accessors of 3 × 12 bytes, and one 3-vertex copy
    // of 12 a vertex; with the node's [1, 0], one target.
    assert_eq!(half.budgeted_bytes, flat.budgeted_bytes + 2 * 36 + 36);
    assert_eq!(m.budgeted_bytes, flat.budgeted_bytes + 36 + 36);
    let note = half.notes().unwrap_or_default();
    assert!(note.contains("1 primitive(s) with morph targets"), "{note}");
}

#[test]
fn a_skinned_meshs_node_transform_is_ignored_and_noted() {
    // glTF 2.0 §3.7.3: only the joints' transforms apply to a skinned
    // mesh, never its node's. phong-lab draws the bind pose: the positions
    // as given, not moved by the node's translation of 10 in x.
    let glb = triangle_glb(&[], |j| {
        j["nodes"] = json!([{"mesh": 0, "skin": 0, "translation": [10, 0, 0]}, {}]);
        j["scenes"] = json!([{"nodes": [0, 1]}]);
        j["skins"] = json!([{"joints": [1]}]);
    });
    let m = import::load_bytes(&glb, "skin.glb", Resources::None, None).unwrap();
    let xs: Vec<f32> = m.mesh.positions.iter().map(|p| p.x).collect();
    assert_eq!(xs, [0.0, 1.0, 0.0]);
    let note = m.notes().unwrap_or_default();
    assert!(note.contains("bind pose"), "{note}");
}

#[test]
fn animations_cameras_skins_and_morph_targets_left_out_are_noted() {
    let glb = triangle_glb(&[], |j| {
        j["animations"] =
            json!([{"channels": [], "samplers": []}, {"channels": [], "samplers": []}]);
        j["cameras"] = json!([{"type": "perspective", "perspective": {"yfov": 1.0, "znear": 0.1}}]);
    });
    let m = import::load_bytes(&glb, "left-out.glb", Resources::None, None).unwrap();
    let note = m.notes().unwrap_or_default();
    assert!(note.contains("2 animation(s) are not played"), "{note}");
    assert!(
        note.contains("1 camera(s) of the file are not used"),
        "{note}"
    );
    assert_eq!(m.left_out.skinned, 0);
    assert_eq!(m.left_out.morphed, 0);
    // A plain file says nothing of them.
    let plain =
        import::load_bytes(&triangle_glb(&[], |_| {}), "t.glb", Resources::None, None).unwrap();
    let note = plain.notes().unwrap_or_default();
    assert!(
        !note.contains("animation") && !note.contains("camera"),
        "{note}"
    );
}

#[test]
fn default_morph_weights_move_the_normals_too() {
    // One target displacing vertex 0's normal by +X, at mesh weight 0.5:
    // the normal becomes (0.5, 0, 1), made unit on load as every file normal is.
    let mut bin = f32_bytes(&TRIANGLE);
    bin.extend(f32_bytes(&[[0.0, 0.0, 1.0]; 3]));
    bin.extend(f32_bytes(&[
        [1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
    ]));
    let json = json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1},
            "targets": [{"NORMAL": 2}]}], "weights": [0.5]}],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": (0..3).map(|i| json!({"buffer": 0, "byteOffset": 36 * i, "byteLength": 36}))
            .collect::<Vec<_>>(),
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC3"},
        ],
    });
    let glb = common::glb(&serde_json::to_vec(&json).unwrap(), &bin);
    let m = import::load_bytes(&glb, "normals.glb", Resources::None, None).unwrap();
    let n = m.mesh.normals[0];
    // 1e-6: f32 rounding of a normalize.
    assert!(
        (n - glam::Vec3::new(0.5, 0.0, 1.0).normalize()).length() < 1e-6,
        "{n}"
    );
    assert_eq!(m.mesh.normals[1], glam::Vec3::Z);
}
