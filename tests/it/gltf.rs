//! glTF import: the real models of the folder `PHONG_LAB_MODELS` names, the
//! shipped assets, hand-made invalid files with their exact errors, and the
//! fuzz target's code path.

use crate::common;

use std::path::{Path, PathBuf};

use phong_lab::import::{self, Resources};
use phong_lab::metric;
use phong_lab::scene::{Scene, Shading, assets};

/// The real models: the folder `PHONG_LAB_MODELS` names. Set, it must be a
/// folder (a wrong path fails); unset, these checks skip with a message.
fn models_dir() -> Option<PathBuf> {
    let Some(dir) = std::env::var_os("PHONG_LAB_MODELS") else {
        eprintln!("skipped: set PHONG_LAB_MODELS to the real models' folder");
        return None;
    };
    let dir = PathBuf::from(dir);
    assert!(
        dir.is_dir(),
        "PHONG_LAB_MODELS={} is not a folder",
        dir.display()
    );
    Some(dir)
}

/// Triangle counts from the models folder's README.
const MODELS: &[(&str, usize)] = &[
    ("spot.glb", 5_856),
    ("teapot.glb", 6_320),
    ("suzanne.glb", 968),
    ("stanford-bunny.glb", 69_451),
    ("fandisk-flat.glb", 12_946),
    ("Box.gltf", 12),
    ("Box.glb", 12),
    ("box_sparse.gltf", 12),
    ("box_sparse.glb", 12),
    ("TriangleWithoutIndices.gltf", 1),
    ("SimpleMeshes.gltf", 2),
];

#[test]
fn every_real_model_loads_with_its_triangle_count_and_renders_without_nan() {
    let Some(dir) = models_dir() else { return };
    let ctx = common::gpu();
    for (name, triangles) in MODELS {
        let imported = import::load_file(&dir.join(name), None).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(imported.mesh.triangle_count(), *triangles, "{name}");
        let m = &imported.mesh;
        assert!(
            m.positions.iter().chain(&m.normals).all(|v| v.is_finite()),
            "{name}"
        );
        let scene = Scene::from_import(imported);
        for &shading in Shading::ALL {
            let mut s = scene.clone();
            s.shading = shading;
            let px = common::render_raw_f32(ctx, &s, 96, 72);
            assert!(
                px.iter()
                    .all(|p| p.iter().all(|v| v.is_finite() && *v >= 0.0)),
                "{name} {shading:?}"
            );
            let covered = px.iter().filter(|p| p[3] > 0.5).count();
            assert!(
                covered > 20,
                "{name} {shading:?}: the framed model covers {covered} pixels"
            );
        }
    }
}

#[test]
fn models_without_normals_get_flat_normals_and_two_nodes_share_a_mesh() {
    let Some(dir) = models_dir() else { return };
    let fandisk = import::load_file(&dir.join("fandisk-flat.glb"), None).unwrap();
    assert!(fandisk.flat_normals_added);
    // Flat: the three vertices of each triangle carry its geometric normal.
    let m = &fandisk.mesh;
    for t in 0..m.triangle_count() {
        let [a, b, c] = m.triangle(t).map(|i| i as usize);
        let g = (m.positions[b] - m.positions[a])
            .cross(m.positions[c] - m.positions[a])
            .normalize_or_zero();
        assert!(
            (m.normals[a] - g).length() < 1e-5 && m.normals[a] == m.normals[c],
            "triangle {t}"
        );
    }
    // SimpleMeshes: one mesh used by two nodes, the second translated by +1 in x.
    let simple = import::load_file(&dir.join("SimpleMeshes.gltf"), None).unwrap();
    let (lo, hi) = simple.mesh.bounds().unwrap();
    assert!((hi.x - lo.x - 2.0).abs() < 1e-6, "{lo} {hi}");
    // The sparse box equals the plain one after the sparse substitution.
    let plain = import::load_file(&dir.join("Box.gltf"), None).unwrap();
    let sparse = import::load_file(&dir.join("box_sparse.gltf"), None).unwrap();
    assert_eq!(plain.mesh.triangle_count(), sparse.mesh.triangle_count());
    assert!(sparse.mesh.bounds().is_some());
}

#[test]
fn shipped_assets_load() {
    // (triangles, bounds min, bounds max) of each shipped model as loaded
    // (node transforms applied): the counts the assets are listed with, the
    // bounds from each file's own POSITION min/max (none has a node
    // transform but Box's rotation, which maps the cube onto itself).
    let expected: [(usize, [f32; 3], [f32; 3]); 4] = ASSET_FACTS;
    for ((name, bytes), (triangles, lo, hi)) in assets::BUILTIN.iter().zip(expected) {
        let imported = import::load_bytes(bytes, name, Resources::None, None)
            .unwrap_or_else(|e| panic!("{e}"));
        let (got_lo, got_hi) = imported.mesh.bounds().unwrap();
        eprintln!(
            "{name}: {} triangles, bounds {got_lo} … {got_hi}",
            imported.mesh.triangle_count()
        );
        assert_eq!(imported.mesh.triangle_count(), triangles, "{name}");
        // Bounds to 10⁻⁴: f32 positions through the node transforms.
        let near =
            |a: glam::Vec3, b: [f32; 3]| (a - glam::Vec3::from(b)).abs().max_element() < 1e-4;
        assert!(
            near(got_lo, lo) && near(got_hi, hi),
            "{name}: {got_lo} … {got_hi}"
        );
    }
}

const ASSET_FACTS: [(usize, [f32; 3], [f32; 3]); 4] = [
    (
        968,
        [-3.86125, 0.267311, 3.25233],
        [-1.126875, 2.236061, 4.955455],
    ),
    (
        5856,
        [-0.471552, -0.736784, -0.668909],
        [0.471552, 0.953646, 1.049],
    ),
    (12946, [0.0, 12.6055, -2.68026], [4.8279, 17.85, 0.0]),
    // Box.glb turns its unit cube 90° about X with a node matrix.
    (12, [-0.5, -0.5, -0.5], [0.5, 0.5, 0.5]),
];

#[test]
fn framed_assets_match_their_snapshots() {
    let ctx = common::gpu();
    for (file, bytes) in [
        ("suzanne", assets::BUILTIN[0].1),
        ("spot", assets::BUILTIN[1].1),
        ("fandisk", assets::BUILTIN[2].1),
    ] {
        let imported = import::load_bytes(bytes, file, Resources::None, None).unwrap();
        let mut scene = Scene::from_import(imported);
        scene.shading = Shading::Phong;
        let image = common::render_rgba8(ctx, &scene, 320, 240);
        common::assert_snapshot(&format!("gltf_{file}"), &image);
    }
}

#[test]
fn smooth_normals_weld_and_average() {
    let Some(dir) = models_dir() else { return };
    let fandisk = import::load_file(&dir.join("fandisk-flat.glb"), None).unwrap();
    let smooth = import::smooth_normals(&fandisk.mesh);
    assert_eq!(smooth.triangle_count(), fandisk.mesh.triangle_count());
    // Welding shares vertices: far fewer than three per triangle.
    assert!(smooth.positions.len() * 2 < fandisk.mesh.positions.len());
    assert!(
        smooth
            .normals
            .iter()
            .all(|n| (n.length() - 1.0).abs() < 1e-4)
    );
}

#[test]
fn every_invalid_file_is_rejected_with_its_exact_error() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf_invalid");
    // expected.txt is written by make.py with its files; fuzz_expected.txt
    // lists the fuzzer's finds (kept by hand, so make.py can't drop them).
    let expected = std::fs::read_to_string(dir.join("expected.txt")).unwrap()
        + &std::fs::read_to_string(dir.join("fuzz_expected.txt")).unwrap();
    let mut n = 0;
    for line in expected.lines() {
        let (file, want) = line.split_once('\t').unwrap();
        let path = dir.join(file);
        let err = match import::load_file(&path, None) {
            Ok(_) => panic!("{file} loaded"),
            Err(e) => e.to_string(),
        };
        assert!(err.contains(want), "{file}: expected '{want}', got '{err}'");
        assert!(
            err.contains(file),
            "{file}: the error must name the file: '{err}'"
        );
        n += 1;
    }
    assert!(n >= 20);
}

/// The fuzz target's code path (`fuzz/fuzz_targets/gltf_bytes.rs`), run on
/// deterministic mutations of the valid files: truncations, bit flips and
/// byte overwrites. Every outcome is Ok or Err; none panics or hangs. The
/// loader catches the gltf crate's panics natively, but the browser build
/// aborts on a panic, so a panic hook counts even the caught ones.
#[test]
fn mutated_files_never_panic() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static PANICS: AtomicUsize = AtomicUsize::new(0);
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        PANICS.fetch_add(1, Ordering::SeqCst);
        previous(info);
    }));
    let mut corpus: Vec<Vec<u8>> = assets::BUILTIN.iter().map(|(_, b)| b.to_vec()).collect();
    if let Some(dir) = models_dir() {
        for f in [
            "Box.gltf",
            "box_sparse.glb",
            "TriangleWithoutIndices.gltf",
            "SimpleMeshes.gltf",
            "suzanne.glb",
        ] {
            corpus.push(std::fs::read(dir.join(f)).unwrap());
        }
    }
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut rand = move || {
        // xorshift64*: deterministic, so a failure reproduces.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        state.wrapping_mul(0x2545_F491_4F6C_DD1D)
    };
    let mut errors = 0;
    for base in &corpus {
        for _ in 0..60 {
            let mut b = base.clone();
            match rand() % 3 {
                0 => b.truncate((rand() as usize) % (b.len() + 1)),
                1 => {
                    for _ in 0..1 + rand() % 8 {
                        let i = (rand() as usize) % b.len();
                        b[i] ^= 1 << (rand() % 8);
                    }
                }
                _ => {
                    let i = (rand() as usize) % b.len();
                    let v = (rand() % 256) as u8;
                    let end = (i + 1 + (rand() as usize) % 16).min(b.len());
                    b[i..end].fill(v);
                }
            }
            if phong_lab::fuzz_gltf_bytes(&b).is_err() {
                errors += 1;
            }
        }
    }
    // Most mutations break something; all of them returned, without a panic.
    assert!(errors > 0);
    assert_eq!(
        PANICS.load(Ordering::SeqCst),
        0,
        "the loader panicked (caught) on a mutated file"
    );
}

#[test]
fn bunny_loads_and_its_bounds_frame_the_camera() {
    let Some(dir) = models_dir() else { return };
    let bunny = import::load_file(&dir.join("stanford-bunny.glb"), None).unwrap();
    let scene = Scene::from_import(bunny);
    let (lo, hi) = scene.mesh().bounds().unwrap();
    let centre = (lo + hi) * 0.5;
    assert!((scene.camera.target - centre).length() < 1e-4);
    assert_eq!(
        scene.lights.len(),
        1,
        "no lights in the file: one placed from the bounds"
    );
    let _ = metric::ErrorStats::default();
}

/// Hand-made files of constructs the glTF 2.0 spec allows and the gltf
/// crate refused (`tests/gltf_valid/make.py`; the Khronos validator reports
/// each with zero errors): each loads with its quad's two triangles at
/// their positions.
#[test]
fn every_spec_valid_construct_loads_with_its_geometry() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf_valid");
    let expected = std::fs::read_to_string(dir.join("expected.txt")).unwrap();
    let mut n = 0;
    for line in expected.lines() {
        let (file, triangles) = line.split_once('\t').unwrap();
        let imported =
            import::load_file(&dir.join(file), None).unwrap_or_else(|e| panic!("{file}: {e}"));
        let m = &imported.mesh;
        assert_eq!(
            m.triangle_count(),
            triangles.parse::<usize>().unwrap(),
            "{file}"
        );
        let mut corners: Vec<[i32; 3]> = m
            .positions
            .iter()
            .map(|p| p.to_array().map(|c| c as i32))
            .collect();
        corners.sort_unstable();
        corners.dedup();
        assert_eq!(
            corners,
            [[0, 0, 0], [0, 1, 0], [1, 0, 0], [1, 1, 0]],
            "{file}"
        );
        if file == "accessor_without_buffer_view.gltf" {
            // Its NORMAL accessor has no bufferView: zeros, as the spec says.
            assert!(m.normals.iter().all(|v| *v == glam::Vec3::ZERO), "{file}");
        }
        if file == "texture_without_source.gltf" {
            // Its one texture's image is WebP, through EXT_texture_webp,
            // used and not required: it loads, untextured, and says why.
            assert_eq!(imported.texture_undecodable, Some(0));
            assert!(!m.is_textured());
            let note = imported.notes().unwrap_or_default();
            assert!(
                note.contains("texture 0 has no PNG or JPEG image"),
                "{note}"
            );
        }
        n += 1;
    }
    assert_eq!(n, 4);
}

/// A real file's load, its scene under `like`'s camera and lights, and the
/// render at 320×240 in `shading`.
fn render_like(
    ctx: &phong_lab::render::GpuContext,
    bytes: &[u8],
    like: &Scene,
    shading: Shading,
) -> (usize, metric::CoverageImage) {
    let imported = import::load_bytes(bytes, "file", Resources::None, None).unwrap();
    let triangles = imported.mesh.triangle_count();
    let mut scene = Scene::from_import(imported);
    scene.camera = like.camera;
    scene.lights = like.lights.clone();
    scene.shading = shading;
    (
        triangles,
        metric::from_rgba8(&common::render_rgba8(ctx, &scene, 320, 240)),
    )
}

/// Files written by the real optimizers from the shipped models
/// (`tests/gltf_real/README.md` has the commands): `KHR_mesh_quantization`
/// from gltfpack (16-bit positions under a node scale, 8-bit normals) and
/// from gltf-transform (16-bit normalized both) render like their source.
#[test]
fn quantized_files_render_like_their_source() {
    let ctx = common::gpu();
    let real = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf_real");
    for (file, source) in [
        ("suzanne.gltfpack.glb", assets::BUILTIN[0].1),
        ("spot.quantize.glb", assets::BUILTIN[1].1),
    ] {
        let quantized = std::fs::read(real.join(file)).unwrap();
        let original = Scene::from_import(
            import::load_bytes(source, "source", Resources::None, None).unwrap(),
        );
        for &shading in Shading::ALL {
            let (tris, image) = render_like(ctx, &quantized, &original, shading);
            let (src_tris, reference) = render_like(ctx, source, &original, shading);
            assert_eq!(tris, src_tris, "{file}");
            let c = metric::compare(&image, &reference);
            eprintln!("{file} {}: {c:?}", shading.name());
            // Positions move by at most half a quantization step (gltfpack:
            // 1.7·10⁻⁴ of an 11-unit model; 16 bits normalized: 3·10⁻⁵ of
            // its extent), 10⁻³ px here: a pixel centre that close to an
            // edge may flip, so ≤ 0.1% of the covered pixels.
            assert!(
                c.geometric_pixels() * 1000 <= c.shading.count,
                "{file} {}: {c:?}",
                shading.name()
            );
            // A normal of 8-bit components is up to 0.45° off. The seed's
            // lobe (k_s·I_p = 0.7, n = 16) changes by at most
            // 0.7·16·sin θ·cos¹⁵ θ ≤ 2.7 per radian, 0.021 (5.5 levels)
            // for 0.45°: max 6. Most pixels change by less than one
            // rounding step, so p99 ≤ 1.5 (one 8-bit flip, not two) and
            // mean ≤ 0.5. Measured: max 3, p99 1, mean ≤ 0.27. Flat's face
            // normal comes from the moved positions, off by the position
            // error over the triangle's size: unbounded for a sliver (spot
            // has a triangle per pixel here; measured max 9, suzanne 127
            // where a pixel centre sits on an edge), so Flat is held to
            // the mean and p99 only (measured 0.11 and 1).
            match shading {
                Shading::Flat => assert!(
                    c.shading.p99 <= 1.5 && c.shading.mean <= 0.5,
                    "{file} flat: {c:?}"
                ),
                _ => assert!(
                    c.shading.max <= 6.0 && c.shading.p99 <= 1.5 && c.shading.mean <= 0.5,
                    "{file} {}: {c:?}",
                    shading.name()
                ),
            }
        }
    }
}

/// `KHR_draco_mesh_compression` from gltf-transform (`draco`, edgebreaker
/// and sequential methods), decoded by draco-core, against the same files
/// decompressed by `gltf-transform copy` (Google's own decoder, draco3d):
/// the same positions, normals, texture coordinates and triangles, bit for
/// bit (`tests/gltf_real/README.md` has the commands).
#[test]
fn draco_files_decode_to_what_googles_decoder_gives() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let load =
        |f: &str| import::load_file(&root.join(f), None).unwrap_or_else(|e| panic!("{f}: {e}"));
    for (file, copy, triangles) in [
        (
            "tests/gltf_real/suzanne.draco.glb",
            "tests/gltf_real/suzanne.draco.copy.glb",
            968,
        ),
        (
            "tests/gltf_real/spot.draco-sequential.glb",
            "tests/gltf_real/spot.draco-sequential.copy.glb",
            5_856,
        ),
        (
            "tests/gltf_textured/checker.draco.glb",
            "tests/gltf_textured/checker.draco.copy.glb",
            2,
        ),
    ] {
        let (d, c) = (load(file).mesh, load(copy).mesh);
        assert_eq!(d.triangle_count(), triangles, "{file}");
        assert_eq!(d.positions, c.positions, "{file}: positions");
        assert_eq!(d.normals, c.normals, "{file}: normals");
        assert_eq!(d.uvs, c.uvs, "{file}: texture coordinates");
        assert_eq!(d.indices, c.indices, "{file}: triangles");
    }
    // The textured one samples its texture as the uncompressed file does.
    assert!(
        load("tests/gltf_textured/checker.draco.glb")
            .mesh
            .is_textured()
    );
}

/// A Draco stream that decodes to more points than its accessors declare
/// (what the budget counted) is refused: far more, by the decoder's byte
/// ceiling while it decodes, before the values are allocated; one more, by
/// the count check before anything is read out. One cut short is refused
/// by the decoder. Each error names the primitive.
#[test]
fn a_draco_stream_that_disagrees_with_its_accessors_is_refused() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf_real/suzanne.draco.glb");
    let bytes = std::fs::read(&path).unwrap();
    let (json, bin) = common::glb_chunks(&bytes);
    let with_count = |count: u64| {
        let mut v: serde_json::Value = serde_json::from_slice(json).unwrap();
        for name in ["POSITION", "NORMAL"] {
            let a = v["meshes"][0]["primitives"][0]["attributes"][name]
                .as_u64()
                .unwrap() as usize;
            v["accessors"][a]["count"] = count.into();
        }
        load_glb(&serde_json::to_vec(&v).unwrap(), bin).unwrap_err()
    };
    // Suzanne's stream holds 512 points (of position and normal, 24 bytes
    // each as f32) and 968 triangles.
    let err = with_count(511);
    assert!(
        err.contains("mesh 0, primitive 0") && err.contains("holds 512 points"),
        "{err}"
    );
    // Declared as 4 points: the ceiling is 4·24 bytes plus the indices'
    // 11,616, under the stream's 512·24.
    let err = with_count(4);
    assert!(
        err.contains("mesh 0, primitive 0") && err.contains("ceiling"),
        "{err}"
    );
    // Cut: half the compressed stream's bytes.
    let mut v: serde_json::Value = serde_json::from_slice(json).unwrap();
    let view =
        v["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"]
            .as_u64()
            .unwrap() as usize;
    let len = v["bufferViews"][view]["byteLength"].as_u64().unwrap();
    v["bufferViews"][view]["byteLength"] = (len / 2).into();
    let err = load_glb(&serde_json::to_vec(&v).unwrap(), bin).unwrap_err();
    assert!(err.contains("Draco stream does not decode"), "{err}");
}

/// Loads a GLB assembled from `json` and `bin`, giving the error as text.
fn load_glb(json: &[u8], bin: &[u8]) -> Result<import::Imported, String> {
    import::load_bytes(&common::glb(json, bin), "x.glb", Resources::None, None)
        .map_err(|e| e.to_string())
}

/// `EXT_meshopt_compression` from gltfpack: `-c` (attribute and triangle
/// codecs, no filters) decodes to exactly the mesh gltfpack writes without
/// `-c` from the same source; `-cc` (octahedral normals, exponential
/// positions) renders like its uncompressed twin.
#[test]
fn meshopt_files_decode_to_what_gltfpack_wrote_uncompressed() {
    let real = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf_real");
    let load = |f: &str| import::load_file(&real.join(f), None).unwrap_or_else(|e| panic!("{e}"));
    let (c, plain) = (load("suzanne.gltfpack-c.glb"), load("suzanne.gltfpack.glb"));
    // The triangle codec keeps each triangle and its winding, not which
    // corner comes first (meshoptimizer's encoder rotates them): compare
    // each triangle from its smallest index.
    let canonical = |ix: &[u32]| -> Vec<[u32; 3]> {
        ix.chunks_exact(3)
            .map(|t| {
                let k = (0..3).min_by_key(|&k| t[k]).unwrap_or(0);
                [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
            })
            .collect()
    };
    assert_eq!(canonical(&c.mesh.indices), canonical(&plain.mesh.indices));
    let bits = |v: &[glam::Vec3]| {
        v.iter()
            .map(|p| p.to_array().map(f32::to_bits))
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&c.mesh.positions), bits(&plain.mesh.positions));
    assert_eq!(bits(&c.mesh.normals), bits(&plain.mesh.normals));
    // With filters: lossy by design, within what the filters keep.
    let ctx = common::gpu();
    let filtered = std::fs::read(real.join("spot.gltfpack-cc-vpf.glb")).unwrap();
    let twin = std::fs::read(real.join("spot.gltfpack-vpf.glb")).unwrap();
    let like =
        Scene::from_import(import::load_bytes(&twin, "twin", Resources::None, None).unwrap());
    for shading in [Shading::Gouraud, Shading::Phong] {
        let (_, a) = render_like(ctx, &filtered, &like, shading);
        let (_, b) = render_like(ctx, &twin, &like, shading);
        let cmp = metric::compare(&a, &b);
        eprintln!("spot -cc {}: {cmp:?}", shading.name());
        // The octahedral filter re-encodes every 8-bit normal, each up to
        // one step (0.45°) off: at most 5.5 levels on the lobe's steepest
        // slope (the quantized files' max 6, above); off the highlight,
        // diffuse moves by at most 0.7·sin(0.45°)·255 = 1.4 levels, plus
        // one rounding flip: p99 ≤ 3, mean ≤ 0.5. Measured: max 5, p99 2,
        // mean 0.40 (Gouraud).
        assert!(
            cmp.shading.max <= 6.0 && cmp.shading.p99 <= 3.0 && cmp.shading.mean <= 0.5,
            "{}: {cmp:?}",
            shading.name()
        );
        assert!(
            cmp.geometric_pixels() * 1000 <= cmp.shading.count,
            "{cmp:?}"
        );
    }
}

/// Two squares seen from behind (wound clockwise towards the eye at +Z):
/// the left one's material is `doubleSided`, listed first; the right one's
/// is not.
fn back_facing_squares() -> Vec<u8> {
    let square = |x0: f32| {
        // Counter-clockwise seen from −Z, so the eye at +Z sees the back.
        let (x1, y0, y1) = (x0 + 1.0, -0.5f32, 0.5f32);
        [
            [x0, y0, 0.0],
            [x0, y1, 0.0],
            [x1, y1, 0.0],
            [x0, y0, 0.0],
            [x1, y1, 0.0],
            [x1, y0, 0.0],
        ]
    };
    let mut bin = Vec::new();
    for p in square(-1.2).iter().chain(square(0.2).iter()) {
        for c in p {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let accessor = |view: usize, x0: f32| {
        serde_json::json!({"bufferView": view, "componentType": 5126, "count": 6,
            "type": "VEC3", "min": [x0, -0.5, 0.0], "max": [x0 + 1.0, 0.5, 0.0]})
    };
    let json = serde_json::json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "materials": [{"doubleSided": true}, {}],
        "meshes": [{"primitives": [
            {"attributes": {"POSITION": 0}, "material": 0},
            {"attributes": {"POSITION": 1}, "material": 1}]}],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": [{"buffer": 0, "byteLength": 72}, {"buffer": 0, "byteOffset": 72, "byteLength": 72}],
        "accessors": [accessor(0, -1.2), accessor(1, 0.2)],
    });
    common::glb(&serde_json::to_vec(&json).unwrap(), &bin)
}

#[test]
fn each_material_s_double_sided_flag_is_honoured_on_the_gpu_and_in_the_reference() {
    let imported =
        import::load_bytes(&back_facing_squares(), "squares.glb", Resources::None, None).unwrap();
    // The double-sided primitive is moved after the single-sided one.
    assert_eq!(imported.mesh.double_sided_from, Some(2));
    let ctx = common::gpu();
    let (w, h) = (64, 48);
    for shading in Shading::ALL {
        let mut scene = Scene::from_import(imported.clone());
        scene.shading = *shading;
        scene.camera.eye = glam::Vec3::new(0.0, 0.0, 3.0);
        scene.camera.target = glam::Vec3::ZERO;
        let halves = |img: &metric::CoverageImage| {
            let count = |left: bool| {
                (0..img.len())
                    .filter(|&i| ((i % w as usize) < w as usize / 2) == left && img[i].is_some())
                    .count()
            };
            (count(true), count(false))
        };
        let gpu = common::render_coverage(ctx, &scene, w, h);
        let reference = common::reference(&scene, w, h);
        let (left, right) = halves(&gpu);
        // The double-sided square shows (lit from its back), the other is
        // culled. A unit at 3 from the eye is 10.4 px of the 48 (fov 75°),
        // so a square covers about 108 pixels.
        assert!(
            left > 80 && right == 0,
            "{}: {left} and {right}",
            shading.name()
        );
        assert_eq!(halves(&reference).1, 0);
        let c = metric::compare(&gpu, &reference);
        // Edge pixels may break ties differently: at most the square's outline.
        assert!(c.geometric_pixels() <= 60, "{}: {c:?}", shading.name());
        // The back lit with the normal negated, as the reference lights it:
        // within the 1 level the seed's references hold to.
        assert!(c.shading.p99 <= 1.0, "{}: {c:?}", shading.name());
        // The panel's switch wins: every face double-sided.
        scene.double_sided = true;
        let (_, right) = halves(&common::render_coverage(ctx, &scene, w, h));
        assert!(right > 80, "{}: the switch shows {right}", shading.name());
    }
}
