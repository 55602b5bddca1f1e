//! Hostile files: each class the review found (issue "Hostile files can't
//! hurt") is refused with a named error, or loads within bounded time. The
//! files are written here, into a fresh temporary folder per test.

use crate::common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use base64::Engine as _;
use phong_lab::import::{self, LoadError, Resources};
use serde_json::{Value, json};

/// One triangle's positions (and u16 indices) as a base64 data URI buffer.
fn triangle() -> (Vec<u8>, Value, Value) {
    let mut data = Vec::new();
    for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in p {
            data.extend_from_slice(&c.to_le_bytes());
        }
    }
    let views = json!([{"buffer": 0, "byteOffset": 0, "byteLength": 36}]);
    let accessors = json!([{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
        "min": [0, 0, 0], "max": [1, 1, 0]}]);
    (data, views, accessors)
}

fn data_uri(data: &[u8]) -> String {
    format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(data)
    )
}

/// A one-triangle document; `patch` edits it.
fn document(patch: impl FnOnce(&mut Value)) -> Value {
    let (data, views, accessors) = triangle();
    let mut d = json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"byteLength": data.len(), "uri": data_uri(&data)}],
        "bufferViews": views,
        "accessors": accessors,
    });
    patch(&mut d);
    d
}

fn load(d: &Value) -> Result<import::Imported, LoadError> {
    let bytes = serde_json::to_vec(d).unwrap();
    import::load_bytes(&bytes, "hostile.gltf", Resources::None, None)
}

fn refused(d: &Value, expect: &str) {
    match load(d) {
        Ok(_) => panic!("loaded, but should be refused with '{expect}'"),
        Err(e) => assert!(e.to_string().contains(expect), "{e}\n(expected '{expect}')"),
    }
}

/// A fresh folder under the system's temporary folder.
fn scratch(name: &str) -> std::path::PathBuf {
    common::scratch("hostile", name)
}

#[test]
fn a_huge_sparse_accessor_is_refused_before_anything_is_allocated() {
    // 753 bytes that once asked for 12 TB: no bufferView, count 10¹², sparse.
    let d = document(|d| {
        d["accessors"] = json!([{"componentType": 5126, "count": 1_000_000_000_000u64, "type": "VEC3",
            "min": [0, 0, 0], "max": [1, 1, 0],
            "sparse": {"count": 1, "indices": {"bufferView": 0, "componentType": 5125},
                       "values": {"bufferView": 0}}}]);
    });
    refused(&d, "more than 20000000 triangles");
    // Within the old limits but 7 GB decoded: refused by the budget too.
    let d = document(|d| {
        d["accessors"] = json!([{"componentType": 5126, "count": 60_000_000u64, "type": "VEC3",
            "min": [0, 0, 0], "max": [1, 1, 0],
            "sparse": {"count": 1, "indices": {"bufferView": 0, "componentType": 5125},
                       "values": {"bufferView": 0}}}]);
    });
    refused(&d, "budget");
}

#[test]
fn a_mesh_instanced_many_times_is_budgeted_as_flattened() {
    // One small mesh under 200,000 nodes would flatten to 600,000 vertices:
    // fine. Under 200,000 nodes with a 100,000-vertex accessor it would be
    // 2·10¹⁰ vertices: refused by what flattening produces.
    let d = document(|d| {
        // (The view holds 3 vertices: the budget refuses before any read
        // could find the overrun.)
        d["accessors"][0]["count"] = json!(100_000);
        let n = 200_000;
        d["nodes"] = Value::Array((0..n).map(|_| json!({"mesh": 0})).collect());
        d["scenes"] = json!([{"nodes": (0..n).collect::<Vec<_>>()}]);
    });
    refused(&d, "budget");
}

fn chain(n: usize) -> Value {
    document(|d| {
        let mut nodes: Vec<Value> = (0..n - 1).map(|i| json!({"children": [i + 1]})).collect();
        nodes.push(json!({"mesh": 0}));
        d["nodes"] = Value::Array(nodes);
    })
}

#[test]
fn a_million_node_chain_and_a_million_roots_load_in_linear_time() {
    // Quadratic before: 200,000 nodes took 53 s, a million past any timeout.
    // A debug build on two loaded cores parses a million nodes in a few
    // seconds; 60 s is the generous bound a busy CI machine still meets.
    let bound = Duration::from_secs(60);
    let started = Instant::now();
    let imported = load(&chain(1_000_000)).unwrap();
    let took = started.elapsed();
    eprintln!("10⁶-node chain: {took:?}");
    assert_eq!(imported.mesh.triangle_count(), 1);
    assert!(took < bound, "{took:?}");

    let roots = document(|d| {
        let n = 1_000_000;
        d["nodes"] = Value::Array((0..n).map(|_| json!({})).collect());
        d["nodes"][0] = json!({"mesh": 0});
        d["scenes"] = json!([{"nodes": (0..n).collect::<Vec<_>>()}]);
    });
    let started = Instant::now();
    load(&roots).unwrap();
    eprintln!("10⁶ roots: {:?}", started.elapsed());
    assert!(started.elapsed() < bound);
}

#[test]
fn a_cycle_anywhere_in_a_long_chain_is_still_found() {
    // The last node's child is the first: one ring of 100,000 nodes, each
    // with one parent (so no "two parents" shortcut), and no root at all.
    let mut d = chain(100_000);
    d["nodes"][99_999]["children"] = json!([0]);
    refused(&d, "is its own ancestor");
}

#[test]
fn ten_thousand_buffers_on_one_glb_chunk_share_it() {
    let (mut data, views, accessors) = triangle();
    // A 4 MB chunk: copied once per buffer it would be 40 GB.
    data.resize(4 << 20, 0);
    let n = 10_000;
    let json = json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": (0..n).map(|_| json!({"byteLength": data.len()})).collect::<Vec<_>>(),
        "bufferViews": views,
        "accessors": accessors,
    });
    let glb = common::glb(&serde_json::to_vec(&json).unwrap(), &data);
    let started = Instant::now();
    let imported = import::load_bytes(&glb, "many.glb", Resources::None, None).unwrap();
    assert_eq!(imported.mesh.triangle_count(), 1);
    // Copied once per buffer this was 10,000 copies; shared, it is instant.
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "{:?}",
        started.elapsed()
    );
}

/// Writes `d` as `model.gltf` in `dir`, with buffer 0 at `uri`.
fn write_with_uri(dir: &Path, uri: &str) -> PathBuf {
    let d = document(|d| d["buffers"][0]["uri"] = json!(uri));
    let path = dir.join("model.gltf");
    std::fs::write(&path, serde_json::to_vec(&d).unwrap()).unwrap();
    path
}

#[test]
fn buffer_uris_stay_inside_the_models_folder() {
    let root = scratch("confine");
    let dir = root.join("model");
    std::fs::create_dir_all(&dir).unwrap();
    // A secret beside the folder, whose bytes must never show up.
    let secret = root.join("secret.bin");
    std::fs::write(&secret, b"root:x:0:0:SECRET-BYTES-HERE-0123456789").unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(&secret, dir.join("link.bin")).unwrap();
    let absolute = secret.display().to_string();
    for uri in [
        absolute.as_str(),
        "../secret.bin",
        "%2e%2e/secret.bin",
        "%2E%2E%2Fsecret.bin",
        "sub/../../secret.bin",
        "..\\secret.bin",
        "file:../secret.bin",
        "C:/secret.bin",
        "https://example.com/secret.bin",
        "link.bin",
        "/etc/passwd",
        "/proc/self/environ",
    ] {
        let path = write_with_uri(&dir, uri);
        let err = import::load_file(&path, None).expect_err(uri).to_string();
        assert!(
            err.contains("model's own folder") || err.contains("symlink"),
            "{uri}: {err}"
        );
        assert!(
            !err.contains("SECRET") && !err.contains("1953460082"),
            "{uri} leaked: {err}"
        );
    }
    // A buffer beside the model still loads.
    let (data, _, _) = triangle();
    std::fs::write(dir.join("ok.bin"), &data).unwrap();
    let path = write_with_uri(&dir, "ok.bin");
    assert_eq!(
        import::load_file(&path, None)
            .unwrap()
            .mesh
            .triangle_count(),
        1
    );
}

#[cfg(unix)]
#[test]
fn special_files_are_refused_without_blocking() {
    let dir = scratch("special");
    let fifo = dir.join("pipe.bin");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo");
    let started = Instant::now();
    let path = write_with_uri(&dir, "pipe.bin");
    let err = import::load_file(&path, None).unwrap_err().to_string();
    assert!(err.contains("a FIFO, not a regular file"), "{err}");
    let err = import::load_file(&fifo, None).unwrap_err().to_string();
    assert!(err.contains("a FIFO"), "{err}");
    // /dev/zero reads forever and reports length 0; named through a symlink too.
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.glb")).unwrap();
    for p in [
        Path::new("/dev/zero"),
        &dir.join("zero.glb"),
        Path::new("/dev/urandom"),
    ] {
        let err = import::load_file(p, None).unwrap_err().to_string();
        assert!(
            err.contains("a device, not a regular file"),
            "{}: {err}",
            p.display()
        );
    }
    let err = import::load_file(&dir, None).unwrap_err().to_string();
    assert!(err.contains("a folder"), "{err}");
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "blocked: {:?}",
        started.elapsed()
    );
}

#[test]
fn an_index_of_two_to_the_32_does_not_alias_index_0() {
    let d = document(|d| {
        d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(4_294_967_296u64)
    });
    refused(&d, "larger than any index");
    let d = document(|d| d["nodes"][0]["mesh"] = json!(4_294_967_296u64));
    refused(&d, "\"mesh\" is 4294967296");
}

#[test]
fn legal_non_object_extras_load() {
    for extras in [
        json!(5),
        json!("a note"),
        json!([1, 2]),
        json!(null),
        json!(true),
    ] {
        let d = document(|d| {
            d["extras"] = extras.clone();
            d["nodes"][0]["extras"] = extras.clone();
        });
        load(&d).unwrap_or_else(|e| panic!("extras {extras}: {e}"));
    }
}

#[test]
fn escape_sequences_from_the_file_never_reach_the_terminal_raw() {
    let root = scratch("escape");
    let path = write_with_uri(&root, "\u{1b}[2Jgone\u{7}.bin");
    let err = import::load_file(&path, None).unwrap_err().to_string();
    assert!(!err.contains('\u{1b}') && !err.contains('\u{7}'), "{err:?}");
    assert!(err.contains("\\u{1b}"), "{err}");
}

#[test]
fn a_zero_scale_directional_light_is_dropped_not_blamed_on_a_flag() {
    let d = document(|d| {
        d["extensionsUsed"] = json!(["KHR_lights_punctual"]);
        d["extensions"] = json!({"KHR_lights_punctual": {"lights": [{"type": "directional"}]}});
        d["nodes"] = json!([{"mesh": 0}, {"scale": [0, 0, 0], "extensions": {"KHR_lights_punctual": {"light": 0}}}]);
        d["scenes"] = json!([{"nodes": [0, 1]}]);
    });
    let imported = load(&d).unwrap();
    assert!(imported.lights.is_empty(), "{:?}", imported.lights);
    let scene = phong_lab::scene::Scene::from_import(imported);
    assert!(scene.validate().is_ok(), "{:?}", scene.validate());
}

/// A file of `n` coincident triangles, each covering the whole view.
fn coincident(n: usize) -> Vec<u8> {
    let mut bin = Vec::with_capacity(n * 36);
    for _ in 0..n {
        for p in [[-50.0f32, -50.0, 0.0], [50.0, -50.0, 0.0], [0.0, 50.0, 0.0]] {
            for c in p {
                bin.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    common::positions_glb(&bin, [-50.0, -50.0, 0.0], [50.0, 50.0, 0.0])
}

#[test]
fn a_frame_of_coincident_triangles_is_refused_before_it_is_submitted() {
    use phong_lab::render::cost;
    use phong_lab::scene::Scene;
    // 200,000 screen-sized triangles: 6·10¹⁰ pixels of fill at 640×480,
    // minutes on lavapipe. Refused in well under a second.
    let glb = coincident(200_000);
    let imported = import::load_bytes(&glb, "coincident.glb", Resources::None, None).unwrap();
    let scene = Scene::from_import(imported);
    let area = cost::frame_cost(&scene, 640, 480).total();
    assert!(area > cost::CPU_FRAME_LIMIT, "{area:e}");
    let dir = scratch("coincident");
    let path = dir.join("coincident.glb");
    std::fs::write(&path, &glb).unwrap();
    let started = Instant::now();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_phong-lab"))
        .args(["render", "--scene", path.to_str().unwrap(), "--out"])
        .arg(dir.join("out.png"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("refused before drawing"),
        "{err}"
    );
    // The load and the refusal, on a debug build; the draw would take minutes.
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "{:?}",
        started.elapsed()
    );
}

#[test]
fn ordinary_scenes_cost_far_less_than_the_limit() {
    use phong_lab::render::cost;
    use phong_lab::scene::{ModelChoice, Scene};
    let limit = cost::CPU_FRAME_LIMIT;
    // The seed (800 triangles, every one counted): its cost, back faces
    // and 4 px a triangle included, is a few times the pixels it covers at
    // 640×480 (about 64,000, tests/reference.rs).
    let seed = cost::frame_cost(&Scene::seed(), 640, 480).total();
    assert!((64_000.0..4.0 * 64_000.0).contains(&seed), "{seed}");
    // A fine procedural mesh at the largest bench size: 261,120 triangles,
    // so about 10⁶ of its 3.0·10⁶ are the 4 px a triangle. A 50th of a
    // software rasterizer's limit (under a 5th of a second on lavapipe).
    let big = Scene::with_model(ModelChoice::Sphere { segments: 512 }).unwrap();
    let area = cost::frame_cost(&big, 1920, 1080).total();
    eprintln!("seed at 640×480: {seed:.0} px; 512-segment sphere at 1080p: {area:.3e} px");
    assert!(area < limit / 50.0, "{area:e}");
}

#[test]
fn a_scene_listing_one_root_many_times_is_refused() {
    // Walked once per listing, a root repeated 10⁶ times over a long chain
    // is 10¹² node visits.
    let mut d = chain(1000);
    d["scenes"] = json!([{"nodes": vec![0; 100_000]}]);
    refused(&d, "as a root twice");
}

#[test]
fn one_large_accessor_under_many_instances_is_decoded_once() {
    // 2·10⁶ positions (24 MB decoded), no normals, one triangle's indices,
    // under 100,000 nodes: each instance emits 3 vertices. Decoded per
    // instance, this was 2·10¹¹ vertex reads.
    let d = document(|d| {
        d["accessors"] = json!([
            {"componentType": 5126, "count": 2_000_000, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0],
             "sparse": {"count": 3, "indices": {"bufferView": 1, "componentType": 5125},
                        "values": {"bufferView": 0}}},
            {"bufferView": 1, "componentType": 5125, "count": 3, "type": "SCALAR"},
        ]);
        let mut bin = Vec::new();
        for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
            for c in p {
                bin.extend_from_slice(&c.to_le_bytes());
            }
        }
        for i in 0u32..3 {
            bin.extend_from_slice(&i.to_le_bytes());
        }
        d["buffers"] = json!([{"byteLength": bin.len(), "uri": data_uri(&bin)}]);
        d["bufferViews"] = json!([
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 12},
        ]);
        d["meshes"] = json!([{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}]);
        let n = 100_000;
        d["nodes"] = Value::Array((0..n).map(|_| json!({"mesh": 0})).collect());
        d["scenes"] = json!([{"nodes": (0..n).collect::<Vec<_>>()}]);
    });
    let started = Instant::now();
    let imported = load(&d).unwrap();
    assert_eq!(imported.mesh.triangle_count(), 100_000);
    // Decoded once: a few seconds in a debug build (60 s: a loaded CI machine).
    assert!(
        started.elapsed() < Duration::from_secs(60),
        "{:?}",
        started.elapsed()
    );
}

#[test]
fn a_camera_inside_a_fine_mesh_is_not_refused() {
    use phong_lab::render::cost;
    use phong_lab::scene::{ModelChoice, Scene};
    // Dollied into a 256-segment sphere: half its triangles are behind the
    // eye (nothing to draw), a ring crosses the eye plane.
    let mut s = Scene::with_model(ModelChoice::Sphere { segments: 256 }).unwrap();
    s.camera.eye = glam::Vec3::new(0.0, 0.0, 2.0);
    let area = cost::frame_cost(&s, 1920, 1080).total();
    eprintln!("inside the sphere: {area:.3e} px");
    assert!(area < cost::CPU_FRAME_LIMIT, "{area:e}");
}

#[test]
fn the_frame_cost_is_estimated_again_when_the_view_changes() {
    use phong_lab::render::{GpuContext, OffscreenTarget, RenderError, Renderer};
    use phong_lab::scene::Scene;
    let glb = coincident(200_000);
    let imported = import::load_bytes(&glb, "coincident.glb", Resources::None, None).unwrap();
    let mut scene = Scene::from_import(imported);
    let ctx = GpuContext::headless().unwrap();
    let target =
        OffscreenTarget::new(&ctx.device, 640, 480, wgpu::TextureFormat::Rgba8Unorm).unwrap();
    let mut renderer = Renderer::new(&ctx.device);
    // From far away the triangles cover a few pixels: drawn.
    let framed = scene.camera;
    scene.camera.eye = scene.camera.target + (framed.eye - framed.target) * 1000.0;
    scene.camera.far = 1e6;
    renderer
        .render(&ctx.device, &ctx.queue, &scene, &(&target).into())
        .unwrap();
    // Framed, the same mesh covers the screen 200,000 times: refused, not
    // waved through on the far view's estimate.
    scene.camera = framed;
    let result = renderer.render(&ctx.device, &ctx.queue, &scene, &(&target).into());
    assert!(
        matches!(result, Err(RenderError::TooMuchWork { .. })),
        "{result:?}"
    );
}

/// A `.glb` of `n` small triangles on a grid over the unit square: large in
/// bytes, cheap to rasterize (the whole grid covers about half its square).
#[cfg(target_os = "linux")]
fn grid_of_triangles(n: usize) -> Vec<u8> {
    let k = (n as f64).sqrt().ceil() as usize;
    let d = 1.0 / k as f32;
    let mut bin = Vec::with_capacity(n * 36);
    for i in 0..n {
        let (x, y) = ((i % k) as f32 * d, (i / k) as f32 * d);
        for p in [[x, y, 0.0f32], [x + d, y, 0.0], [x, y + d, 0.0]] {
            for c in p {
                bin.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    // (k - 1)·d + d may round a hair past 1: the bounds leave room.
    common::positions_glb(&bin, [0.0, 0.0, 0.0], [1.0 + d, 1.0 + d, 0.0])
}

/// The 2-million-triangle grid, written once per test into its own folder.
#[cfg(target_os = "linux")]
fn grid_file(name: &str) -> (PathBuf, u64) {
    let glb = grid_of_triangles(2_000_000);
    let imported = import::load_bytes(&glb, "grid.glb", Resources::None, None).unwrap();
    let dir = scratch(name);
    let path = dir.join("grid.glb");
    std::fs::write(&path, &glb).unwrap();
    (path, imported.budgeted_bytes)
}

/// What a load holds is bounded by what its budget counted: the process's
/// peak memory while loading and rendering a 2-million-triangle file, less
/// that of rendering the seed (the device, the driver, the binary), is at
/// most the bytes the loader budgeted.
#[cfg(target_os = "linux")]
#[test]
fn peak_memory_stays_within_what_the_budget_counted() {
    let (path, budgeted) = grid_file("peak");
    let dir = path.parent().unwrap().to_path_buf();
    let out = dir.join("out.png");
    let render = |scene: &str| {
        let args = ["render", "--scene", scene, "--size", "64x64", "--out"];
        let mut args: Vec<&std::ffi::OsStr> = args.iter().map(std::ffi::OsStr::new).collect();
        args.push(out.as_os_str());
        common::run_with_peak(&args, None)
    };
    let (code, err, base) = render("seed");
    assert_eq!(code, 0, "{err}");
    let (code, err, peak) = render(path.to_str().unwrap());
    assert_eq!(code, 0, "{err}");
    let ratio = (peak.saturating_sub(base)) as f64 / budgeted as f64;
    eprintln!(
        "2000000 triangles: budgeted {budgeted} bytes; peak RSS {peak} bytes, the seed's {base}; \
         (peak - seed) / budgeted = {ratio:.2}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    // The budget counts the file's bytes, the decoded attributes, the
    // flattened mesh and two GPU copies (smooth and flat); one render
    // uploads one, but its transient interleaved copy and the mapped staging
    // buffer take the other's place (on lavapipe "GPU" memory is this
    // process's memory). Measured 2026-12-17 on lavapipe, debug build, from
    // a clean probe (common::run_with_peak): 0.97 (864 MB budgeted, 835 MB
    // over the seed's 102 MB peak). The 0.36 once recorded here compared
    // children that inherited this test binary's own high-water mark. The
    // promise is the budget: at most 1× it, plus 64 MiB of allocator and
    // driver slack (a second CPU copy of the flattened mesh is 144 MB).
    let slack = (64u64 << 20) as f64 / budgeted as f64;
    assert!(
        ratio <= 1.0 + slack,
        "peak memory is {ratio:.2}× the budgeted bytes"
    );
}

/// Loading the same file (`bench --load`, no GPU) fits in an address space
/// of the budgeted bytes plus 1 GiB, as `prlimit --as` would set it: an
/// allocation past the budget would abort the process instead.
#[cfg(target_os = "linux")]
#[test]
fn a_load_fits_an_address_space_of_its_budget_plus_a_gibibyte() {
    let (path, budgeted) = grid_file("rlimit");
    let limit = budgeted + (1 << 30);
    let args = ["bench".as_ref(), "--load".as_ref(), path.as_os_str()];
    let (code, err, peak) = common::run_with_peak(&args, Some(limit));
    eprintln!("bench --load under RLIMIT_AS {limit}: exit {code}, peak RSS {peak} bytes");
    let _ = std::fs::remove_dir_all(path.parent().unwrap());
    assert_eq!(
        code, 0,
        "the load did not fit in {limit} bytes of address space: {err}"
    );
}

/// A JSON past 64 MiB is refused by its size before it is parsed (cargo
/// mutants found this cap untested: disabling it passed every test).
#[test]
fn a_json_past_its_cap_is_refused_before_it_is_parsed() {
    let cap = import::MAX_JSON_BYTES;
    let mut text = String::with_capacity(cap + 64);
    text.push_str(r#"{"asset":{"version":"2.0"}"#);
    text.extend(std::iter::repeat_n(' ', cap));
    text.push('}');
    let Err(err) = import::load_bytes(text.as_bytes(), "big.gltf", import::Resources::None, None)
    else {
        panic!("a {} byte JSON loaded", text.len());
    };
    let err = err.to_string();
    // The cap's own message: refused by its length, not by what a parse found.
    assert!(
        err.contains("big.gltf") && err.contains(&format!("more than the {cap} accepted")),
        "{err}"
    );
}

/// A material's base colour reaches the mesh as vertex colours (cargo
/// mutants found that dropping the colour list a load starts with passed
/// every test: no test file had a coloured material).
#[test]
fn a_materials_base_colour_becomes_the_vertex_colour() {
    let d = document(|d| {
        d["materials"] =
            json!([{"pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.25, 0.0, 1.0]}}]);
        d["meshes"][0]["primitives"][0]["material"] = json!(0);
    });
    let imported = load(&d).unwrap_or_else(|e| panic!("{e}"));
    let colors = imported.mesh.colors.expect("the mesh has vertex colours");
    assert_eq!(colors.len(), 3);
    assert!(
        colors.iter().all(|c| *c == glam::Vec3::new(1.0, 0.25, 0.0)),
        "{colors:?}"
    );
}
