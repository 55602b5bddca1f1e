//! The GPU against the f64 reference, and the original's two bugs pinned down.

use crate::common;

use glam::{DVec3, DVec4};
use phong_lab::metric::{self, compare};
use phong_lab::model::{self, Lobe, NormalHandling};
use phong_lab::reference::raycast;
use phong_lab::scene::{ModelChoice, Scene, Shading};

const W: u32 = 640;
const H: u32 = 480;

/// The bounds, in 8-bit levels, derived from the arithmetic rather than from
/// one adapter's figures, so they hold on any conforming one:
///
/// - The GPU writes an 8-bit UNORM target; Vulkan allows the float-to-UNORM
///   conversion 0.6 ULP of error (round to nearest is 0.5): ≤ 0.6 levels.
/// - The model in f32 against f64: a few dozen operations on values near 1
///   (2⁻²⁴ relative each) and pow as exp2(n·log2 x), where Vulkan's log2 has
///   2⁻²¹ absolute error near 1, times n = 16: under 10⁻⁵ relative, 0.003
///   levels.
/// - Phong and Gouraud interpolate attributes that are continuous across
///   edges, so where the rasterizer and the ray-cast pick different faces of
///   an edge the value is the same; Flat's face normal is not continuous.
///
/// So a covered pixel of Phong or Gouraud is within 0.6 + 0.003 levels:
/// the max bound is 1 level (with margin for the reference's own f64
/// rounding), and none may be more than 3 off. The mean of |rounding error|
/// is at most 0.5 plus the conversion's 0.1; p99 at most the max.
const MEAN_BOUND: f64 = 0.6;
const P99_BOUND: f64 = 1.0;
const MAX_BOUND: f64 = 1.0;
/// Flat: pixels whose centre lies within rounding of an edge between two
/// faces take either face's normal, and can be off by up to 143 levels
/// (measured). Those are the pixels within f32 rounding of an edge: a few
/// per thousand edges crossed. At most 0.2% of covered pixels.
const FLAT_EDGE_FRACTION: f64 = 0.002;

/// Pixels more than 3 levels off, over pixels both images cover.
fn over_three(gpu: &metric::CoverageImage, reference: &metric::CoverageImage) -> usize {
    gpu.iter()
        .zip(reference)
        .filter_map(|(a, b)| Some((*a)? - (*b)?))
        .filter(|d| d.abs().max_element() * 255.0 > 3.0)
        .count()
}

fn gpu_vs_reference(shading: Shading, specular: Lobe) -> (metric::Comparison, usize) {
    let ctx = common::gpu();
    let mut scene = Scene::seed();
    scene.shading = shading;
    scene.material.specular = specular;
    let gpu = metric::from_rgba8(&common::render_rgba8(ctx, &scene, W, H));
    let reference = common::reference(&scene, W, H);
    (compare(&gpu, &reference), over_three(&gpu, &reference))
}

/// The seed in `shading` under each lobe, held to the same bounds: the
/// arithmetic above does not depend on which cosine is raised. The
/// normalized lobes scale the specular term by up to (n+2)/2 = 9 at the
/// seed's n = 16, and with it f32's relative rounding (about 1e-7), which
/// stays far under a level (1/255 ≈ 4e-3); where the scaled term passes 1
/// the display value is clamped on both sides.
fn check(shading: Shading) {
    for &specular in Lobe::ALL {
        check_one(shading, specular);
    }
}

fn check_one(shading: Shading, specular: Lobe) {
    let (c, over) = gpu_vs_reference(shading, specular);
    eprintln!(
        "{} ({}): {} pixels, mean {:.3}, p99 {:.1}, max {:.1} levels, {over} over 3; coverage differs on {} pixels",
        shading.name(),
        specular.name(),
        c.shading.count,
        c.shading.mean,
        c.shading.p99,
        c.shading.max,
        c.geometric_pixels()
    );
    // The seed torus covers about 24% of the image; fewer means the scene broke.
    assert!(c.shading.count > 60_000, "{c:?}");
    assert!(c.shading.mean <= MEAN_BOUND, "{c:?}");
    assert!(c.shading.p99 <= P99_BOUND, "{c:?}");
    if shading == Shading::Flat {
        let allowed = (FLAT_EDGE_FRACTION * c.shading.count as f64) as usize;
        assert!(
            over <= allowed,
            "{over} pixels over 3 levels (allowed {allowed}): {c:?}"
        );
    } else {
        assert!(c.shading.max <= MAX_BOUND, "{c:?}");
        assert_eq!(over, 0, "{c:?}");
    }
    // Rasterization and ray-casting agree on coverage except for pixel
    // centres within rounding of an edge: well under 1% of covered pixels.
    assert!(c.geometric_pixels() * 100 < c.shading.count, "{c:?}");
}

#[test]
fn phong_matches_the_f64_reference() {
    check(Shading::Phong);
}

#[test]
fn gouraud_matches_the_per_vertex_reference() {
    check(Shading::Gouraud);
}

#[test]
fn flat_matches_the_face_normal_reference() {
    check(Shading::Flat);
}

/// The point of a sphere (centre c, radius r) whose mirror reflection of the
/// light reaches the eye: N bisects L and V there. Solved by fixed-point
/// iteration, which converges fast for an eye and light outside the sphere.
fn mirror_point(c: DVec3, r: f64, light: DVec3, eye: DVec3) -> DVec3 {
    let mut n = ((light - c).normalize() + (eye - c).normalize()).normalize();
    for _ in 0..200 {
        let p = c + r * n;
        n = ((light - p).normalize() + (eye - p).normalize()).normalize();
    }
    c + r * n
}

fn project(scene: &Scene, p: DVec3) -> (f64, f64) {
    let clip_from_world = (scene.camera.clip_from_view(W as f32 / H as f32)
        * scene.camera.view_from_world())
    .as_dmat4();
    let c: DVec4 = clip_from_world * p.extend(1.0);
    // Pixel-centre coordinates: pixel (i, j) has its centre at (i, j).
    (
        (c.x / c.w + 1.0) * 0.5 * W as f64 - 0.5,
        (1.0 - c.y / c.w) * 0.5 * H as f64 - 0.5,
    )
}

fn argmax(values: impl Iterator<Item = f64>) -> Option<(usize, f64)> {
    values
        .enumerate()
        .filter(|(_, v)| *v > 0.0)
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

fn distance(index: usize, (x, y): (f64, f64)) -> f64 {
    let (px, py) = ((index % W as usize) as f64, (index / W as usize) as f64);
    ((px - x).powi(2) + (py - y).powi(2)).sqrt()
}

/// Bug (a): the view and reflection vectors had opposite signs that cancelled.
/// The specular peak must land where the light's mirror direction meets the eye.
#[test]
fn specular_peak_sits_at_the_analytic_mirror_point() {
    let ctx = common::gpu();
    let mut scene = Scene::with_model(ModelChoice::Sphere { segments: 256 }).unwrap();
    scene.shading = Shading::Phong;
    // Specular only, sharp lobe, no saturation (Ip·ks = 0.7 < 1).
    scene.material.ka = glam::Vec3::ZERO;
    scene.material.kd = glam::Vec3::ZERO;
    scene.material.shininess = 64.0;
    let l = scene.reference_lighting();
    let light_pos = scene.lights[0].vector.as_dvec3();
    let expected = project(&scene, mirror_point(DVec3::ZERO, 10.0, light_pos, l.eye));

    let image = common::render_f32(ctx, &scene, W, H, false);
    let (peak, _) = argmax(image.iter().map(|p| p[0] as f64)).expect("a highlight");
    let d = distance(peak, expected);
    eprintln!("GPU peak at pixel {peak}, {d:.2} px from the analytic mirror point {expected:?}");
    assert!(d <= 2.0, "specular peak is {d:.2} px from the mirror point");

    // The check has teeth: with R or V negated (either one; both give −R·V),
    // the same peak finder lands far from the mirror point.
    let hits = raycast::cast(&scene, W, H).unwrap();
    let m = scene.reference_material();
    let flipped = (0..hits.hits.len()).map(|i| {
        let Some(s) = hits.surface(i) else { return 0.0 };
        let n = s.normal.normalize();
        let light = model::safe_normalize(light_pos - s.position);
        let v = model::safe_normalize(l.eye - s.position);
        if n.dot(light) <= 0.0 {
            return 0.0;
        }
        let rv = model::reflect(-light, n).dot(v);
        model::specular_power(-rv, m.shininess)
    });
    if let Some((wrong, _)) = argmax(flipped) {
        let d = distance(wrong, expected);
        eprintln!("with a flipped sign the peak would be {d:.1} px away");
        assert!(d > 20.0, "a flipped sign would also pass ({d:.1} px)");
    }
}

/// Bug (b): interpolated normals were not renormalized. On a coarse mesh the
/// Phong scheme must match the renormalized reference and not the other.
#[test]
fn phong_renormalizes_interpolated_normals() {
    let ctx = common::gpu();
    let mut scene = Scene::with_model(ModelChoice::Sphere { segments: 8 }).unwrap();
    scene.shading = Shading::Phong;
    let gpu = common::render_coverage(ctx, &scene, W, H);
    let hits = raycast::cast(&scene, W, H).unwrap();
    let (m, l) = (scene.reference_material(), scene.reference_lighting());
    let good = compare(
        &gpu,
        &hits.shade(Shading::Phong, &m, &l, NormalHandling::Renormalize),
    );
    let bad = compare(
        &gpu,
        &hits.shade(Shading::Phong, &m, &l, NormalHandling::AsIs),
    );
    eprintln!(
        "against renormalized: {:?}\nagainst unnormalized: {:?}",
        good.shading, bad.shading
    );
    // Float target against f64: only the shader's f32 arithmetic differs.
    assert!(good.shading.p99 <= 1.0, "{good:?}");
    assert!(good.shading.max <= 3.0, "{good:?}");
    // An 8-segment sphere's interpolated normals shrink to cos(22.5°)·cos(22.5°)
    // ≈ 0.85 at face centres, which moves the highlight by tens of levels.
    assert!(bad.shading.max >= 20.0, "{bad:?}");
    assert!(
        bad.shading.mean > 5.0 * good.shading.mean.max(0.01),
        "{bad:?}"
    );
}

/// Under a non-uniform object transform the normal matrix lengthens some
/// vertex normals more than others; the Phong vertex stage makes each unit
/// before interpolation, as the reference does. A coarse sphere makes the
/// difference visible: interpolating the unequal vectors instead moves the
/// highlight by several levels.
#[test]
fn phong_normals_are_unit_per_vertex_under_a_non_uniform_transform() {
    let ctx = common::gpu();
    let mut scene = Scene::with_model(ModelChoice::Sphere { segments: 12 }).unwrap();
    scene.shading = Shading::Phong;
    scene.world_from_local = glam::Mat4::from_scale(glam::Vec3::new(1.0, 0.4, 1.0));
    let gpu = metric::from_rgba8(&common::render_rgba8(ctx, &scene, W, H));
    let reference = common::reference(&scene, W, H);
    let c = compare(&gpu, &reference);
    eprintln!("coarse sphere scaled (1, 0.4, 1): {c:?}");
    assert!(c.shading.count > 20_000, "{c:?}");
    // The seed's bounds: nothing but the 8-bit rounding.
    assert!(c.shading.max <= MAX_BOUND, "{c:?}");
}
