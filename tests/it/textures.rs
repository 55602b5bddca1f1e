//! Base-colour textures (issue 13): a known pattern lands where its UVs
//! say, in every scheme, through PNG and JPEG and `KHR_texture_transform`;
//! the texel multiplies k_a and k_d but not k_s; "file colours" off leaves
//! no texture in the shader; UV seams survive "smooth normals".
//!
//! The models are `tests/gltf_textured/*.glb` (`make.mjs` there): a 2 × 2
//! quad facing the camera whose 4 × 4 cells have the sRGB colour
//! (30 + 64·col, 30 + 64·row, 100).

use crate::common;

use std::path::Path;

use glam::Vec3;
use phong_lab::import::{self, Resources};
use phong_lab::model::Terms;
use phong_lab::render::key::feature_key;
use phong_lab::render::shader::{self, Program, Specialization};
use phong_lab::scene::{Light, Scene, Shading};

fn load(name: &str) -> import::Imported {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/gltf_textured")
        .join(name);
    import::load_file(&path, None).unwrap_or_else(|e| panic!("{e}"))
}

/// How the quad is lit so that each pixel is the texel, decoded to linear
/// light and written unencoded: by ambient light alone (I_a = k_a = 1), or
/// by diffuse light alone, a directional light along the view with I_p = 1
/// and k_d = 1, so N·L = 1 on the whole quad (the texel must multiply k_d
/// too, Gouraud included).
#[derive(Clone, Copy, Debug)]
enum Lit {
    Ambient,
    Diffuse,
}

/// The quad seen square on, lit as `lit` says.
fn lit_scene(name: &str, lit: Lit) -> Scene {
    let mut s = Scene::from_import(load(name));
    s.camera.eye = Vec3::new(0.0, 0.0, 1.6);
    s.camera.target = Vec3::ZERO;
    match lit {
        Lit::Ambient => {
            s.ambient = Vec3::ONE;
            s.terms = Terms {
                ambient: true,
                diffuse: false,
                specular: false,
            };
        }
        Lit::Diffuse => {
            s.lights = vec![Light::directional(Vec3::Z, Vec3::ONE)];
            s.terms = Terms {
                ambient: false,
                diffuse: true,
                specular: false,
            };
        }
    }
    s
}

fn ambient_scene(name: &str) -> Scene {
    lit_scene(name, Lit::Ambient)
}

/// The sRGB decoding of one 8-bit value, written out here (IEC 61966-2-1)
/// rather than taken from the crate, times 255.
fn linear_level(c: u8) -> f64 {
    let c = c as f64 / 255.0;
    255.0
        * if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
}

/// The pattern's cell (col, row), in linear levels.
fn expected(col: u32, row: u32) -> [f64; 3] {
    [30 + 64 * col, 30 + 64 * row, 100].map(|c| linear_level(c as u8))
}

/// The rendered colour at the centre of each square of an n × n grid over
/// the quad, found from the covered pixels' bounding box: (i, j) is the
/// square at column i from the left and row j from the top of the screen.
fn grid_centres(img: &image::RgbaImage, n: u32) -> Vec<((u32, u32), [u8; 3])> {
    let covered: Vec<(u32, u32)> = img
        .enumerate_pixels()
        .filter(|(_, _, p)| p[3] > 0)
        .map(|(x, y, _)| (x, y))
        .collect();
    let (x0, x1) = (
        covered.iter().map(|p| p.0).min(),
        covered.iter().map(|p| p.0).max(),
    );
    let (y0, y1) = (
        covered.iter().map(|p| p.1).min(),
        covered.iter().map(|p| p.1).max(),
    );
    let (Some(x0), Some(x1), Some(y0), Some(y1)) = (x0, x1, y0, y1) else {
        panic!("nothing was drawn");
    };
    let at = |lo: u32, hi: u32, k: u32| lo + ((hi - lo + 1) * (2 * k + 1)) / (2 * n);
    let mut out = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let p = img.get_pixel(at(x0, x1, i), at(y0, y1, j));
            out.push(((i, j), [p[0], p[1], p[2]]));
        }
    }
    out
}

/// Checks every cell against `texel_of(i, j)` within `tolerance` levels,
/// in every scheme, under both lightings, at `side` × `side` pixels.
fn check_at(name: &str, side: u32, texel_of: impl Fn(u32, u32) -> (u32, u32), tolerance: f64) {
    check_grid(name, (side, 4), texel_of, tolerance);
}

/// [`check_at`] on an n × n grid of the quad (`grid` = (side, n)).
fn check_grid(
    name: &str,
    (side, n): (u32, u32),
    texel_of: impl Fn(u32, u32) -> (u32, u32),
    tolerance: f64,
) {
    let ctx = common::gpu();
    for lit in [Lit::Ambient, Lit::Diffuse] {
        for &shading in Shading::ALL {
            let mut s = lit_scene(name, lit);
            s.shading = shading;
            let img = common::render_rgba8(ctx, &s, side, side);
            for ((i, j), got) in grid_centres(&img, n) {
                let (col, row) = texel_of(i, j);
                let want = expected(col, row);
                for c in 0..3 {
                    assert!(
                        (got[c] as f64 - want[c]).abs() <= tolerance,
                        "{name}, {lit:?}, {shading:?}, {side} px: cell ({i}, {j}) is {got:?}, texel ({col}, {row}) is {want:?}"
                    );
                }
            }
        }
    }
}

fn check(name: &str, texel_of: impl Fn(u32, u32) -> (u32, u32), tolerance: f64) {
    check_at(name, 160, texel_of, tolerance);
}

#[test]
fn each_cell_of_a_png_pattern_lands_where_its_uvs_say_in_every_scheme() {
    // UV (0, 0) is the quad's top-left corner: screen cell (i, j) is texel
    // (i, j). Tolerance: the exact value rounded once to 8 bits (0.5), plus
    // the GPU's own sRGB decoding, which Vulkan allows to differ from the
    // exact curve by under a level: 1.
    check("checker.glb", |i, j| (i, j), 1.0);
}

#[test]
fn a_jpeg_pattern_lands_where_its_uvs_say_within_the_codecs_error() {
    // 16 × 16-pixel flat cells at quality 100 without chroma subsampling:
    // the decoder's error at a cell centre is about a level in sRGB, which
    // the decoding's slope (under 2 linear levels per sRGB level below 222)
    // makes 2, plus the 1 above: 3.
    check("checker_jpeg.glb", |i, j| (i, j), 3.0);
}

#[test]
fn the_texture_transform_moves_the_pattern_as_the_extensions_example_says() {
    // offset (0, 1), rotation π/2, scale 0.5: cell (i, j)'s centre,
    // u = (i + ½)/4 and v = (j + ½)/4, samples u' = v/2 and v' = 1 − u/2,
    // the texel (⌊4u'⌋, ⌊4v'⌋) = (j div 2, 3 − i div 2): the lower-left
    // quadrant of the image, rotated clockwise.
    check("checker_transform.glb", |i, j| (j / 2, 3 - i / 2), 1.0);
}

#[test]
fn repeat_and_mirrored_repeat_wrap_as_the_sampler_says() {
    // Coordinates scaled by 2 run over [0, 2]; u repeats, v mirrors. On an
    // 8 × 8 grid of the quad (one texel per square), square (a, b) samples
    // u' = (a + ½)/4 and v' = (b + ½)/4: u' wraps to frac(u'), texel
    // column a mod 4; v' mirrors past 1 to 2 − v', texel row b below 4 and
    // 7 − b from 4 on.
    let texel = |a: u32, b: u32| (a % 4, if b < 4 { b } else { 7 - b });
    check_grid("checker_repeat.glb", (160, 8), texel, 1.0);
}

#[test]
fn a_minified_texture_samples_its_mip_chain() {
    // The 64-texel JPEG on a quad of about 19 pixels: the GPU reads mip
    // levels 1 and 2 (level of detail log2(64 / 19) ≈ 1.75), where each
    // cell is 8 and 4 texels of the mean of its colour. A wrong level
    // upload (zeros, a shifted level) shows at every cell. Tolerance: the
    // 3 above, plus one rounding of the level's mean to 8 bits in sRGB
    // (about 2 linear levels at the slope's top): 5.
    check_at("checker_jpeg.glb", 24, |i, j| (i, j), 5.0);
}

#[test]
fn one_texture_per_model_the_others_show_their_base_colour() {
    // Three quads: the pattern (texture 0), an untextured 0.5 grey, and a
    // second texture (solid red) under a white base colour.
    let imported = load("three_materials.glb");
    assert_eq!(imported.textures_ignored, 1);
    assert!(
        imported
            .notes()
            .unwrap_or_default()
            .contains("1 primitive(s) use another")
    );
    let mut s = Scene::from_import(imported);
    s.ambient = Vec3::ONE;
    s.terms = Terms {
        ambient: true,
        diffuse: false,
        specular: false,
    };
    s.camera.eye = Vec3::new(0.0, 0.0, 3.2);
    s.camera.target = Vec3::ZERO;
    let img = common::render_rgba8(common::gpu(), &s, 300, 120);
    // The middle of each quad's centre row of cells, found along the image's middle row.
    let row: Vec<(u32, [u8; 3])> = (0..img.width())
        .map(|x| (x, img.get_pixel(x, 60)))
        .filter(|(_, p)| p[3] > 0)
        .map(|(x, p)| (x, [p[0], p[1], p[2]]))
        .collect();
    let (x0, x1) = (row[0].0, row[row.len() - 1].0);
    let third = (x1 - x0) / 3;
    let at = |x: u32| img.get_pixel(x, 60);
    // Left: a cell of the pattern (column 1, row 1 or 2: its red is 94).
    let left = at(x0 + third * 3 / 8);
    assert!(
        (left[0] as f64 - linear_level(94)).abs() <= 1.0,
        "left {left:?}"
    );
    // Middle: base colour 0.5, no texture: 127.5 ± 0.5 rounded.
    let middle = at(x0 + third * 3 / 2);
    assert!(
        middle.0[..3].iter().all(|&c| (127..=128).contains(&c)),
        "middle {middle:?}"
    );
    // Right: white, neither image (the pattern's red is under 222, the
    // solid texture's green 40).
    let right = at(x1 - third / 2);
    assert!(right.0[..3].iter().all(|&c| c == 255), "right {right:?}");
}

#[test]
fn file_colours_off_leaves_the_texture_out_of_the_shader_and_the_image() {
    let mut s = ambient_scene("checker.glb");
    let program = Program::Shaded(Shading::Phong);
    let textured = shader::compose(&feature_key(&s, program), Specialization::Specialized).unwrap();
    assert!(feature_key(&s, program).textured);
    assert!(textured.contains("textureSample("));
    s.vertex_colors = false;
    let key = feature_key(&s, program);
    assert!(!key.textured);
    let plain = shader::compose(&key, Specialization::Specialized).unwrap();
    assert!(!plain.contains("textureSample(") && !plain.contains("texture_2d"));
    // And the image is k_a alone: the seed's k_a is replaced by 1 for files,
    // so every covered pixel is white.
    let img = common::render_rgba8(common::gpu(), &s, 64, 64);
    assert!(
        img.pixels()
            .filter(|p| p[3] > 0)
            .all(|p| p[0] == 255 && p[1] == 255 && p[2] == 255)
    );
}

#[test]
fn the_texel_multiplies_ambient_and_diffuse_but_not_the_highlight() {
    // k_a = 0, k_d = 0: only the specular term is left, and it must not
    // depend on the texel, so the image equals the same scene untextured,
    // in every scheme (Gouraud interpolates the two parts apart for this).
    let ctx = common::gpu();
    for &shading in Shading::ALL {
        let mut s = Scene::from_import(load("checker.glb"));
        s.shading = shading;
        s.material.ka = Vec3::ZERO;
        s.material.kd = Vec3::ZERO;
        // The light at the eye, n = 1: even Gouraud's corner vertices get a
        // highlight (R·V ≈ 0.57 there).
        s.material.shininess = 1.0;
        s.lights[0].vector = s.camera.eye;
        let textured = common::render_rgba8(ctx, &s, 96, 96);
        assert!(
            textured.pixels().any(|p| p[0] > 40),
            "{shading:?}: the highlight shows"
        );
        s.vertex_colors = false;
        let plain = common::render_rgba8(ctx, &s, 96, 96);
        assert_eq!(textured, plain, "{shading:?}");
    }
}

#[test]
fn smooth_normals_keep_a_uv_seam_and_share_its_normal() {
    // Two triangles meeting along an edge whose vertices have different
    // texture coordinates on each side (a seam): welding must keep the four
    // seam vertices apart, and give each pair at one position one normal.
    let mut imported = load("checker.glb");
    let m = &mut imported.mesh;
    // Split the shared edge (vertices 1 and 2) into a seam.
    let (p1, p2) = (m.positions[1], m.positions[2]);
    m.positions.extend([p1, p2]);
    m.normals.extend([Vec3::Z, Vec3::Z]);
    if let Some(c) = &mut m.colors {
        c.extend([Vec3::ONE, Vec3::ONE]);
    }
    if let Some(uv) = &mut m.uvs {
        uv.extend([Vec3::new(0.9, 0.0, 1.0), Vec3::new(0.0, 0.9, 1.0)]);
    }
    m.indices[3..6].copy_from_slice(&[4, 5, 3]);
    // Fold the second triangle out of the plane, so its normal differs from
    // the first's: only a normal summed over both sides of the seam is the
    // same at vertices 1 and 4.
    m.positions[3].z = 1.0;
    let before = m.positions.len();
    imported.smooth().unwrap();
    let m = &imported.mesh;
    assert_eq!(
        m.positions.len(),
        before,
        "no vertex of the seam is welded away"
    );
    assert!(m.is_textured());
    for (a, b) in [(1, 4), (2, 5)] {
        assert_eq!(m.positions[a], m.positions[b]);
        assert_eq!(m.normals[a], m.normals[b], "one normal at one position");
        // And it is the mean of both triangles' normals, not one side's.
        assert!(
            m.normals[a].z < 0.99 && m.normals[a].z > 0.5,
            "{}",
            m.normals[a]
        );
    }
    // Without texture coordinates the same mesh welds to four vertices.
    let mut untextured = m.clone();
    untextured.uvs = None;
    assert_eq!(import::smooth_normals(&untextured).positions.len(), 4);
}

#[test]
fn a_texture_s_decoded_size_counts_against_the_load_budget() {
    let bytes = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf_textured/checker_jpeg.glb"),
    )
    .unwrap();
    let within = |limit| import::load_bytes_within(&bytes, "x.glb", Resources::None, None, limit);
    let full = within(u64::MAX).unwrap();
    // 64 × 64: the decoder's buffer and its RGBA8 copy, up to 12 bytes a
    // pixel, plus the mip chain's 4 · (64² + 32² + … + 1²) = 21,844 bytes,
    // twice (the CPU's copy and the GPU's).
    let texture_cost = 64 * 64 * 12 + 2 * 21_844;
    assert!(
        within(full.budgeted_bytes).is_ok(),
        "the budget it counted is enough"
    );
    for limit in [full.budgeted_bytes - 1, full.budgeted_bytes - texture_cost] {
        let err = within(limit).unwrap_err().to_string();
        // The texture is counted last, and the decoder names what it needed.
        assert!(
            err.contains("texture 0, image 0")
                && err.contains(&format!("needs {texture_cost} bytes")),
            "{err}"
        );
    }
}

#[test]
fn a_decompression_bomb_is_refused_from_its_header() {
    // checker.glb with its image replaced by a PNG whose header claims
    // 60000 × 60000 texels (14.4 GB as RGBA) over a few bytes of data: the
    // loader refuses it by name before decoding anything.
    let bytes = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf_textured/checker.glb"),
    )
    .unwrap();
    let (json, bin) = common::glb_chunks(&bytes);
    let mut json: serde_json::Value = serde_json::from_slice(json).unwrap();
    let mut bin = bin.to_vec();
    let view = json["images"][0]["bufferView"].as_u64().unwrap() as usize;
    let offset = json["bufferViews"][view]["byteOffset"].as_u64().unwrap() as usize;
    bin.truncate(offset);
    bin.extend(png_claiming(60_000, 60_000));
    json["bufferViews"][view]["byteLength"] = (bin.len() - offset).into();
    json["buffers"][0]["byteLength"] = bin.len().next_multiple_of(4).into();
    let glb = common::glb(&serde_json::to_vec(&json).unwrap(), &bin);
    let err = import::load_bytes(&glb, "bomb.glb", Resources::None, None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("bomb.glb")
            && err.contains("texture 0, image 0")
            && err.contains("60000×60000, larger than the 8192×8192 accepted"),
        "{err}"
    );
}

#[test]
fn images_too_large_or_over_budget_are_refused_before_decoding() {
    use phong_lab::scene::texture::{Sampling, TextureError, decode, decode_cost};
    // The decoder itself (the GLB path is above): a header claiming
    // 60000 × 60000 is refused from the header, nothing decoded; one of
    // 4096 × 4096 over a 1 MiB budget names what it needed and what was
    // left; a GIF is not a format phong-lab decodes.
    assert_eq!(
        decode(&png_claiming(60_000, 60_000), Sampling::default(), u64::MAX),
        Err(TextureError::TooLarge {
            width: 60_000,
            height: 60_000
        })
    );
    match decode(&png_claiming(4096, 4096), Sampling::default(), 1 << 20) {
        Err(TextureError::Budget { needed, left }) => {
            assert_eq!(left, 1 << 20);
            assert_eq!(needed, decode_cost(4096, 4096));
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        decode(b"GIF89a......", Sampling::default(), u64::MAX),
        Err(TextureError::Format(_))
    ));
}

/// A PNG signature, an IHDR chunk claiming `width` × `height` RGBA texels
/// and an empty IDAT, CRCs included.
fn png_claiming(width: u32, height: u32) -> Vec<u8> {
    use crate::builders::crc32;
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(width.to_be_bytes());
    ihdr.extend(height.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    for chunk in [ihdr, b"IDAT".to_vec(), b"IEND".to_vec()] {
        out.extend((chunk.len() as u32 - 4).to_be_bytes());
        out.extend(&chunk);
        out.extend(crc32(&chunk).to_be_bytes());
    }
    out
}
