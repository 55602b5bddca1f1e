//! The hard cases (`phong_lab::scene::hard_cases`), each rendered in every
//! scheme into an `Rgba32Float` target with the model's raw, unclamped
//! intensities, checked for NaN, Inf and negative values, compared with the
//! f64 reference, and held to its one-line expectation.

use crate::common;

use glam::{DVec3, Vec3};
use phong_lab::metric::{self, CoverageImage, compare};
use phong_lab::model::{Lobe, NormalHandling};
use phong_lab::reference::{analytic, raycast};
use phong_lab::render::GpuContext;
use phong_lab::scene::hard_cases::{self, HardCase};
use phong_lab::scene::{Scene, Shading, Surface};

const W: u32 = 256;
const H: u32 = 192;

/// f32 arithmetic against f64: the model's intensities agree to about 1e-6
/// relative for ordinary exponents; 1e-3 absolute is a quarter of an 8-bit
/// level and leaves room for pow's error at n = 16 (a few ulps of exp2/log2).
const RAW_TOLERANCE: f64 = 1e-3;

/// For values that should be exact: perspective-correct interpolation of a
/// constant varying multiplies and divides by 1/w, which on lavapipe moves
/// it by up to ~6e-6 (measured: 0.25500116 for 0.25500003); 1e-5 is that
/// with a margin, and still 400× below one 8-bit level.
const EXACT_TOLERANCE: f64 = 1e-5;

fn case(name: &str) -> HardCase {
    hard_cases::all()
        .into_iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no case {name}"))
}

fn raw(ctx: &GpuContext, scene: &Scene) -> CoverageImage {
    let pixels = common::render_raw_f32(ctx, scene, W, H);
    // The float check: every value written must be finite and not negative.
    for (i, p) in pixels.iter().enumerate() {
        assert!(
            p.iter().all(|v| v.is_finite()),
            "pixel {i} is not finite: {p:?}"
        );
        assert!(p.iter().all(|v| *v >= 0.0), "pixel {i} is negative: {p:?}");
    }
    metric::from_rgba32f(&pixels)
}

fn reference(scene: &Scene) -> CoverageImage {
    raycast::cast(scene, W, H).unwrap().intensities(
        scene.shading,
        &scene.reference_material(),
        &scene.reference_lighting(),
        NormalHandling::Renormalize,
    )
}

fn covered(img: &CoverageImage) -> usize {
    img.iter().filter(|p| p.is_some()).count()
}

/// p99 of |GPU − reference| over pixels both cover, in intensity units.
fn p99_error(gpu: &CoverageImage, reference: &CoverageImage) -> f64 {
    // compare() works in levels (×255); convert back.
    compare(gpu, reference).shading.p99 / 255.0
}

/// Runs `f` on the case's scene in each scheme, after the universal checks
/// (no NaN, Inf or negative value, something drawn).
fn each_scheme(name: &str, mut f: impl FnMut(Shading, &Scene, &CoverageImage)) {
    let c = case(name);
    let ctx = common::gpu();
    for &shading in Shading::ALL {
        let mut scene = (c.build)().unwrap();
        scene.shading = shading;
        let img = raw(ctx, &scene);
        assert!(
            covered(&img) > 0,
            "{name} ({}): nothing drawn",
            shading.name()
        );
        f(shading, &scene, &img);
    }
}

/// The case's scene in each scheme under each specular model: the
/// reference comparison holds for Phong's R·V and Blinn-Phong's N·H alike.
fn assert_matches_reference(name: &str, tolerance: f64) {
    let ctx = common::gpu();
    for &specular in Lobe::ALL {
        for &shading in Shading::ALL {
            let mut scene = (case(name).build)().unwrap();
            scene.shading = shading;
            scene.material.specular = specular;
            let img = raw(ctx, &scene);
            assert!(
                covered(&img) > 0,
                "{name} ({}): nothing drawn",
                shading.name()
            );
            let e = p99_error(&img, &reference(&scene));
            let what = format!("{name} ({}, {})", shading.name(), specular.name());
            eprintln!("{what}: p99 {e:.2e}");
            assert!(
                e <= tolerance,
                "{what}: p99 error {e:.2e} > {tolerance:.0e}"
            );
        }
    }
}

fn assert_all_ambient(name: &str, schemes: &[Shading]) {
    each_scheme(name, |shading, scene, img| {
        if !schemes.contains(&shading) {
            return;
        }
        let ambient = (scene.ambient * scene.material.ka).as_dvec3();
        for p in img.iter().flatten() {
            // Exactly I_a·k_a, up to interpolation's rounding.
            assert!(
                (*p - ambient).abs().max_element() < EXACT_TOLERANCE,
                "{name} ({}): {p} vs {ambient}",
                shading.name()
            );
        }
    });
}

#[test]
fn every_case_in_every_scheme_is_finite_and_non_negative() {
    let ctx = common::gpu();
    for c in hard_cases::all() {
        for (shading, specular) in Shading::ALL
            .iter()
            .copied()
            .flat_map(|s| Lobe::ALL.iter().map(move |&m| (s, m)))
        {
            let mut scene = (c.build)().unwrap();
            scene.shading = shading;
            scene.material.specular = specular;
            // raw() asserts finiteness and sign of every pixel.
            let img = raw(ctx, &scene);
            assert!(
                covered(&img) > 0,
                "{} ({}, {}): nothing drawn",
                c.name,
                shading.name(),
                specular.name()
            );
        }
        assert!(!c.expect.is_empty());
    }
}

#[test]
fn shininess_0_gives_full_specular_where_lit_and_facing() {
    each_scheme("shininess 0", |shading, scene, img| {
        let mut spec_only = scene.clone();
        spec_only.terms.ambient = false;
        spec_only.terms.diffuse = false;
        let ctx = common::gpu();
        let s = raw(ctx, &spec_only);
        let full = (scene.lights[0].radiance() * scene.material.ks).x as f64;
        let values: Vec<f64> = s.iter().flatten().map(|c| c.x).collect();
        let at_full = values
            .iter()
            .filter(|v| (**v - full).abs() < EXACT_TOLERANCE)
            .count();
        let at_zero = values.iter().filter(|v| v.abs() < EXACT_TOLERANCE).count();
        // Specular is all or nothing at n = 0 per evaluation. Gouraud blends
        // vertex values across triangles that straddle N·L = 0 or R·V = 0, so
        // it is held to the reference alone.
        assert!(
            at_full > values.len() / 4,
            "{}: {at_full} of {}",
            shading.name(),
            values.len()
        );
        if shading != Shading::Gouraud {
            assert!(
                (at_full + at_zero) as f64 >= 0.99 * values.len() as f64,
                "{}",
                shading.name()
            );
        }
        assert!(p99_error(img, &reference(scene)) <= RAW_TOLERANCE);
    });
}

#[test]
fn shininess_1_matches_the_reference() {
    assert_matches_reference("shininess 1", RAW_TOLERANCE);
}

#[test]
fn shininess_10000_matches_the_reference() {
    // pow(x, 1e4) = exp2(1e4·log2 x): an error of one ulp in x near 1
    // (6e-8) becomes 1e4·6e-8 = 6e-4 relative, and the f32 dot product
    // feeding it carries a few ulps more: up to ~4e-3 relative, times
    // k_s·I_p = 0.7, about 3e-3 absolute. Bound: 5e-3 (1.3 levels).
    assert_matches_reference("shininess 10000", 5e-3);
}

#[test]
fn r_dot_v_above_1_never_exceeds_the_peak() {
    each_scheme("R·V rounds above 1", |shading, scene, img| {
        let m = &scene.material;
        let l = scene.lights[0].radiance();
        // The brightest any point can be: ambient + diffuse at N·L = 1 + full specular.
        let peak = (scene.ambient * m.ka + l * (m.kd + m.ks)).as_dvec3();
        for p in img.iter().flatten() {
            assert!(
                p.x <= peak.x + 1e-5 && p.z <= peak.z + 1e-5,
                "{}: {p} > {peak}",
                shading.name()
            );
        }
        // The highlight is not lost to the guard: the brightest pixel is as
        // bright as the reference's at the same pixel centres (the 5e-3 of
        // the n = 1e4 case).
        let brightest = |img: &CoverageImage| img.iter().flatten().map(|p| p.x).fold(0.0, f64::max);
        let (gpu, reference) = (brightest(img), brightest(&reference(scene)));
        assert!(
            gpu >= reference - 5e-3,
            "{}: brightest {gpu} vs {reference}",
            shading.name()
        );
    });
}

#[test]
fn light_behind_gives_ambient_only() {
    assert_all_ambient("light behind", Shading::ALL);
}

#[test]
fn back_faces_get_no_diffuse_or_specular() {
    assert_all_ambient("back faces", Shading::ALL);
}

/// Mean raw intensity over covered pixels at each elevation from +3° to −3°
/// in 0.1° steps, for the GPU and the f64 reference.
fn sweep(ctx: &GpuContext, shading: Shading, eye_side: bool) -> Vec<(f64, f64)> {
    (-30..=30)
        .map(|step| {
            let mut scene = hard_cases::grazing(-step as f32 * 0.1);
            if eye_side {
                // The light comes from behind the eye instead of from beyond the plane.
                scene.lights[0].vector.y = -scene.lights[0].vector.y;
            }
            scene.shading = shading;
            let mean = |img: &CoverageImage| {
                img.iter().flatten().map(|p| p.max_element()).sum::<f64>() / covered(img) as f64
            };
            (mean(&raw(ctx, &scene)), mean(&reference(&scene)))
        })
        .collect()
}

#[test]
fn grazing_light_sweeps_through_the_horizon_without_pops() {
    let ctx = common::gpu();
    for &shading in Shading::ALL {
        // Light from the eye's side: R points away from the eye near the
        // horizon, so only diffuse changes, by k_d·I_p·Δ(sin θ) = 0.85·0.7·0.00175
        // ≈ 1e-3 per 0.1° step. A pop (a term switching on or off) would be larger.
        let s = sweep(ctx, shading, true);
        let worst = s
            .windows(2)
            .map(|w| (w[1].0 - w[0].0).abs())
            .fold(0.0, f64::max);
        eprintln!("{} (eye side): largest step {worst:.2e}", shading.name());
        assert!(worst < 1.5e-3, "{}: a step of {worst:.2e}", shading.name());
        // Light from beyond the plane: at the horizon R = −L points towards
        // the eye, so the model itself cuts a visible highlight off where N·L
        // reaches 0 (its terminator discontinuity, in the reference too). The
        // GPU must follow the reference step for step: no extra pops.
        let s = sweep(ctx, shading, false);
        for (i, w) in s.windows(2).enumerate() {
            let (gpu, reference) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
            assert!(
                (gpu - reference).abs() < RAW_TOLERANCE,
                "{} step {i}: {gpu:.2e} vs {reference:.2e}",
                shading.name()
            );
        }
        for (i, (gpu, _)) in s.iter().enumerate().skip(31) {
            let ambient = 0.3 * 0.85;
            assert!(
                (gpu - ambient).abs() < EXACT_TOLERANCE,
                "{}: lit below the horizon at step {i}",
                shading.name()
            );
        }
    }
}

#[test]
fn light_on_the_surface_matches_the_reference() {
    assert_matches_reference("light on the surface", RAW_TOLERANCE);
}

#[test]
fn eye_on_the_surface_draws_without_nan() {
    // each_scheme's universal checks are the whole expectation here.
    each_scheme("eye on the surface", |_, _, _| {});
}

#[test]
fn a_light_1e20_away_lights_like_a_directional_light() {
    let ctx = common::gpu();
    each_scheme("light 1e20 away", |shading, scene, img| {
        let mut dir = scene.clone();
        dir.lights[0] = phong_lab::scene::Light::directional(
            scene.lights[0].vector / 1e20,
            scene.lights[0].color,
        );
        let d = raw(ctx, &dir);
        let e = p99_error(img, &d);
        assert!(e <= RAW_TOLERANCE, "{}: {e}", shading.name());
        assert!(p99_error(img, &reference(scene)) <= RAW_TOLERANCE);
    });
}

#[test]
fn a_light_1e20_away_attenuates_to_nothing() {
    assert_all_ambient("light 1e20 away, attenuated", Shading::ALL);
}

#[test]
fn zero_length_normals_give_ambient_only() {
    assert_all_ambient("zero-length normals", &[Shading::Gouraud, Shading::Phong]);
    // Flat shading uses the face's geometric normal, so it is lit normally.
    each_scheme("zero-length normals", |shading, scene, img| {
        if shading == Shading::Flat {
            assert!(p99_error(img, &reference(scene)) <= RAW_TOLERANCE);
        }
    });
}

/// The largest |GPU − reference| over pixels both cover, in intensity units.
fn max_error(gpu: &CoverageImage, reference: &CoverageImage) -> f64 {
    compare(gpu, reference).shading.max / 255.0
}

#[test]
fn tiny_normals_match_the_reference_at_every_pixel() {
    // The WGSL's safe_normalize against its f64 mirror, every pixel (p99
    // would let a guard that drops a few pixels through): a threshold
    // raised past 10⁻²⁵, or a square taken before the scaling, shows here;
    // and a normal with no direction at all gives the reference's ambient.
    // Flat lights the face's own normal, so the vertex normals' length
    // doesn't reach it (and a pixel on an edge may see the neighbouring face).
    for name in ["tiny normals", "zero-length normals"] {
        each_scheme(name, |shading, scene, img| {
            if shading == Shading::Flat {
                return;
            }
            let e = max_error(img, &reference(scene));
            assert!(
                e <= RAW_TOLERANCE,
                "{name} ({}): max error {e:.2e}",
                shading.name()
            );
        });
    }
}

#[test]
fn cancelling_normals_match_the_reference() {
    assert_matches_reference("cancelling normals", RAW_TOLERANCE);
}

#[test]
fn non_unit_normals_light_as_unit_normals() {
    let ctx = common::gpu();
    each_scheme("non-unit normals", |shading, _, img| {
        let mut unit =
            Scene::with_model(phong_lab::scene::ModelChoice::Sphere { segments: 64 }).unwrap();
        unit.shading = shading;
        let u = raw(ctx, &unit);
        // Renormalizing a √3-long vector differs from the unit one by ulps.
        assert!(
            compare(img, &u).shading.max / 255.0 < 1e-5,
            "{}",
            shading.name()
        );
    });
}

#[test]
fn non_uniform_scale_lights_like_the_analytic_ellipsoid() {
    let ctx = common::gpu();
    let mut scene = (case("non-uniform scale").build)().unwrap();
    scene.shading = Shading::Phong;
    let gpu = metric::from_rgba8(&common::render_rgba8(ctx, &scene, W, H));
    // The ellipsoid in closed form, with no object transform...
    let mut untransformed = scene.clone();
    untransformed.world_from_local = glam::Mat4::IDENTITY;
    let hits = analytic::cast(
        Surface::Ellipsoid {
            radii: DVec3::new(20.0, 10.0, 10.0),
        },
        &untransformed,
        W,
        H,
    )
    .unwrap();
    let ellipsoid = hits.shade(&scene);
    // ...is the scene's own sphere seen through its transform.
    let through_transform = analytic::reference_image(&scene, W, H).unwrap();
    // Both are exact (the closed-form ellipsoid, and the exact sphere in
    // object space): they differ by f64 rounding only, far below one level.
    // A silhouette pixel centre within rounding of the surface may flip
    // coverage, so a handful of coverage differences are allowed.
    let same = compare(&through_transform, &ellipsoid);
    assert!(
        same.shading.max <= 1.0 && same.geometric_pixels() <= 8,
        "{same:?}"
    );
    let c = compare(&gpu, &ellipsoid);
    eprintln!("ellipsoid: {c:?}");
    // The 256-segment mesh is within a fraction of a level of the true
    // surface (the benchmark's sphere rows), so the seed bounds apply.
    assert!(c.shading.mean <= 1.0 && c.shading.p99 <= 3.0, "{c:?}");
    assert!(
        (c.geometric_pixels() as f64) < 0.01 * c.shading.count as f64,
        "{c:?}"
    );
    // With the plain model-view matrix instead of its inverse transpose the
    // normals would tilt the wrong way: the same check against a sphere's
    // normals (what a wrong normal matrix gives) fails by far.
    let wrong: CoverageImage = hits
        .hits
        .iter()
        .map(|h| {
            h.map(|(p, _)| {
                let n = (p / DVec3::new(0.5, 1.0, 1.0)).normalize();
                let (m, l) = (scene.reference_material(), scene.reference_lighting());
                phong_lab::model::display(phong_lab::model::phong(
                    p,
                    n,
                    &m,
                    &l,
                    NormalHandling::Renormalize,
                ))
            })
        })
        .collect();
    assert!(compare(&gpu, &wrong).shading.p99 > 10.0);
}

#[test]
fn mirrored_scale_draws_and_lights_front_faces() {
    assert_matches_reference("mirrored", RAW_TOLERANCE);
    let ctx = common::gpu();
    let mirrored = raw(ctx, &(case("mirrored").build)().unwrap());
    let mut plain = (case("mirrored").build)().unwrap();
    plain.world_from_local = glam::Mat4::IDENTITY;
    let plain = raw(ctx, &plain);
    // A sphere mirrored is the same sphere: the same pixels are covered.
    assert_eq!(covered(&mirrored), covered(&plain));
}

#[test]
fn singular_scale_lights_the_disc_with_its_normal() {
    each_scheme("singular scale", |shading, scene, img| {
        assert!(
            p99_error(img, &reference(scene)) <= RAW_TOLERANCE,
            "{}",
            shading.name()
        );
    });
}

#[test]
fn degenerate_triangles_change_nothing() {
    let ctx = common::gpu();
    each_scheme("degenerate triangles", |shading, _, img| {
        let mut clean =
            Scene::with_model(phong_lab::scene::ModelChoice::Sphere { segments: 32 }).unwrap();
        clean.shading = shading;
        assert_eq!(img, &raw(ctx, &clean), "{}", shading.name());
    });
}

fn assert_same_as_unit_scale(name: &str) {
    let ctx = common::gpu();
    each_scheme(name, |shading, _, img| {
        let mut unit = hard_cases::scaled_scene(1.0).unwrap();
        unit.shading = shading;
        let c = compare(img, &raw(ctx, &unit));
        // Scale changes only f32 rounding: a 1e-6-relative error in positions
        // moves no pixel's coverage except at exact edge ties.
        assert!(
            c.shading.p99 / 255.0 <= RAW_TOLERANCE,
            "{name} ({}): {c:?}",
            shading.name()
        );
        assert!(
            c.geometric_pixels() * 200 < c.shading.count,
            "{name} ({}): {c:?}",
            shading.name()
        );
    });
}

#[test]
fn huge_coordinates_render_as_unit_scale() {
    assert_same_as_unit_scale("huge coordinates");
}

#[test]
fn tiny_coordinates_render_as_unit_scale() {
    assert_same_as_unit_scale("tiny coordinates");
}

#[test]
fn k_above_1_saturates_and_never_wraps() {
    let ctx = common::gpu();
    each_scheme("k above 1", |shading, scene, img| {
        let display = metric::from_rgba8(&common::render_rgba8(ctx, scene, W, H));
        let mut saturated = 0;
        for (r, d) in img.iter().zip(&display) {
            let (Some(r), Some(d)) = (r, d) else { continue };
            for ch in 0..3 {
                if r[ch] >= 1.0 {
                    saturated += 1;
                    assert_eq!(
                        d[ch],
                        1.0,
                        "{}: raw {} displays {}",
                        shading.name(),
                        r[ch],
                        d[ch]
                    );
                }
            }
        }
        assert!(saturated > 1000, "{}: the case saturates", shading.name());
    });
}

#[test]
fn gouraud_pixels_stay_within_their_vertex_intensities() {
    let ctx = common::gpu();
    let mut scene = (case("Gouraud convexity").build)().unwrap();
    scene.shading = Shading::Gouraud;
    let img = raw(ctx, &scene);
    let hits = raycast::cast(&scene, W, H).unwrap();
    let (m, l) = (scene.reference_material(), scene.reference_lighting());
    let mut checked = 0;
    for (i, px) in img.iter().enumerate() {
        let (Some(px), Some(s)) = (px, hits.surface(i)) else {
            continue;
        };
        let vi: Vec<DVec3> = s
            .vertices
            .iter()
            .map(|(p, n)| phong_lab::model::phong(*p, *n, &m, &l, NormalHandling::Renormalize))
            .collect();
        let lo = vi.iter().fold(DVec3::INFINITY, |a, v| a.min(*v));
        let hi = vi.iter().fold(DVec3::NEG_INFINITY, |a, v| a.max(*v));
        // f32 interpolation and the f32 vertex model: 1e-5 of slack.
        let eps = DVec3::splat(1e-5);
        assert!(
            px.cmpge(lo - eps).all() && px.cmple(hi + eps).all(),
            "pixel {i}: {px} outside [{lo}, {hi}]"
        );
        checked += 1;
    }
    assert!(checked > 5000);
}

#[test]
fn k_values_and_terms_never_make_negative_light() {
    // The guard order across the other extremes at once: zero diffuse and
    // n = 0 on a plane, lit from just below its horizon (N·L < 0) and from
    // exactly on it (N·L = 0). With n = 0 the specular term is all of
    // k_s·I_p wherever N·L > 0: an ungated term would add 0.7 below the horizon.
    let ctx = common::gpu();
    for elevation in [-1.0, 0.0] {
        let mut scene = hard_cases::grazing(elevation);
        scene.material.shininess = 0.0;
        scene.material.kd = Vec3::ZERO;
        let ambient = (scene.ambient * scene.material.ka).as_dvec3();
        let lit = ambient + (scene.material.ks * scene.lights[0].radiance()).as_dvec3();
        for &shading in Shading::ALL {
            scene.shading = shading;
            let img = raw(ctx, &scene);
            assert!(
                covered(&img) > 0,
                "{}: the plane is in view",
                shading.name()
            );
            for p in img.iter().flatten() {
                let is = |v: DVec3| (*p - v).abs().max_element() <= EXACT_TOLERANCE;
                // On the horizon, f32 rounding of the normal and light
                // transforms leaves N·L = ±1e-8 or so per pixel: n = 0 then
                // gives all of k_s·I_p or none, never a value in between.
                let ok = is(ambient) || (elevation == 0.0 && is(lit));
                assert!(
                    ok,
                    "{} at {elevation}°: {p} is neither the ambient term {ambient} nor {lit}",
                    shading.name()
                );
            }
        }
    }
}

#[test]
fn the_light_on_the_surface_case_puts_it_exactly_on_a_vertex() {
    let s = (case("light on the surface").build)().unwrap();
    let light = s.lights[0].vector;
    assert!(s.mesh().positions.contains(&light), "{light}");
    assert!(
        (light - Vec3::new(7.0, 0.0, 0.0)).length() < 1e-5,
        "the inner equator: {light}"
    );
    // Something is lit beyond ambient: across the hole faces the light.
    let ctx = common::gpu();
    let img = raw(ctx, &s);
    let ambient = (s.ambient * s.material.ka).as_dvec3();
    assert!(img.iter().flatten().any(|p| p.x > ambient.x + 0.05));
}

#[test]
fn the_light_straight_behind_gives_blinn_phong_no_half_vector() {
    assert_matches_reference("L = −V", RAW_TOLERANCE);
    each_scheme("L = −V", |shading, scene, img| {
        let m = &scene.material;
        let ambient = (scene.ambient * m.ka).as_dvec3();
        // Gouraud and Phong light the turned normals head on (N·L = 1) and
        // N·H is at most ~1e-2 off the plane's centre pixel: (1e-2)^16 is
        // nothing. Flat lights its face normal, turned from the light:
        // ambient alone.
        let expected = match shading {
            Shading::Flat => ambient,
            _ => ambient + (m.kd * scene.lights[0].radiance()).as_dvec3(),
        };
        for p in img.iter().flatten() {
            assert!(
                (*p - expected).abs().max_element() < RAW_TOLERANCE,
                "{}: {p} vs {expected}",
                shading.name()
            );
        }
    });
}
