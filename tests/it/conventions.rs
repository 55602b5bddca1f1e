//! The engine conventions (`model::conventions`): each switch compiled in
//! only when on, each matching its f64 mirror and an independent
//! expectation, the mistakes measured against the correct model, and the
//! presets that put them together.

use crate::common;
use phong_lab::metric;
use phong_lab::model::conventions::Conventions;
use phong_lab::render::feature_key;
use phong_lab::render::shader::{self, FeatureKey, Program, Specialization};
use phong_lab::scene::{Scene, Shading};

const SIZE: (u32, u32) = (320, 240);

/// Each switch, with the WGSL it alone brings.
fn switches() -> Vec<(&'static str, Conventions, &'static str)> {
    let on = Conventions::default();
    vec![
        (
            "sRGB output",
            Conventions {
                srgb_output: true,
                ..on
            },
            "fn srgb_encode(",
        ),
        (
            "Fresnel",
            Conventions {
                fresnel: true,
                ..on
            },
            "fn fresnel_schlick(",
        ),
        (
            "physical falloff",
            Conventions {
                physical_falloff: Some(0.0),
                ..on
            },
            "fn physical_falloff(",
        ),
        (
            "no renormalization",
            Conventions {
                no_renormalize: true,
                ..on
            },
            "let n = n_in;",
        ),
        (
            "model-matrix normals",
            Conventions {
                model_matrix_normals: true,
                ..on
            },
            "return (frame.view_from_local * vec4<f32>(n, 0.0)).xyz;",
        ),
    ]
}

fn wgsl(scene: &Scene) -> String {
    let key = feature_key(scene, Program::Shaded(scene.shading));
    shader::compose(&key, Specialization::Specialized).unwrap()
}

/// Off, a switch leaves the variant byte for byte the seed's; on, it brings
/// its code (and validates), in every scheme.
#[test]
fn each_switch_is_compiled_in_only_when_on() {
    for &shading in Shading::ALL {
        let mut seed = Scene::seed();
        seed.shading = shading;
        let plain = wgsl(&seed);
        assert_eq!(
            plain,
            shader::compose(
                &FeatureKey::seed(Program::Shaded(shading)),
                Specialization::Specialized
            )
            .unwrap()
        );
        for (name, c, code) in switches() {
            assert!(
                !plain.contains(code),
                "{shading:?}: the seed's variant holds {name}'s code"
            );
            let mut s = seed.clone();
            s.conventions = c;
            let on = wgsl(&s);
            let vertex_only = c.model_matrix_normals;
            if !(vertex_only && shading == Shading::Flat) || on.contains(code) {
                assert!(
                    on.contains(code),
                    "{shading:?}: {name} on but not compiled in"
                );
            }
            shader::validate(&on).unwrap_or_else(|e| panic!("{shading:?} {name}: {e}"));
        }
    }
}

/// Renders `scene` and compares it with the mesh ray-cast's f64 model of
/// the same conventions (the mistakes left out of it).
fn against_f64(scene: &Scene) -> metric::ErrorStats {
    let ctx = common::gpu();
    let image = common::render_coverage(ctx, scene, SIZE.0, SIZE.1);
    metric::compare(&image, &common::reference(scene, SIZE.0, SIZE.1)).shading
}

/// On, each convention matches its f64 mirror as the seed matches the
/// model: p99 within 1 level (the seed's bound, `tests/it/reference.rs`).
#[test]
fn each_convention_matches_its_f64_mirror() {
    for (name, c, _) in switches().into_iter().take(3) {
        let mut s = Scene::seed();
        s.conventions = c;
        if c.physical_falloff.is_some() {
            // 1/d² at the seed's ~25 units: the light made bright enough to see.
            s.lights[0].intensity = 600.0;
        }
        let e = against_f64(&s);
        assert!(
            e.p99 <= 1.0 && e.mean <= 0.5,
            "{name}: mean {} p99 {}",
            e.mean,
            e.p99
        );
    }
    // The cutoff's window too: at 30 units the torus (about 24 from the
    // light) is lit at (1 − 0.8⁴)² ≈ 0.35 of the falloff.
    let mut s = Scene::seed();
    s.conventions.physical_falloff = Some(30.0);
    s.lights[0].intensity = 1500.0;
    let e = against_f64(&s);
    assert!(
        e.p99 <= 1.0 && e.mean <= 0.5,
        "windowed: mean {} p99 {}",
        e.mean,
        e.p99
    );
}

/// The mistakes are measured against the correct model, and show: the
/// seed's unrenormalized normals under Phong, and model-matrix normals
/// under a non-uniform scale.
#[test]
fn the_mistakes_are_measured_against_the_correct_model() {
    let mut s = Scene::seed();
    let correct = against_f64(&s);
    s.conventions.no_renormalize = true;
    let wrong = against_f64(&s);
    assert!(
        wrong.p99 > correct.p99 + 2.0,
        "no renormalization: {} vs {}",
        wrong.p99,
        correct.p99
    );

    let mut squashed = Scene::seed();
    squashed.world_from_local = glam::Mat4::from_scale(glam::Vec3::new(1.0, 0.4, 1.0));
    let correct = against_f64(&squashed);
    squashed.conventions.model_matrix_normals = true;
    let wrong = against_f64(&squashed);
    assert!(
        wrong.p99 > correct.p99 + 2.0,
        "model-matrix normals: {} vs {}",
        wrong.p99,
        correct.p99
    );
}

/// sRGB encoding of a known linear value: I_a·k_a = 0.25 alone is 64 written
/// as it is (63.75 of 255) and 137 encoded (0.537099 of 255 = 136.96): both
/// far from a rounding boundary, where an interpolated tint of 1 − 1 ulp
/// could tip the level.
#[test]
fn srgb_output_encodes_a_known_linear_value() {
    let ctx = common::gpu();
    let mut s = Scene::seed();
    s.view = phong_lab::model::views::TermView::Ambient;
    s.ambient = glam::Vec3::splat(0.25);
    s.material.ka = glam::Vec3::ONE;
    let level = |s: &Scene| {
        let image = common::render_rgba8(ctx, s, SIZE.0, SIZE.1);
        let covered: Vec<_> = image.pixels().filter(|p| p[3] == 255).collect();
        assert!(covered.len() > 1000);
        let mut distinct: Vec<[u8; 4]> = covered.iter().map(|p| p.0).collect();
        distinct.sort();
        distinct.dedup();
        assert!(
            distinct.len() == 1,
            "one flat colour: {:?}",
            &distinct[..distinct.len().min(5)]
        );
        covered[0][0]
    };
    assert_eq!(level(&s), 64);
    s.conventions.srgb_output = true;
    assert_eq!(level(&s), 137);
}

/// The presets in `assets/presets/` load, render, and carry their
/// conventions through a link and back.
#[test]
fn the_presets_load_and_round_trip() {
    for name in phong_lab::scene::presets::PRESETS.iter().map(|p| p.name) {
        let path = format!("{}/assets/presets/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let out = std::env::temp_dir().join(format!(
            "phong-lab-preset-{name}-{}.png",
            std::process::id()
        ));
        let run = common::phong_lab(&["render", "--preset", &path, "--out", out.to_str().unwrap()]);
        assert!(
            run.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        let link = common::phong_lab(&["link", "--preset", &path]);
        let link = String::from_utf8_lossy(&link.stdout).trim().to_string();
        if name == "threejs" {
            for k in ["sp=blinn-threejs", "srgb=1", "fr=1", "pf=0"] {
                assert!(link.contains(k), "{link}");
            }
        }
        if name == "babylon" {
            // Babylon's StandardMaterial is the seed's conventions with the
            // unnormalized Blinn-Phong lobe (docs/conventions.md).
            assert!(
                link.contains("sp=blinn") && !link.contains("sp=blinn-"),
                "{link}"
            );
            for k in ["srgb=", "fr=", "pf="] {
                assert!(!link.contains(k), "{link}");
            }
        }
        let again = common::phong_lab(&["link", "--link", &link]);
        assert_eq!(String::from_utf8_lossy(&again.stdout).trim(), link);
        let _ = std::fs::remove_file(out);
    }
}

/// Fresnel on the GPU, where it matters: k_s = 0.2 (F0 below 1, so F is not
/// 1 everywhere) and the light behind and above the torus, so that L and V
/// are far apart and V·H small at the rims. On, it matches its f64 mirror
/// within the seed's bound; and it changes the image there (by more than 3
/// levels somewhere), so the match is not of two images that ignore it.
#[test]
fn fresnel_matches_its_mirror_where_it_shows() {
    let ctx = common::gpu();
    let mut s = Scene::seed();
    s.material.ks = glam::Vec3::splat(0.2);
    s.lights[0].vector = glam::Vec3::new(0.0, 30.0, -20.0);
    let without = common::render_coverage(ctx, &s, SIZE.0, SIZE.1);
    s.conventions.fresnel = true;
    let e = against_f64(&s);
    assert!(
        e.p99 <= 1.0 && e.mean <= 0.5,
        "Fresnel: mean {} p99 {}",
        e.mean,
        e.p99
    );
    let with = common::render_coverage(ctx, &s, SIZE.0, SIZE.1);
    let changed = metric::compare(&with, &without).shading;
    assert!(
        changed.max > 3.0,
        "Fresnel changes the image by at most {} levels",
        changed.max
    );
}

/// Under sRGB output the probe's 8-bit value is still the pixel written
/// (slot 6 is encoded as the target is).
#[test]
fn the_probe_reads_the_encoded_value_under_srgb_output() {
    let ctx = common::gpu();
    let mut s = Scene::seed();
    s.conventions.srgb_output = true;
    let image = common::render_rgba8(ctx, &s, 640, 480);
    let mut r = phong_lab::render::Renderer::new(&ctx.device);
    let p = phong_lab::bench::probe::probe(ctx, &mut r, &s, (640, 480), (250, 150)).unwrap();
    let px = image.get_pixel(250, 150).0;
    assert_eq!(p.gpu.unwrap().levels, [px[0], px[1], px[2]]);
    let f = p.reference.unwrap().levels;
    assert!(
        (0..3).all(|k| (f[k] as i32 - px[k] as i32).abs() <= 1),
        "{f:?} vs {px:?}"
    );
}
