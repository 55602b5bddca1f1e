//! Lights, terms and features through the GPU against the f64 reference, and
//! the pipeline cache.

use crate::common;

use glam::Vec3;
use phong_lab::metric::{self, compare};
use phong_lab::render::shader::Program;
use phong_lab::render::{OffscreenTarget, Renderer};
use phong_lab::scene::{Light, ModelChoice, Scene, Shading};

const W: u32 = 320;
const H: u32 = 240;

/// GPU (8-bit) against the reference. Bounds as the seed's: mean ≤ 1 level,
/// p99 ≤ 3; half a level of each is the 8-bit quantization.
fn assert_matches_reference(scene: &Scene, what: &str) {
    let ctx = common::gpu();
    let gpu = metric::from_rgba8(&common::render_rgba8(ctx, scene, W, H));
    let reference = common::reference(scene, W, H);
    let c = compare(&gpu, &reference);
    eprintln!("{what}: {:?}", c.shading);
    assert!(c.shading.count > 5_000, "{what}: {c:?}");
    assert!(
        c.shading.mean <= 1.0 && c.shading.p99 <= 3.0,
        "{what}: {c:?}"
    );
}

fn sixteen_lights(scene: &mut Scene) {
    scene.lights.clear();
    for i in 0..16 {
        let a = i as f32 / 16.0 * std::f32::consts::TAU;
        let color = Vec3::new(0.5 + 0.5 * a.cos(), 0.5 + 0.5 * a.sin(), 0.5) * 0.15;
        if i % 2 == 0 {
            scene.lights.push(Light::point(
                Vec3::new(30.0 * a.cos(), 30.0 * a.sin(), 15.0),
                color,
            ));
        } else {
            scene
                .lights
                .push(Light::directional(Vec3::new(a.cos(), a.sin(), 0.7), color));
        }
    }
}

#[test]
fn sixteen_mixed_lights_match_the_reference_in_every_scheme() {
    for &shading in Shading::ALL {
        let mut scene = Scene::seed();
        scene.shading = shading;
        sixteen_lights(&mut scene);
        assert_matches_reference(&scene, &format!("16 lights, {}", shading.name()));
    }
}

#[test]
fn attenuation_and_term_switches_match_the_reference() {
    let mut scene = Scene::seed();
    scene.lights[0].intensity = 4.0;
    scene.attenuation = phong_lab::scene::Attenuation::Distance {
        linear: 0.01,
        quadratic: 0.002,
    };
    assert_matches_reference(&scene, "attenuated");
    let mut scene = Scene::seed();
    scene.material.ks = Vec3::ZERO;
    assert_matches_reference(&scene, "k_s = 0");
    let mut scene = Scene::seed();
    scene.terms.ambient = false;
    scene.terms.diffuse = false;
    assert_matches_reference(&scene, "specular only");
    let mut scene = Scene::seed();
    scene.lights.clear();
    assert_matches_reference(&scene, "no lights (ambient only)");
}

#[test]
fn vertex_colours_tint_ambient_and_diffuse() {
    let mut scene = Scene::with_model(ModelChoice::Sphere { segments: 48 }).unwrap();
    let mut mesh = (**scene.mesh()).clone();
    mesh.colors = Some(mesh.normals.iter().map(|n| n.abs()).collect());
    scene.set_mesh(mesh, None);
    for &shading in Shading::ALL {
        scene.shading = shading;
        assert_matches_reference(&scene, &format!("vertex colours, {}", shading.name()));
    }
}

#[test]
fn the_same_key_reuses_its_pipeline_and_a_new_key_builds_one() {
    let ctx = common::gpu();
    let target =
        OffscreenTarget::new(&ctx.device, 64, 64, wgpu::TextureFormat::Rgba8Unorm).unwrap();
    let mut r = Renderer::new(&ctx.device);
    let mut scene = Scene::seed();
    assert_eq!(r.pipeline_count(), 0, "nothing is built up front");
    r.render(&ctx.device, &ctx.queue, &scene, &(&target).into())
        .unwrap();
    r.render(&ctx.device, &ctx.queue, &scene, &(&target).into())
        .unwrap();
    // A material change that keeps every feature keeps the key.
    scene.material.kd = Vec3::new(0.9, 0.1, 0.1);
    scene.material.shininess = 40.0;
    r.render(&ctx.device, &ctx.queue, &scene, &(&target).into())
        .unwrap();
    assert_eq!(r.variants().len(), 1);
    scene.material.ks = Vec3::ZERO;
    r.render(&ctx.device, &ctx.queue, &scene, &(&target).into())
        .unwrap();
    assert_eq!(r.variants().len(), 2);
    assert!(!r.variants()[1].key.features.specular);
    scene.material.ks = Vec3::ONE;
    r.render(&ctx.device, &ctx.queue, &scene, &(&target).into())
        .unwrap();
    assert_eq!(
        r.variants().len(),
        2,
        "going back reuses the first pipeline"
    );
    let key = r.pipeline_key(&scene, Program::Shaded(Shading::Phong), target.format);
    assert_eq!(r.variants()[0].key, key);
}
