//! Expectations that don't come from the code under test: values the test
//! works out itself, so that a bug planted in both the WGSL and the f64
//! model (the same wrong exponent, say) still fails.

use crate::common;

use glam::{DVec3, Vec3};
use phong_lab::metric::{self, compare};
use phong_lab::model::{Lobe, Terms};
use phong_lab::scene::{Camera, Light, Mesh, Scene, Shading};

/// Odd, so that one pixel's centre is exactly the image centre.
const SIDE: u32 = 65;
const CENTRE: usize = (SIDE as usize / 2) * SIDE as usize + SIDE as usize / 2;

/// A plane in XY facing +Z, a directional light `alpha` from the normal and
/// the eye `beta` from it, both in the XZ plane on opposite sides, looking at
/// the origin: there R = (−sin α, 0, cos α), V = (−sin β, 0, cos β) and
/// R·V = cos(β − α) exactly. The origin is a vertex of the plane.
fn mirror_plane(alpha_deg: f64, beta_deg: f64) -> Scene {
    let (a, b) = (alpha_deg.to_radians() as f32, beta_deg.to_radians() as f32);
    let mut s = Scene::seed();
    s.set_mesh(Mesh::plane(20.0, 8), None);
    s.camera = Camera {
        eye: Vec3::new(-b.sin(), 0.0, b.cos()) * 10.0,
        target: Vec3::ZERO,
        ..Camera::seed()
    };
    s.lights = vec![Light::directional(
        Vec3::new(a.sin(), 0.0, a.cos()),
        Vec3::splat(0.7),
    )];
    s.terms = Terms {
        ambient: false,
        diffuse: false,
        specular: true,
    };
    s
}

#[test]
fn the_specular_lobe_is_ks_ip_cos_to_the_n() {
    let ctx = common::gpu();
    // R·V = cos 25° at the centre pixel; N·L = cos 30° > 0.
    let (alpha, beta): (f64, f64) = (30.0, 55.0);
    let cos = (beta - alpha).to_radians().cos();
    for n in [1.0, 4.0, 16.0, 64.0] {
        let mut scene = mirror_plane(alpha, beta);
        scene.material.shininess = n as f32;
        let expected = 1.0 * 0.7 * cos.powf(n);
        for &shading in Shading::ALL {
            scene.shading = shading;
            let image = common::render_raw_f32(ctx, &scene, SIDE, SIDE);
            let got = f64::from(image[CENTRE][0]);
            // f32 against the exact value: pow as exp2(n·log2 x) with log2's
            // 2⁻²¹ absolute error is n·2⁻²¹ ≤ 3·10⁻⁵ relative here; R and V
            // in f32 move cos by ~10⁻⁷, n·10⁻⁷/cos relative. 10⁻³ covers
            // both many times over; n + 1 instead of n is 9% off.
            let relative = (got - expected).abs() / expected;
            assert!(
                relative <= 1e-3,
                "{} n = {n}: GPU {got}, expected k_s·I_p·cos^n = {expected} ({relative:.2e} off)",
                shading.name()
            );
        }
    }
}

#[test]
fn the_blinn_phong_lobe_is_ks_ip_cos_of_the_half_angle_to_the_n() {
    let ctx = common::gpu();
    // L is 30° on one side of N, V 55° on the other: H bisects them, 12.5°
    // from N, so N·H = cos 12.5° at the centre pixel (Phong's R·V is cos 25°).
    let (alpha, beta): (f64, f64) = (30.0, 55.0);
    let cos = ((beta - alpha) / 2.0).to_radians().cos();
    for n in [1.0, 4.0, 16.0, 64.0] {
        let mut scene = mirror_plane(alpha, beta);
        scene.material.shininess = n as f32;
        scene.material.specular = Lobe::Blinn;
        let expected = 1.0 * 0.7 * cos.powf(n);
        for &shading in Shading::ALL {
            scene.shading = shading;
            let image = common::render_raw_f32(ctx, &scene, SIDE, SIDE);
            let got = f64::from(image[CENTRE][0]);
            // The 10⁻³ of the Phong lobe above, for the same reasons; R·V's
            // cos^n instead is 7–99% off here.
            let relative = (got - expected).abs() / expected;
            assert!(
                relative <= 1e-3,
                "{} n = {n}: GPU {got}, expected k_s·I_p·cos^n(θ/2) = {expected} ({relative:.2e} off)",
                shading.name()
            );
        }
    }
}

#[test]
fn ambient_uses_ka_and_diffuse_uses_kd() {
    let ctx = common::gpu();
    let mut scene = Scene::seed();
    scene.material.ka = Vec3::new(1.0, 0.0, 0.0);
    scene.material.kd = Vec3::new(0.0, 0.0, 1.0);
    // Ambient only: every covered pixel is I_a·k_a, worked out here.
    scene.terms = Terms {
        ambient: true,
        diffuse: false,
        specular: false,
    };
    let expected = (scene.ambient * scene.material.ka).as_dvec3();
    for &shading in Shading::ALL {
        scene.shading = shading;
        let image = metric::from_rgba32f(&common::render_raw_f32(ctx, &scene, 160, 120));
        let covered: Vec<DVec3> = image.iter().flatten().copied().collect();
        assert!(
            covered.len() > 1000,
            "{}: the torus is in view",
            shading.name()
        );
        for p in covered {
            // Perspective-correct interpolation of a constant moves it by ~10⁻⁵ (tests/hard_cases.rs).
            assert!(
                (p - expected).abs().max_element() <= 1e-5,
                "{}: {p}, expected I_a·k_a = {expected}",
                shading.name()
            );
        }
    }
    // All terms, k_a red and k_d blue, against the f64 reference.
    scene.terms = Terms::ALL;
    for &shading in Shading::ALL {
        scene.shading = shading;
        let gpu = metric::from_rgba8(&common::render_rgba8(ctx, &scene, 320, 240));
        let reference = common::reference(&scene, 320, 240);
        let c = compare(&gpu, &reference);
        // The seed bounds of tests/reference.rs (mean ≤ 0.6, p99 ≤ 1 level).
        assert!(
            c.shading.mean <= 0.6 && c.shading.p99 <= 1.0,
            "{}: {c:?}",
            shading.name()
        );
    }
}
